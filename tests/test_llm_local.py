"""The LLM path for real: SmolLM2 served by llama.cpp on 127.0.0.1, driven through litellm.

The model (135M parameters) is weak; this test checks the path, not the model's insight:
real requests with real token counts, every candidate through the gate, the batch's counts
adding up, a replay from the cache giving the same batch, and the server stopped afterwards.
"""

from __future__ import annotations

import socket

import pytest

import os  # noqa: E402

if os.environ.get("CI") == "true":
    import llama_cpp  # noqa: F401  -- on CI the real model must run: make test installs it
else:
    pytest.importorskip("llama_cpp", reason="llama_cpp is not importable: run .ci/setup-llm.sh to install the local model")

from walle_asp.llm import LLMClient, ProposeOptions, propose, translate_rule  # noqa: E402
from walle_asp.llm.server import LocalModelServer  # noqa: E402
from walle_asp.records import Transition  # noqa: E402
from walle_asp.rulefile import gate_text  # noqa: E402

WRONG = [
    Transition(id="w1", before=["has(wood,2)", "near(tree)"], action="place(table)", success=False, feedback="You need more wood."),
    Transition(id="w2", before=["has(wood,1)", "near(table)"], action="make(wood_pickaxe)", success=False),
]
RIGHT = [Transition(id="r1", before=["has(wood,4)", "near(tree)"], action="place(table)", success=True)]
OPTIONS = ProposeOptions(max_rules=1, repair_attempts=1)


def test_proposer_against_a_real_local_model(tmp_path):
    with LocalModelServer() as server:
        config = server.llm_config(cache_mode="readwrite", cache_dir=tmp_path, max_tokens=96, timeout=60)
        client = LLMClient(config)
        batch = propose(WRONG, RIGHT, "", config, client=client, options=OPTIONS)
        translation = translate_rule("Placing a table fails when the player has fewer than 3 wood.", WRONG, config, client=client, options=OPTIONS)
        port = server.port
    assert client.usage.requests >= 2 and client.usage.prompt_tokens > 100 and client.usage.completion_tokens > 0
    assert batch.proposals == batch.valid + batch.rejected == len(batch.rules_induced)
    assert batch.repaired <= batch.valid and batch.repair_requests <= batch.proposals * OPTIONS.repair_attempts
    for candidate in (*batch.candidates, *translation.candidates):
        assert gate_text(candidate.clause, "again").rules[0].id == candidate.rule_id
    for rejection in (*batch.rejections, *([translation.rejection] if translation.rejection else [])):
        assert rejection.problems and rejection.answer is not None
    assert bool(translation.candidates) != bool(translation.rejection)

    replay = config.model_copy(update={"cache_mode": "replay", "api_base": None})
    again = propose(WRONG, RIGHT, "", replay, options=OPTIONS)
    assert again.candidates == batch.candidates and again.rules_induced == batch.rules_induced
    assert again.usage["requests"] == 0 and again.usage["cache_hits"] == batch.usage["requests"]

    with socket.socket() as probe:
        assert probe.connect_ex(("127.0.0.1", port)) != 0, "the server still listens after the context exited"


def test_a_server_that_cannot_load_its_model_is_reported_and_stopped(tmp_path):
    from walle_asp.errors import LLMError

    not_a_model = tmp_path / "broken.gguf"
    not_a_model.write_bytes(b"this is not a GGUF file")
    server = LocalModelServer(not_a_model, start_timeout=60)
    with pytest.raises(LLMError, match="the local model server exited with code"):
        server.start()
    assert server._process is None
