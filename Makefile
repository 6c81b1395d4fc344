# fogdesign: `make run` opens the editor, `make test` runs the whole suite.
# Both set up what they need on first use (Debian packages, .venv) and are quick the second time.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
SCENE  ?= scenes/countryside.json
DESIGN ?= scenes/fig8-point-potentials.json

.PHONY: run test bench bench-core bench-editor screenshots scenes clean

$(VENV)/.stamp-base: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[gui]'
	touch $@

$(VENV)/.stamp-test: $(VENV)/.stamp-base
	$(PY) -m pip install -q -e '.[gui,test]'
	touch $@

.stamp-system-run: scripts/system-deps.sh
	bash scripts/system-deps.sh run
	touch $@

.stamp-system-test: scripts/system-deps.sh
	bash scripts/system-deps.sh test
	touch $@

run: .stamp-system-run $(VENV)/.stamp-base
	$(VENV)/bin/fogdesign edit $(DESIGN) --scene $(SCENE)

# three.js and the Godot web build (pinned) for the shader exports' browser tests, into a cache folder
NPM_CACHE := .cache/npm
$(NPM_CACHE)/.stamp: scripts/npm-deps.sh
	bash scripts/npm-deps.sh $(NPM_CACHE)
	touch $@

# one test process per core (pytest-xdist), each starting an Xvfb of its own (pytest-xvfb, sized in pyproject.toml)
TEST_WORKERS ?= auto

test: .stamp-system-test $(VENV)/.stamp-test $(NPM_CACHE)/.stamp
	$(PY) -m pytest -q -n $(TEST_WORKERS) $(PYTEST_ARGS)

bench: $(VENV)/.stamp-base
	$(VENV)/bin/fogdesign bench

bench-core: $(VENV)/.stamp-base
	$(PY) benchmarks/core_integrals.py

bench-editor: .stamp-system-test $(VENV)/.stamp-base
	xvfb-run -a -s "-screen 0 1920x1080x24" $(VENV)/bin/fogdesign bench-editor

screenshots: .stamp-system-test $(VENV)/.stamp-test
	xvfb-run -a -s "-screen 0 1920x1080x24" $(PY) scripts/screenshots.py

scenes: $(VENV)/.stamp-base
	$(PY) scenes/build_scenes.py

clean:
	rm -rf $(VENV) .stamp-system-* .pytest_cache .hypothesis
