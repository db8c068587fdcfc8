"""The one way this project calls an LLM: litellm, with a preflight, our own retries and a cache.

    client = LLMClient(LLMConfig(model="openai/gpt-4o-mini"))
    client.preflight()                     # before any work: key present, endpoint reachable
    answer = client.complete(messages, prompt_version="induce-v1")
    answer.text, client.usage.prompt_tokens

- litellm is imported lazily, on the first use of an LLM, after setting
  ``LITELLM_LOCAL_MODEL_COST_MAP`` and ``LITELLM_OFFLINE_MODE`` (otherwise it reaches for the
  network at import time).
- :meth:`LLMClient.preflight` raises :class:`~walle_asp.errors.LLMConfigError` naming the missing
  environment variable (litellm's own ``validate_environment``) or the unreachable URL. A model
  with an explicit ``api_base`` (a self-hosted OpenAI-compatible server) may go without a key:
  a placeholder is sent. In cache mode ``replay`` no request leaves the machine, so neither is checked.
- litellm is called with ``max_retries=0``; we retry with exponential backoff on transient errors
  only (rate limit, timeout, connection error, 5xx), never on authentication or bad requests.
- Requests use temperature 0 and a seed (``drop_params`` drops it where a backend refuses it).
- Every answer, live or cached, is counted in :attr:`LLMClient.usage`.

Offline backends (the scripted fake of :mod:`walle_asp.llm.fake`) are registered in
``litellm.custom_provider_map``, so tests run the real litellm call path.
"""

from __future__ import annotations

import logging
import os
import socket
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from functools import lru_cache
from typing import Any
from urllib.parse import urlsplit

from ..errors import LLMConfigError, LLMError
from .cache import CachedAnswer, ResponseCache, request_key
from .config import LLMConfig

log = logging.getLogger(__name__)

PLACEHOLDER_KEY = "no-key-needed"


@lru_cache(maxsize=1)
def load_litellm():
    """Import litellm configured for offline use, and register our offline providers."""
    os.environ["LITELLM_LOCAL_MODEL_COST_MAP"] = "True"
    os.environ["LITELLM_OFFLINE_MODE"] = "true"
    import litellm

    litellm.suppress_debug_info = True  # otherwise every error prints a provider list on stdout
    litellm.telemetry = False
    for name in ("LiteLLM", "LiteLLM Router", "LiteLLM Proxy"):
        # litellm installs its own stderr handlers; route its records through ours instead.
        logger = logging.getLogger(name)
        logger.handlers.clear()
        logger.propagate = True
        if "LITELLM_LOG" not in os.environ:
            logger.setLevel(logging.WARNING)
    from . import fake

    fake.register(litellm)
    return litellm


@dataclass
class LLMUsage:
    """Running totals of one client. Tokens are those of live requests; cache hits cost none."""

    requests: int = 0
    cache_hits: int = 0
    retries: int = 0
    prompt_tokens: int = 0
    completion_tokens: int = 0

    @property
    def total_tokens(self) -> int:
        return self.prompt_tokens + self.completion_tokens

    def copy(self) -> "LLMUsage":
        return LLMUsage(**asdict(self))

    def since(self, earlier: "LLMUsage") -> "LLMUsage":
        return LLMUsage(**{k: v - getattr(earlier, k) for k, v in asdict(self).items()})

    def as_dict(self) -> dict[str, int]:
        return {**asdict(self), "total_tokens": self.total_tokens}


@dataclass(frozen=True)
class Completion:
    text: str
    prompt_tokens: int
    completion_tokens: int
    cached: bool
    key: str


def _first_line(exc: BaseException, limit: int = 300) -> str:
    text = str(exc).strip().splitlines()
    line = text[0] if text else type(exc).__name__
    return line if len(line) <= limit else line[: limit - 3] + "..."


def classify_error(exc: BaseException, litellm: Any) -> str:
    """``transient`` (worth a retry), ``auth`` (a key problem) or ``permanent``."""
    transient = (
        litellm.RateLimitError,
        litellm.Timeout,
        litellm.APIConnectionError,
        litellm.InternalServerError,
        litellm.ServiceUnavailableError,
        litellm.BadGatewayError,
    )
    if isinstance(exc, transient):
        return "transient"
    if isinstance(exc, (litellm.AuthenticationError, litellm.PermissionDeniedError)):
        return "auth"
    status = getattr(exc, "status_code", None)
    if isinstance(status, int) and 500 <= status <= 599:
        return "transient"
    return "permanent"


def check_reachable(url: str, timeout: float) -> None:
    """Raise :class:`LLMConfigError` naming ``url`` unless a TCP connection to it opens."""
    parts = urlsplit(url)
    if parts.scheme not in ("http", "https") or not parts.hostname:
        raise LLMConfigError(f"LLM endpoint {url!r}: expected an http(s) URL such as http://127.0.0.1:8080/v1")
    try:
        port = parts.port or (443 if parts.scheme == "https" else 80)
    except ValueError:
        raise LLMConfigError(f"LLM endpoint {url!r}: the port is not a number") from None
    try:
        with socket.create_connection((parts.hostname, port), timeout=timeout):
            pass
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise LLMConfigError(f"LLM endpoint {url} is unreachable ({reason}); start the server or correct the api_base") from None


