# The NBV testbed: the README's commands.
#   make demo   install missing Debian packages, build Release, run the default experiment
#   make test   the same set-up, then every ctest label (unit, render, integration, hw, browser)
#   make bench  build and run the Google Benchmarks; JSON goes to build/bench/
#   make test-sanitize  every ctest test again, built with AddressSanitizer and
#               UndefinedBehaviorSanitizer in build-sanitize/ (no benchmarks)
#   make test-sanitize-ci  the same for the tests in tests/sanitizer/ci_tests.txt only,
#               building only their targets: CI's sanitizer stage (.ci/run), sized to
#               fit its 30 minutes
#   make fuzz   build the libFuzzer targets (clang, build-fuzz/) and run each FUZZ_SECONDS

BUILD      ?= build
JOBS       ?= $(shell nproc)
NBV_WERROR ?= OFF
PACKAGES   := $(shell sed -e 's/\#.*//' .ci/debian-packages.txt)
NBV        := $(BUILD)/experiments/nbv
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= config models database calibration replay er1

.PHONY: all deps configure build demo test test-sanitize test-sanitize-ci bench clean
.PHONY: fuzz

all: build

# Installs only the packages that are missing, so it is quick and offline when all are there.
deps:
	@missing=$$(for p in $(PACKAGES); do \
	    dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "deps: installing missing Debian packages:" $$missing; \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=; \
	  elif command -v sudo >/dev/null; then SUDO=sudo; \
	  else echo "deps: not root and no sudo; install as root: apt-get install $$missing" >&2; exit 1; fi; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "deps: all Debian packages present"; fi

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DNBV_WERROR=$(NBV_WERROR)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The paper's first trial (experiments/configs/paper_box4.yaml) in simulation, headless;
# trains the model database first when it is missing. Results and figures: runs/demo/;
# ends with the path of the run viewer, runs/demo/view.html.
demo: build
	$(NBV) doctor
	rm -rf runs/demo
	$(NBV) run experiments/configs/paper_box4.yaml --out runs/demo
	$(NBV) view runs/demo
	@echo "demo: open file://$(CURDIR)/runs/demo/view.html in a browser (the run viewer)"

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The sanitizer tree (cmake/NbvSanitizers.cmake): any ASan/UBSan/LSan report fails its test.
# Leaks inside uninstrumented Debian libraries are suppressed in tests/sanitizer/lsan.supp.
# SANITIZE_CTEST_ARGS passes a selection to ctest (e.g. -R model_database); empty: every test.
SANITIZE_BUILD ?= build-sanitize
SANITIZE_CTEST_ARGS ?=
SANITIZE_ENV   := ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_init_order=1 \
                  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
                  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizer/lsan.supp:print_suppressions=0

SANITIZE_CONFIGURE = cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=Release \
      -DNBV_WERROR=$(NBV_WERROR) -DNBV_SANITIZE=address,undefined -DNBV_BUILD_BENCHMARKS=OFF \
      -DNBV_PCH=ON

test-sanitize: deps
	$(SANITIZE_CONFIGURE)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	$(SANITIZE_ENV) ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS) $(SANITIZE_CTEST_ARGS)

# CI's selection: each line of tests/sanitizer/ci_tests.txt names a test whose target has
# the same name (nbv_add_test); only those targets (and what they link) are built, and ctest
# runs exactly those tests (-R ^(a|b|...)$$; none of them needs a fixture).
SANITIZE_CI_TESTS := $(shell sed -e 's/\#.*//' tests/sanitizer/ci_tests.txt)
empty :=
space := $(empty) $(empty)
test-sanitize-ci: deps
	$(SANITIZE_CONFIGURE)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target $(SANITIZE_CI_TESTS)
	$(SANITIZE_ENV) ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS) \
	  -R '^($(subst $(space),|,$(strip $(SANITIZE_CI_TESTS))))$$'

bench: build
	@mkdir -p $(BUILD)/bench
	@set -e; for b in $(BUILD)/tests/bench/nbv_bench_*; do \
	  n=$$(basename $$b); echo "== $$n"; \
	  $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
	      --benchmark_out=$(BUILD)/bench/$$n.json --benchmark_out_format=json; \
	done; echo "bench: results in $(BUILD)/bench/"

# Every fuzz target (or FUZZ_TARGETS; tests/fuzz/README.md) for FUZZ_SECONDS after replaying its corpus, in a
# clang tree of its own (libFuzzer, AddressSanitizer, UBSan); prints execs and crashes.
fuzz: deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Release -DNBV_WERROR=$(NBV_WERROR) \
	  -DNBV_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target nbv_fuzz_all
	tests/fuzz/run_fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD)
