# Everything bootstraps .venv from PyPI; nothing needs installing by hand.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
OUT    ?= out

.PHONY: report test bench clean browser

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

report: $(STAMP)
	$(VENV)/bin/robocheck report --out $(OUT)

test: $(STAMP) browser
	$(PY) -m pytest -q

# Debian's chromium, which the browser tests drive through Playwright (Playwright's
# own browser download cannot work here).  Installed as root (CI); elsewhere the
# browser tests skip with a note, except under CI=true where they fail.
browser:
	@command -v chromium >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ]; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	  else echo "chromium is not installed: the browser tests will skip (apt-get install chromium)"; fi; }

bench: $(STAMP)
	$(PY) benchmarks/run.py

clean:
	rm -rf $(OUT) $(VENV) build *.egg-info
