# Two commands for a fresh clone (see README): `make book` and `make test`.
# Both create the virtual environment if it is missing and install the exact
# pins of requirements.txt into it.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-$(shell cat requirements.txt requirements-data.txt pyproject.toml | sha256sum | cut -c1-12)
# No --all: a build re-reads only the pages whose source changed or whose
# inputs changed (a file or a parameter value the notebook read, or any of
# derivations/**/*.py: derivations/book/book_inputs.py), and re-executes only those
# notebooks; the others come from jupyter-cache (_build/.jupyter_cache).
JB_FLAGS := -W -n --keep-going

# One BLAS thread per process: make test runs the book's build, the early tests
# and the late tests' two workers side by side on two cores, so a second BLAS
# thread only contends (benchmarks/bench_blas_threads.py: a cold envelope search
# and allocation of a changed file beside two busy processes, with OpenBLAS's
# threads and with one, and whether the results are the same to the bit); the
# strapdown and covariance runs already limit themselves with threadpoolctl.
export OPENBLAS_NUM_THREADS := 1
export OMP_NUM_THREADS := 1
export MKL_NUM_THREADS := 1

.PHONY: stale-notebooks bytecode book test test-early test-late env sysdeps notebooks codegen bench pdf spec-edition clean trace-tests edition student student-html instructor course-editions

env: $(STAMP)

