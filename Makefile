# Everything bootstraps .venv from PyPI; nothing needs installing by hand.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
OUT    ?= out

.PHONY: report test bench clean browser bytecode

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

# The project's own bytecode (__pycache__, git-ignored).  An editable install compiles
# none, and where PYTHONDONTWRITEBYTECODE is set (this machine, CI) Python never writes
# it: every robocheck process, and every worker of its pool, compiled each module it
# imported again -- about 1 s of CPU in a report.  Up to date, this takes 0.1 s.
bytecode: $(STAMP)
	$(PY) -m compileall -q analyses cli reports benchmarks

report: bytecode
	$(VENV)/bin/robocheck report --out $(OUT)

# Two workers, each test file whole on one of them (its module fixtures made once): the
# suite is mostly one-threaded Python, so on 2 cores this takes 0.7 of a serial run.
# The heavy shared runs (tests/report_run.py) are made once for both workers.
PYTEST_WORKERS ?= 2
test: bytecode browser
	$(PY) -m pytest -q -n $(PYTEST_WORKERS) --dist loadfile

# The real programs the suite drives: Debian's chromium (the browser tests, through
# Playwright, whose own browser download cannot work here) and poppler-utils' pdftoppm
# (the PDF page-image tests).  Installed as root (CI); elsewhere those tests skip with a
# note, except under CI=true where they fail.
DEBIAN_TOOLS := chromium:chromium pdftoppm:poppler-utils
browser:
	@missing=""; for t in $(DEBIAN_TOOLS); do \
	  command -v $${t%%:*} >/dev/null 2>&1 || missing="$$missing $${t#*:}"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "not installed:$$missing: some tests will skip (apt-get install$$missing)"; fi; fi

BENCH_STAMP := $(VENV)/.bench-stamp
$(BENCH_STAMP): $(STAMP)
	$(PY) -m pip install --quiet -e '.[bench]'
	touch $(BENCH_STAMP)

# the speed table; the bench extra brings the peer (MuJoCo) a user would compare with
bench: bytecode $(BENCH_STAMP)
	$(PY) benchmarks/run.py

clean:
	rm -rf $(OUT) $(VENV) build *.egg-info
