# Two commands do all of the set-up on a fresh machine:
#   make report   creates .venv, installs railride with its runtime dependencies only (no test
#                 tool), writes reports/railride-report.pdf
#   make test     also installs the test extras (pytest, pytest-xdist, ruff, hypothesis, pypdf, pdfplumber,
#                 dask), runs ruff, then pytest (every test, the slow ones too, and the docstring examples)
#                 in one process per CPU (pytest-xdist; TEST_WORKERS=0 runs them in this process)
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# pytest-xdist processes: one per CPU (2 on CI: 3.1 min against 5.2 min in one process)
TEST_WORKERS ?= auto

.PHONY: report test install clean

# one stamp per set of packages: the runtime, then the test extras on top of it
$(VENV)/.installed-runtime: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e .
	touch $@

$(VENV)/.installed-test: $(VENV)/.installed-runtime
	$(PY) -m pip install --quiet -e '.[test]'
	touch $@

install: $(VENV)/.installed-runtime

report: $(VENV)/.installed-runtime
	$(VENV)/bin/railride report --out reports/railride-report.pdf

test: $(VENV)/.installed-test
	$(VENV)/bin/ruff check src tests analyses benchmarks
	# one BLAS thread: the tests solve many small systems, where threads only contend (5x slower
	# on a 2-core machine for the FE reference of tests/vehicle/test_flexible.py)
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 $(PY) -m pytest -n $(TEST_WORKERS) --dist loadgroup

clean:
	rm -rf $(VENV) reports/figures reports/*.pdf
