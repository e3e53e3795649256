# The two commands a new user types: `make demo` and `make test`. Each creates .venv when it
# is missing and installs the package with what it needs; nothing else is required.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
OUT    ?= out/demo

.PHONY: demo test install bench compare render-deps browser-deps clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	$(BIN)/python -m activecab.warm   # compile the numba kernels into their cache once
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/activecab simulate --out $(OUT) --overwrite
	@echo "report: $(OUT)/report.html"

test: $(STAMP) browser-deps
	$(BIN)/python -m pytest -n 2 -q

# Chromium for the reports' headless-browser tests (tests/report/test_browser.py), from
# Debian's packages where root and apt-get are available; elsewhere those tests are
# skipped with the reason.
browser-deps:
	@if command -v chromium >/dev/null 2>&1; then :; \
	elif command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	  { apt-get update -qq && apt-get install -y -qq --no-install-recommends chromium >/dev/null; } \
	  || echo "browser-deps: apt-get could not install chromium; the browser tests are skipped"; \
	else echo "browser-deps: no root apt-get here; install chromium for the browser tests (skipped without it)"; fi

# The multibody comparison (thesis 3.10.3) with its rendered picture and animation: the
# headless EGL libraries come from Debian's packages (skipped with a note where apt-get is
# not available; the command then reports that it cannot render and writes the rest).
render-deps:
	@if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	  dpkg -s libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1 libopengl0 >/dev/null 2>&1 || \
	  { apt-get update -qq && apt-get install -y -qq libegl1 libegl-mesa0 libgl1-mesa-dri \
	    libgbm1 libopengl0 >/dev/null; }; \
	else echo "render-deps: no root apt-get here; install libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1 libopengl0 for pictures"; fi

compare: $(STAMP) render-deps
	$(BIN)/activecab compare-models --out out/compare --overwrite

bench: $(STAMP)
	@for b in benchmarks/*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) out build dist src/*.egg-info .pytest_cache .hypothesis
	find . -name __pycache__ -type d -prune -exec rm -rf {} +