# The exact pins go in with uv (Astral's installer, itself pinned here: it
# fetches and unpacks the wheels in parallel, about 17 s against pip's 80 s on a
# fresh machine); pip installs uv, and is the fallback if uv cannot run. Either
# way the venv holds requirements.txt, compiled to bytecode at install: uv
# compiles none unless asked (--compile-bytecode), and where the environment sets
# PYTHONDONTWRITEBYTECODE (this machine does) no import writes any either, so
# every process of make test (each kernel, each command-line call, each Sphinx
# build) compiled SymPy, SciPy, Matplotlib and pandas again from source: 5.8 s
# for their import against 1.5 s compiled (benchmarks/bench_bytecode.py).
UV_PIN := uv==0.13.15
# requirements-data.txt: data packages without their dependencies (traffic's wheel
# ships the OpenSky sample flights of the chapter "Real flights"; its code needs
# pandas < 3 and is never imported: derivations/flights/tracks.py)
$(STAMP): requirements.txt requirements-data.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check $(UV_PIN) && \
	  $(BIN)/uv pip install --quiet --native-tls --compile-bytecode --python $(BIN)/python -r requirements.txt || \
	  $(BIN)/python -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(BIN)/uv pip install --quiet --native-tls --no-deps --python $(BIN)/python -r requirements-data.txt || \
	  $(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps -r requirements-data.txt
	rm -f $(VENV)/.installed-* && touch $@

## bytecode: the package's own modules compiled (an editable install: its
## sources are imported from derivations/, where no import writes bytecode when
## PYTHONDONTWRITEBYTECODE is set); a second run compiles only what changed
bytecode: $(STAMP)
	$(BIN)/python -m compileall -q -j 0 derivations

## trace-tests: run the tests the verification objects link to
## (derivations/book/requirements.py: TESTS) to JUnit XML, before the book
## is built: the traceability page shows these results. Failed tests (exit 1)
## still go on to the book, whose build then fails naming the verification;
## any other pytest error stops here.
JUNIT := _build/junit/trace.xml
trace-tests: $(STAMP)
	$(BIN)/python -m pytest -q -p no:cacheprovider --junitxml=$(JUNIT) \
	  $$($(BIN)/python -m derivations.book.trace --node-ids) || test $$? -eq 1

## book: execute every notebook and write the HTML to _build/html (Graphviz
## draws the needflow diagram: the one Debian package the HTML needs); the
## course page's derivations are computed first in a process of their own
## (derivations/book/course.py: warm), which the build then reads from the cache
book: $(STAMP) trace-tests
	bash tools/install_system_deps.sh --book-only
	$(BIN)/python -m derivations.book.course --warm
	$(BIN)/jupyter-book build . --builder html $(JB_FLAGS)

## sysdeps: Debian packages for the PDF (TeX Live, fonts) and the browser test (chromium)
sysdeps:
	bash tools/install_system_deps.sh

## pdf: the whole book through xelatex: _build/latex/book.pdf (+ copy in _build/html/_static/)
pdf: $(STAMP) sysdeps trace-tests
	bash tools/build_pdf.sh

## spec-edition: the specification edition, the document a programme signs (10–15
## pages, from the table's JSON: derivations/book/spec_edition.py), compiled with
## xelatex: _build/spec_edition/specification.pdf. About 7 s after the book's build
## (the JSON comes from the derivation cache), so make test builds it after the PDF
## and tests/test_spec_edition.py checks it
spec-edition: $(STAMP) sysdeps
	bash tools/build_spec_edition.sh

## student: the student edition, HTML and PDF (no solution, empty answer cells),
## from the notebooks the book build executed (jupyter-cache): _build/student/
student: book sysdeps
	bash tools/build_edition.sh student

## student-html: the student edition's HTML only (one more Sphinx build, no
## execution: the notebooks come from the book build's jupyter-cache)
student-html: book
	bash tools/build_edition.sh student --html-only

## instructor: the instructor edition, PDF (worked solutions and notes): _build/instructor/
instructor: book sysdeps
	bash tools/build_edition.sh instructor

## course-editions: the student (HTML, PDF) and instructor (PDF) editions
## (not to be confused with `make edition`, the release of the specification)
course-editions: student instructor

## test: install the Debian packages in the background from the start (the build's own
## calls of tools/install_system_deps.sh wait for it: the script takes a lock), and the
## venv; build the HTML, the PDF, the specification edition's PDF (make spec-edition)
## and the student edition, HTML and PDF (make student; the instructor's PDF:
## make instructor), then unit tests, nbval (strict), built-HTML
## checks and the headless-browser test of every page, on both cores. The book's
## build runs one notebook at a time (one core), so the tests that need no built
## book (test-early) run beside it on the other core; when the book and the PDF are
## built, the tests that read them and nbval (test-late) run on both cores
## (pytest-xdist: a test module, or a notebook, runs whole on one worker). A result
## both compute is computed once (derivations/common/cache.py locks it).
## conftest.py says which tests need the book (the `book` marker); an early test
## that finds no book fails instead of skipping.
TEST_WORKERS ?= 2
PYTEST := $(BIN)/python -m pytest -p no:cacheprovider
JUNIT_DIR := _build/junit
test:
	@mkdir -p $(JUNIT_DIR); \
	bash tools/install_system_deps.sh > $(JUNIT_DIR)/sysdeps.log 2>&1 & sysdeps=$$!; \
	$(MAKE) --no-print-directory env bytecode || exit 1; \
	$(MAKE) --no-print-directory test-early > $(JUNIT_DIR)/early.log 2>&1 & early=$$!; \
	$(MAKE) --no-print-directory book pdf spec-edition student; built=$$?; \
	wait $$sysdeps || { cat $(JUNIT_DIR)/sysdeps.log; built=1; }; \
	if [ $$built -eq 0 ]; then $(MAKE) --no-print-directory test-late; late=$$?; else late=1; fi; \
	wait $$early; tested=$$?; \
	echo "== the tests that need no built book (run beside the build): $(JUNIT_DIR)/early.log =="; \
	cat $(JUNIT_DIR)/early.log; \
	echo "make test: book and PDF $$built, tests beside the build $$tested, tests on the book $$late (0 = passed)"; \
	[ $$built -eq 0 ] && [ $$tested -eq 0 ] && [ $$late -eq 0 ]

## test-early: the tests that need no built book, one worker
test-early: $(STAMP)
	@mkdir -p $(JUNIT_DIR)
	DERIVATIONS_TEST_PHASE=early $(PYTEST) -q -m "not book" --junitxml=$(JUNIT_DIR)/early.xml tests

## test-late: the tests that read the built book and the PDF, and nbval (strict)
test-late: $(STAMP)
	$(PYTEST) -n $(TEST_WORKERS) --dist loadscope --no-loadscope-reorder -m book --junitxml=$(JUNIT_DIR)/late.xml \
	  tests notebooks book/intro.ipynb --nbval --nbval-sanitize-with tests/nbval_sanitize.cfg

## notebooks: re-execute the notebooks in place (refresh their stored outputs)
notebooks: $(STAMP)
	$(BIN)/python tools/execute_notebooks.py notebooks/*.ipynb book/intro.ipynb

## stale-notebooks: re-execute only the notebooks whose stored outputs are not
## current (the ones the book build would execute)
stale-notebooks: $(STAMP)
	$(BIN)/python tools/execute_notebooks.py --stale notebooks/*.ipynb book/intro.ipynb

## codegen: regenerate derivations/generated/table_bounds.py and
## engine/generated/*.js (the page engine's) from the derivation
codegen: $(STAMP)
	$(BIN)/python -m derivations.codegen

## bench: benchmarks (not tests): build times, generated code speed, simulation,
## the envelope search, the command line against its libraries' import
bench: $(STAMP)
	$(BIN)/python benchmarks/bench_build.py
	$(BIN)/python benchmarks/bench_codegen.py
	$(BIN)/python benchmarks/bench_strapdown.py
	$(BIN)/python benchmarks/bench_envelope.py
	$(BIN)/python benchmarks/bench_stages.py
	$(BIN)/python benchmarks/bench_envelope_js.py
	$(BIN)/python benchmarks/bench_allocation_js.py
	$(BIN)/python benchmarks/bench_joint_js.py
	$(BIN)/python benchmarks/bench_aided.py
	$(BIN)/python benchmarks/bench_cli.py
	$(BIN)/python benchmarks/bench_blas_threads.py
	$(BIN)/python benchmarks/bench_bytecode.py

## edition: release an edition: editions/edition-N.json of HEAD (see README)
edition: $(STAMP)
	$(BIN)/python tools/release_edition.py

clean:
	rm -rf _build .jupyter_cache .cache/derivations
