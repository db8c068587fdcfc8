# The README's two commands: `make demo` and `make test`. Each sets up what it needs on a fresh
# machine (a virtualenv in .venv, the Python packages, Debian's swi-prolog-nox) and then runs.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: setup demo test bench clean system-deps llm-setup

system-deps:
	@command -v swipl >/dev/null 2>&1 || { \
	  echo "installing Debian's swi-prolog-nox" >&2; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq swi-prolog-nox >/dev/null; }

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip >/dev/null 2>&1 || true
	$(PY) -m pip install -q -e '.[test]'
	@touch $(STAMP)

setup: system-deps $(STAMP)

demo: setup
	$(VENV)/bin/walle-asp demo

# The local LLM (llama.cpp built from source, about 8 minutes the first time) for the real-model test.
llm-setup: setup
	bash .ci/setup-llm.sh $(VENV)

test: setup llm-setup
	$(PY) -m pytest

bench: setup
	$(PY) benchmarks/check.py
	$(PY) benchmarks/select.py
	$(PY) benchmarks/select.py --sweep
	$(PY) benchmarks/worldmodel.py
	$(PY) benchmarks/env.py

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
