"""The LLM client through litellm's real call path, with the scripted fake provider."""

from __future__ import annotations

import json
import socket

import pytest

from walle_asp.errors import LLMConfigError, LLMError
from walle_asp.llm import LLMClient, LLMConfig
from walle_asp.llm import fake
from walle_asp.llm.cache import request_key

HELLO = [{"role": "user", "content": "Say hello"}]


def make_client(tmp_path, steps, name, sleeps=None, **overrides):
    script = fake.script(name, steps)
    settings = {"cache_mode": "off", "cache_dir": tmp_path / "cache", "backoff_seconds": 1.0, **overrides}
    waits = sleeps if sleeps is not None else []
    return script, LLMClient(LLMConfig(model=script.model, **settings), sleep=waits.append)


def test_answer_usage_and_parameters_reach_litellm(tmp_path):
    script, client = make_client(tmp_path, ["hello there"], "plain", timeout=7.5, seed=11)
    answer = client.complete(HELLO, prompt_version="v1")
    assert answer.text == "hello there" and not answer.cached
    assert (client.usage.requests, client.usage.prompt_tokens, client.usage.completion_tokens) == (1, 2, 2)
    sent = script.parameters[0]
    assert sent["temperature"] == 0 and sent["seed"] == 11 and sent["max_retries"] == 0
    assert sent["timeout"] == 7.5


def test_rate_limit_is_retried_with_backoff_then_succeeds(tmp_path):
    sleeps: list[float] = []
    script, client = make_client(
        tmp_path, [fake.Raise("RateLimitError"), fake.Raise("RateLimitError"), fake.Raise("InternalServerError"), "ok"], "rate", sleeps
    )
    assert client.complete(HELLO, prompt_version="v1").text == "ok"
    assert sleeps == [1.0, 2.0, 4.0]
    assert client.usage.retries == 3 and client.usage.requests == 1
    assert script.remaining == 0


def test_backoff_is_capped(tmp_path):
    sleeps: list[float] = []
    _, client = make_client(
        tmp_path, [fake.Raise("APIConnectionError")] * 3 + ["ok"], "capped", sleeps, backoff_seconds=3.0, backoff_max_seconds=5.0
    )
    client.complete(HELLO, prompt_version="v1")
    assert sleeps == [3.0, 5.0, 5.0]


def test_timeouts_give_up_after_max_attempts(tmp_path):
    sleeps: list[float] = []
    script, client = make_client(tmp_path, [fake.Raise("Timeout", "request timed out")] * 5, "slow", sleeps, max_attempts=3)
    with pytest.raises(LLMError, match=r"failed after 3 attempts \(Timeout: .*request timed out\)"):
        client.complete(HELLO, prompt_version="v1", purpose="rule translation")
    assert len(script.requests) == 3 and len(sleeps) == 2


def test_bad_request_is_not_retried(tmp_path):
    sleeps: list[float] = []
    script, client = make_client(tmp_path, [fake.Raise("BadRequestError", "context too long"), "never"], "bad", sleeps)
    with pytest.raises(LLMError, match=r"not retried \(BadRequestError: .*context too long\)") as caught:
        client.complete(HELLO, prompt_version="v1")
    assert not isinstance(caught.value, LLMConfigError)
    assert len(script.requests) == 1 and sleeps == []


def test_authentication_failure_is_a_config_error_and_not_retried(tmp_path):
    script, client = make_client(tmp_path, [fake.Raise("AuthenticationError", "invalid api key"), "never"], "auth")
    with pytest.raises(LLMConfigError, match="refused the credentials.*invalid api key"):
        client.complete(HELLO, prompt_version="v1")
    assert len(script.requests) == 1


