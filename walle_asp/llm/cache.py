"""The response cache on disk, so that a run with an LLM can be repeated exactly.

One JSON file per request, named by the sha256 of the request (model, messages, the parameters
that change the answer, and the prompt version): ``DIR/ab/abcdef....json``. Modes:

- ``readwrite``: answer from the cache when possible, otherwise ask and store the answer;
- ``replay``: answer only from the cache; a miss is an :class:`~walle_asp.errors.LLMError`;
- ``off``: neither read nor write.

The endpoint (``api_base``) is not part of the key: a local server on a fresh port each run
gives the same answers for the same model.
"""

from __future__ import annotations

import hashlib
import json
import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import LLMError
from ..records import atomic_write_text
from .config import CacheMode

log = logging.getLogger(__name__)


def request_key(model: str, messages: list[dict], parameters: dict[str, Any], prompt_version: str) -> str:
    """The cache key of a request: sha256 over a canonical JSON of what decides the answer."""
    canonical = json.dumps(
        {"model": model, "messages": messages, "parameters": parameters, "prompt_version": prompt_version},
        sort_keys=True,
        separators=(",", ":"),
        ensure_ascii=False,
    )
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class CachedAnswer:
    text: str
    prompt_tokens: int
    completion_tokens: int


class ResponseCache:
    def __init__(self, directory: str | Path, mode: CacheMode):
        self.directory = Path(directory)
        self.mode = mode

    def _path(self, key: str) -> Path:
        return self.directory / key[:2] / f"{key}.json"

    def get(self, key: str, *, describe: str) -> CachedAnswer | None:
        """The stored answer for ``key``; ``None`` on a miss (in ``replay`` mode a miss raises)."""
        if self.mode == "off":
            return None
        path = self._path(key)
        try:
            entry = json.loads(path.read_text(encoding="utf-8"))
            answer = CachedAnswer(entry["response"]["text"], int(entry["usage"]["prompt_tokens"]), int(entry["usage"]["completion_tokens"]))
        except FileNotFoundError:
            answer = None
        except (OSError, ValueError, KeyError, TypeError) as exc:
            log.warning("%s: unreadable cache entry (%s); treating it as a miss", path, exc)
            answer = None
        if answer is None and self.mode == "replay":
            raise LLMError(
                f"LLM cache replay: no cached answer for {describe} (key {key[:16]}) in {self.directory}; "
                "run once with cache mode readwrite to record it"
            )
        return answer

    def put(self, key: str, *, request: dict[str, Any], answer: CachedAnswer) -> None:
        if self.mode != "readwrite":
            return
        entry = {
            "key": key,
            "request": request,
            "response": {"text": answer.text},
            "usage": {"prompt_tokens": answer.prompt_tokens, "completion_tokens": answer.completion_tokens},
        }
        atomic_write_text(self._path(key), json.dumps(entry, indent=1, ensure_ascii=False, sort_keys=True) + "\n")