class LLMClient:
    """A configured LLM: ``preflight()`` once, then ``complete(messages, prompt_version=...)``."""

    def __init__(self, config: LLMConfig, *, sleep: Callable[[float], None] = time.sleep):
        self.config = config
        self.usage = LLMUsage()
        self.cache = ResponseCache(config.cache_dir, config.cache_mode)
        self._sleep = sleep
        self._ready = False
        self._api_key: str | None = None
        self._api_base: str | None = config.api_base

    # ------------------------------------------------------------------ preflight

    def preflight(self) -> None:
        """Check, before any work, that requests can be made; idempotent."""
        if self._ready:
            return
        if self.config.cache_mode == "replay":
            log.info("LLM %s: cache replay, no request will be sent", self.config.model)
            self._ready = True
            return
        litellm = load_litellm()
        model = self.config.model
        try:
            _, provider, _, default_base = litellm.get_llm_provider(model=model, api_base=self.config.api_base)
        except Exception as exc:  # litellm raises its BadRequestError, or ValueError, for an unknown provider
            raise LLMConfigError(
                f"LLM model {model!r}: litellm cannot route it ({_first_line(exc, 160)}); "
                "expected provider/model such as openai/gpt-4o-mini, ollama/llama3.2 or openai/ALIAS with an api_base"
            ) from None
        from . import fake

        if provider == fake.PROVIDER:
            self._ready = True
            return
        self._api_base = self.config.api_base or default_base
        report = litellm.validate_environment(model=model, api_base=self._api_base)
        missing = [k for k in report.get("missing_keys", []) if not (self._api_base and k.endswith("_API_BASE"))]
        if missing:
            if self.config.api_base:
                log.info("LLM %s: %s not set; sending a placeholder key to %s", model, " and ".join(missing), self.config.api_base)
                self._api_key = PLACEHOLDER_KEY
            else:
                raise LLMConfigError(
                    f"LLM model {model!r} (provider {provider}): environment variable "
                    f"{' and '.join(missing)} is not set; export it, or use a local model with an api_base"
                )
        if self._api_base:
            check_reachable(self._api_base, self.config.connect_timeout)
        self._ready = True

    # ------------------------------------------------------------------ requests

    def _parameters(self) -> dict[str, Any]:
        parameters: dict[str, Any] = {"temperature": self.config.temperature, "max_tokens": self.config.max_tokens}
        if self.config.seed is not None:
            parameters["seed"] = self.config.seed
        return parameters

    def complete(self, messages: list[dict[str, str]], *, prompt_version: str, purpose: str = "request") -> Completion:
        """The model's answer to ``messages`` (from the cache when allowed)."""
        self.preflight()
        parameters = self._parameters()
        key = request_key(self.config.model, messages, parameters, prompt_version)
        describe = f"{purpose} to {self.config.model} ({prompt_version})"
        hit = self.cache.get(key, describe=describe)
        if hit is not None:
            self.usage.cache_hits += 1
            return Completion(hit.text, hit.prompt_tokens, hit.completion_tokens, cached=True, key=key)
        answer = self._request(messages, parameters, describe)
        self.usage.requests += 1
        self.usage.prompt_tokens += answer.prompt_tokens
        self.usage.completion_tokens += answer.completion_tokens
        self.cache.put(
            key,
            request={"model": self.config.model, "messages": messages, "parameters": parameters, "prompt_version": prompt_version},
            answer=answer,
        )
        return Completion(answer.text, answer.prompt_tokens, answer.completion_tokens, cached=False, key=key)

    def _request(self, messages: list[dict[str, str]], parameters: dict[str, Any], describe: str) -> CachedAnswer:
        litellm = load_litellm()
        call: dict[str, Any] = {
            "model": self.config.model,
            "messages": messages,
            "timeout": self.config.timeout,
            "max_retries": 0,
            "drop_params": True,
            **parameters,
        }
        if self._api_base:
            call["api_base"] = self._api_base
        if self._api_key:
            call["api_key"] = self._api_key
        attempts = self.config.max_attempts
        for attempt in range(1, attempts + 1):
            started = time.perf_counter()
            try:
                response = litellm.completion(**call)
                log.debug("%s: answered in %.2f s", describe, time.perf_counter() - started)
                break
            except Exception as exc:  # litellm maps every provider failure onto its exception types
                kind = classify_error(exc, litellm)
                reason = f"{type(exc).__name__}: {_first_line(exc)}"
                if kind == "auth":
                    raise LLMConfigError(f"{describe}: the provider refused the credentials ({reason})") from None
                if kind == "permanent":
                    raise LLMError(f"{describe} failed, not retried ({reason})") from None
                if attempt == attempts:
                    raise LLMError(f"{describe} failed after {attempts} attempts ({reason})") from None
                delay = min(self.config.backoff_max_seconds, self.config.backoff_seconds * 2 ** (attempt - 1))
                log.warning("%s: %s; retry %d/%d in %.1f s", describe, reason, attempt, attempts - 1, delay)
                self.usage.retries += 1
                self._sleep(delay)
        return _answer_of(response)


def _answer_of(response: Any) -> CachedAnswer:
    try:
        text = response.choices[0].message.content or ""
    except (AttributeError, IndexError, TypeError):
        text = ""
    usage = getattr(response, "usage", None)
    prompt = int(getattr(usage, "prompt_tokens", 0) or 0)
    completion = int(getattr(usage, "completion_tokens", 0) or 0)
    return CachedAnswer(text, prompt, completion)
