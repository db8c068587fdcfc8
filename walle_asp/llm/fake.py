"""A scripted LLM behind litellm, for tests: answers from a script, or raises litellm's errors.

    script = fake.script("induce-ok", ["- A table needs 2 wood.", fake.Raise("RateLimitError")])
    LLMClient(LLMConfig(model=script.model))        # model "walle-fake/induce-ok"

Each request takes the next step: a string is the answer, a callable gets the messages and
returns the answer, a :class:`Raise` raises the named litellm exception
(``RateLimitError``, ``Timeout``, ``APIConnectionError``, ``InternalServerError``,
``AuthenticationError``, ``BadRequestError``...). A script that runs out raises
``BadRequestError`` saying so. ``script.requests`` keeps every message list received, ``script.parameters`` the parameters
and timeout of each.

The provider is registered in ``litellm.custom_provider_map``, so a fake request goes through
litellm's real completion path (parameter handling, exception mapping, response objects).
Token counts are word counts, deterministic.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Union

PROVIDER = "walle-fake"


@dataclass(frozen=True)
class Raise:
    error: str
    message: str = "scripted failure"


Step = Union[str, Raise, Callable[[list[dict]], str]]


@dataclass
class Script:
    name: str
    steps: list[Step]
    requests: list[list[dict]] = field(default_factory=list)
    parameters: list[dict] = field(default_factory=list)

    @property
    def model(self) -> str:
        return f"{PROVIDER}/{self.name}"

    @property
    def remaining(self) -> int:
        return len(self.steps) - len(self.requests)


_scripts: dict[str, Script] = {}
_lock = threading.Lock()


def script(name: str, steps: Sequence[Step]) -> Script:
    """Register (or replace) the script answering model ``walle-fake/NAME``."""
    made = Script(name, list(steps))
    with _lock:
        _scripts[name] = made
    return made


def _words(text: str) -> int:
    return len(text.split())


def _make_handler(litellm: Any):
    class ScriptedLLM(litellm.CustomLLM):
        def completion(self, model: str, messages: list, *args: Any, **kwargs: Any):
            name = model.split("/", 1)[-1]
            with _lock:
                current = _scripts.get(name)
                if current is None:
                    raise litellm.BadRequestError(message=f"no fake script named {name!r}", model=model, llm_provider=PROVIDER)
                index = len(current.requests)
                current.requests.append([dict(m) for m in messages])
                current.parameters.append({**(kwargs.get("optional_params") or {}), "timeout": kwargs.get("timeout")})
            if index >= len(current.steps):
                raise litellm.BadRequestError(
                    message=f"fake script {name!r} has no answer left ({len(current.steps)} scripted)", model=model, llm_provider=PROVIDER
                )
            step = current.steps[index]
            if isinstance(step, Raise):
                error = getattr(litellm, step.error)
                raise error(message=step.message, model=model, llm_provider=PROVIDER)
            text = step(messages) if callable(step) else step
            prompt = sum(_words(str(m.get("content", ""))) for m in messages)
            return litellm.ModelResponse(
                model=model,
                choices=[{"index": 0, "finish_reason": "stop", "message": {"role": "assistant", "content": text}}],
                usage={"prompt_tokens": prompt, "completion_tokens": _words(text), "total_tokens": prompt + _words(text)},
            )

    return ScriptedLLM()


def register(litellm: Any) -> None:
    """Add the scripted provider to ``litellm.custom_provider_map`` (keeping other entries)."""
    entries = [e for e in (litellm.custom_provider_map or []) if e.get("provider") != PROVIDER]
    entries.append({"provider": PROVIDER, "custom_handler": _make_handler(litellm)})
    litellm.custom_provider_map = entries