def test_missing_key_is_named_before_any_request(tmp_path, monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    client = LLMClient(LLMConfig(model="openai/gpt-4o-mini", cache_dir=tmp_path))
    with pytest.raises(LLMConfigError, match="environment variable OPENAI_API_KEY is not set"):
        client.preflight()
    monkeypatch.delenv("ANTHROPIC_API_KEY", raising=False)
    with pytest.raises(LLMConfigError, match="ANTHROPIC_API_KEY"):
        LLMClient(LLMConfig(model="anthropic/claude-3-5-haiku-20241022", cache_dir=tmp_path)).preflight()


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_unreachable_endpoint_is_named(tmp_path, monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    url = f"http://127.0.0.1:{_closed_port()}/v1"
    client = LLMClient(LLMConfig(model="openai/local", api_base=url, cache_dir=tmp_path, connect_timeout=1.0))
    with pytest.raises(LLMConfigError, match=f"LLM endpoint {url} is unreachable"):
        client.preflight()


def test_ollama_needs_no_key_but_a_reachable_server(tmp_path, monkeypatch):
    monkeypatch.delenv("OLLAMA_API_BASE", raising=False)
    url = f"http://127.0.0.1:{_closed_port()}"
    with pytest.raises(LLMConfigError, match=f"LLM endpoint {url} is unreachable"):
        LLMClient(LLMConfig(model="ollama/llama3.2", api_base=url, cache_dir=tmp_path, connect_timeout=1.0)).preflight()


def test_unknown_provider_is_a_config_error(tmp_path):
    with pytest.raises(LLMConfigError, match="litellm cannot route it.*expected provider/model"):
        LLMClient(LLMConfig(model="nosuchprovider/some-model", cache_dir=tmp_path)).preflight()


def test_model_string_with_spaces_is_refused():
    with pytest.raises(ValueError, match="expected a litellm model string"):
        LLMConfig(model="gpt 4o")


def test_cache_readwrite_answers_the_second_time_from_disk(tmp_path):
    script, client = make_client(tmp_path, ["first answer"], "rw", cache_mode="readwrite")
    assert client.complete(HELLO, prompt_version="v1").text == "first answer"
    again = client.complete(HELLO, prompt_version="v1")
    assert again.text == "first answer" and again.cached
    assert client.usage.cache_hits == 1 and client.usage.requests == 1 and len(script.requests) == 1
    entries = list((tmp_path / "cache").rglob("*.json"))
    assert len(entries) == 1
    entry = json.loads(entries[0].read_text())
    assert entry["request"]["messages"] == HELLO and entry["request"]["prompt_version"] == "v1"
    assert entries[0].name == f"{entry['key']}.json" and not list((tmp_path / "cache").rglob("*.tmp"))


def test_cache_replay_answers_without_key_or_provider(tmp_path, monkeypatch):
    _, writer = make_client(tmp_path, ["recorded"], "replayed", cache_mode="readwrite")
    writer.complete(HELLO, prompt_version="v1")
    script, replayer = make_client(tmp_path, [], "replayed", cache_mode="replay")
    assert replayer.complete(HELLO, prompt_version="v1").text == "recorded"
    assert script.requests == []
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    LLMClient(LLMConfig(model="openai/gpt-4o-mini", cache_mode="replay", cache_dir=tmp_path)).preflight()


def test_cache_replay_miss_is_a_clear_error(tmp_path):
    _, writer = make_client(tmp_path, ["recorded"], "miss", cache_mode="readwrite")
    writer.complete(HELLO, prompt_version="v1")
    _, replayer = make_client(tmp_path, [], "miss", cache_mode="replay")
    with pytest.raises(LLMError, match=r"replay: no cached answer for rule induction to walle-fake/miss \(v2\).*run once with cache mode readwrite"):
        replayer.complete(HELLO, prompt_version="v2", purpose="rule induction")


def test_cache_off_neither_reads_nor_writes(tmp_path):
    script, client = make_client(tmp_path, ["one", "two"], "off", cache_mode="off")
    assert [client.complete(HELLO, prompt_version="v1").text for _ in range(2)] == ["one", "two"]
    assert len(script.requests) == 2 and not (tmp_path / "cache").exists()


def test_unreadable_cache_entry_is_a_miss(tmp_path):
    script, client = make_client(tmp_path, ["fresh"], "corrupt", cache_mode="readwrite")
    key = request_key(script.model, HELLO, client._parameters(), "v1")
    path = tmp_path / "cache" / key[:2] / f"{key}.json"
    path.parent.mkdir(parents=True)
    path.write_text("{not json")
    assert client.complete(HELLO, prompt_version="v1").text == "fresh"
    assert json.loads(path.read_text())["response"]["text"] == "fresh"


def test_cache_key_covers_model_messages_parameters_and_prompt_version():
    base = request_key("m", HELLO, {"temperature": 0, "seed": 0}, "v1")
    assert base == request_key("m", [dict(reversed(list(HELLO[0].items())))], {"seed": 0, "temperature": 0}, "v1")
    assert len({base, request_key("m2", HELLO, {"temperature": 0, "seed": 0}, "v1"),
                request_key("m", [{"role": "user", "content": "Say hi"}], {"temperature": 0, "seed": 0}, "v1"),
                request_key("m", HELLO, {"temperature": 0, "seed": 1}, "v1"),
                request_key("m", HELLO, {"temperature": 0, "seed": 0}, "v2")}) == 5


def test_script_that_runs_out_says_so(tmp_path):
    _, client = make_client(tmp_path, ["only"], "short")
    client.complete(HELLO, prompt_version="v1")
    with pytest.raises(LLMError, match="has no answer left"):
        client.complete(HELLO, prompt_version="v1")
