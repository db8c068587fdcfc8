"""How to reach an LLM: the model string, the endpoint, time limits, retries and the cache.

:class:`LLMConfig` is the one setting object every LLM user takes. The model is a litellm model
string (``openai/gpt-4o-mini``, ``ollama/llama3.2``, ``openai/ALIAS`` with ``api_base`` for an
OpenAI-compatible server such as llama.cpp's); keys come from the provider's usual environment
variables (``OPENAI_API_KEY``, ``ANTHROPIC_API_KEY``...), never from this object, so a config can
be logged and written into a report.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

CacheMode = Literal["readwrite", "replay", "off"]

DEFAULT_CACHE_DIR = Path(".walle-cache") / "llm"


class LLMConfig(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    model: str = Field(min_length=1, description="litellm model string, e.g. openai/gpt-4o-mini")
    api_base: str | None = Field(default=None, description="endpoint of a self-hosted server, e.g. http://127.0.0.1:8080/v1")
    timeout: float = Field(default=60.0, gt=0, description="seconds one request may take")
    max_attempts: int = Field(default=4, ge=1, description="tries of one request, counting the first")
    backoff_seconds: float = Field(default=1.0, ge=0, description="wait before the first retry; doubles each time")
    backoff_max_seconds: float = Field(default=20.0, ge=0)
    temperature: float = Field(default=0.0, ge=0)
    seed: int | None = Field(default=0, description="sent where the backend accepts one")
    max_tokens: int = Field(default=512, ge=1)
    cache_mode: CacheMode = "readwrite"
    cache_dir: Path = DEFAULT_CACHE_DIR
    connect_timeout: float = Field(default=3.0, gt=0, description="seconds the preflight waits for the endpoint")

    @field_validator("model")
    @classmethod
    def _model_has_provider_or_name(cls, value: str) -> str:
        value = value.strip()
        if not value or any(c.isspace() for c in value):
            raise ValueError(f"expected a litellm model string such as openai/gpt-4o-mini, got {value!r}")
        return value

    @property
    def provider(self) -> str | None:
        """The provider prefix of the model string (``openai`` in ``openai/gpt-4o-mini``), if any."""
        return self.model.split("/", 1)[0] if "/" in self.model else None
