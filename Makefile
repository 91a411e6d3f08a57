# ARPlace: the two commands of the README are `make demo` and `make test`.
# Everything else here is what they are made of.

SHELL := /bin/bash
JOBS ?= $(shell nproc)
BUILD ?= build
SANITIZE_BUILD ?= build-sanitize
# The fuzz step (`fuzz` below): seconds per target (8 keeps `make test` under 15 minutes with its 14
# targets), the time one input may take [s] and the memory the fuzzer may reach [MiB] before
# either counts as a failure. A campaign: make fuzz FUZZ_SECONDS=1800.
FUZZ_SECONDS ?= 8
FUZZ_TIMEOUT ?= 25
FUZZ_RSS_MB ?= 2048
FUZZ_TABLE := tests/fuzz/targets.txt
FUZZ_TARGETS := $(shell awk '/^[a-z]/ {print $$1}' $(FUZZ_TABLE))
CMAKE_FLAGS ?=
RELEASE_FLAGS ?= -DARPLACE_UNITY_BUILD=ON
SANITIZE_FLAGS ?= -DARPLACE_UNITY_BUILD=ON
SANITIZE_CXXFLAGS ?= -O1 -gline-tables-only

# Debian 12 packages the build, tests and demo need (README: "Dependencies").
DEB_PACKAGES := build-essential cmake ninja-build pkg-config \
  libeigen3-dev nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libcairo2-dev \
  libsqlite3-dev zlib1g-dev libpng-dev liburdfdom-dev libsvm-dev libmujoco-dev libqhull-dev liborocos-kdl-dev openmpi-bin \
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev libboost-dev \
  pybind11-dev python3-dev python3-numpy python3-pytest python3-yaml python3-matplotlib

.PHONY: demo test check deps build release-tests sanitize fuzz consumer install bench clean datasets models

demo: build
	./$(BUILD)/apps/arplace demo --out demo_out
	@echo "the chapter-7 case study: demo_out/report.md, a picture per step (demo_out/step*.png), demo_out/demo.json"

# The complete gate (CI runs it): two build trees.
#  - $(BUILD): the release build with g++ (what `make demo` and the benchmarks use), its
#    installed package used by two consumer projects, and the tests that must run uninstrumented;
#  - $(SANITIZE_BUILD): clang with AddressSanitizer and UndefinedBehaviorSanitizer on everything,
#    libFuzzer's coverage on the library: every other test runs there, and the fuzzers, guided by
#    the coverage of the parsers they call.
test: release-tests consumer sanitize fuzz

# The quick tier for the edit loop: the release build with every test, uninstrumented.
check: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DARPLACE_TESTS=all $(RELEASE_FLAGS) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Installs only what is missing (dpkg -s), so a machine that has everything does not need the network.
deps:
	@missing=$$(for p in $(DEB_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:" $$missing; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

# The release tree with the tests that cannot run instrumented (tests/CMakeLists.txt says which).
build: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DARPLACE_TESTS=uninstrumented $(RELEASE_FLAGS) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

release-tests: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The library as a user gets it: installed to a prefix, found by find_package from two separate
# projects, one with the core component alone (Eigen only), one with every component; and the
# installed Python module, imported from the prefix by an example.
consumer: build
	rm -rf $(BUILD)/install
	cmake --install $(BUILD) --prefix $(BUILD)/install > /dev/null
	for c in core full; do \
	  cmake -S tests/cmake_export/$$c -B $(BUILD)/consumer_$$c -G Ninja -DCMAKE_PREFIX_PATH=$(CURDIR)/$(BUILD)/install > /dev/null && \
	  cmake --build $(BUILD)/consumer_$$c || exit 1; \
	done
	./$(BUILD)/consumer_core/arplace_core_consumer
	./$(BUILD)/consumer_full/arplace_consumer $(CURDIR)/$(BUILD)/install/share/arplace/models
	PYTHONPATH=$(BUILD)/install/lib/python3/dist-packages /usr/bin/python3 -P examples/python/query_place.py

sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_COMPILER=clang++ \
	  "-DCMAKE_CXX_FLAGS=$(SANITIZE_CXXFLAGS)" -DARPLACE_SANITIZE=ON -DARPLACE_FUZZ_COVERAGE=ON -DARPLACE_BUILD_FUZZ=ON \
	  -DARPLACE_BUILD_BENCH=OFF -DARPLACE_BUILD_PYTHON=OFF -DARPLACE_TESTS=instrumented $(SANITIZE_FLAGS) $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS)

# Every fuzz target of tests/fuzz/targets.txt under libFuzzer for $(FUZZ_SECONDS) s, starting from
# its seeds (tests/fuzz/seeds/<target>/) and the corpus of earlier runs ($(SANITIZE_BUILD)/corpus_<target>),
# $(JOBS) at a time, each with the max_len of its line in the table; each prints its final coverage
# ("cov": edges covered, "ft": features). An input that takes more than $(FUZZ_TIMEOUT) s (a hang),
# a fuzzer above $(FUZZ_RSS_MB) MiB or a single allocation that large (a blow-up), a crash, a
# sanitizer report or a failed check of the target is a failure; the input is kept as
# $(SANITIZE_BUILD)/fuzz_<target>-crash-... (timeout-, oom-, leak-) for reproduction:
# ./$(SANITIZE_BUILD)/tests/fuzz/fuzz_<target> <that file>. Paths are absolute: fuzz_cli runs in a
# directory of its own.
FUZZ_DIR := $(CURDIR)/$(SANITIZE_BUILD)
fuzz: sanitize
	@for f in $(FUZZ_TARGETS); do \
	  corpus=$(FUZZ_DIR)/corpus_$$f; mkdir -p $$corpus; \
	  cp tests/fuzz/seeds/$$f/* $$corpus/ 2>/dev/null || true; \
	  max_len=$$(awk -v t=$$f '$$1 == t {print $$2}' $(FUZZ_TABLE)); \
	  while [ "$$(jobs -rp | wc -l)" -ge $(JOBS) ]; do wait -n; done; \
	  ( $(FUZZ_DIR)/tests/fuzz/fuzz_$$f -max_total_time=$(FUZZ_SECONDS) -max_len=$$max_len \
	      -timeout=$(FUZZ_TIMEOUT) -rss_limit_mb=$(FUZZ_RSS_MB) -print_final_stats=0 \
	      -artifact_prefix=$(FUZZ_DIR)/fuzz_$$f- $$corpus > $(FUZZ_DIR)/fuzz_$$f.log 2>&1; \
	    echo $$? > $(FUZZ_DIR)/fuzz_$$f.rc ) & \
	done; wait; failed=0; \
	for f in $(FUZZ_TARGETS); do \
	  echo "fuzz_$$f ($(FUZZ_SECONDS) s): $$(grep -E 'DONE|ERROR|SUMMARY' $(FUZZ_DIR)/fuzz_$$f.log | tail -n 1)"; \
	  if [ "$$(cat $(FUZZ_DIR)/fuzz_$$f.rc)" != 0 ]; then tail -n 40 $(FUZZ_DIR)/fuzz_$$f.log; failed=1; fi; \
	done; exit $$failed

# The program, the libraries, headers, CMake package and models under PREFIX (bin/arplace ...).
PREFIX ?= $(HOME)/.local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

bench: build
	./$(BUILD)/apps/arplace bench
	./$(BUILD)/bench/arplace_bench --benchmark_min_time=0.2
	PYTHONPATH=$(BUILD)/python /usr/bin/python3 bench/python_overhead.py $(BUILD) 3

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) demo_out

# The shipped experience of the B21r in MuJoCo (data/*.csv.gz) and its gathering reports: a few
# minutes on two cores (docs/gathering.md "Shipped datasets"). Not part of `make test`.
ARPLACE := ./$(BUILD)/apps/arplace
datasets: build
	rm -rf $(BUILD)/datasets && mkdir -p $(BUILD)/datasets
	for g in side top; do \
	  mkdir -p docs/reports/gather_$$g && $(ARPLACE) gather configs/gather_$$g.yaml --store $(BUILD)/datasets/$$g.sqlite --jobs $(JOBS) \
	    --report docs/reports/gather_$$g --json docs/reports/gather_$$g/gather.json --quiet && \
	  $(ARPLACE) store export --store $(BUILD)/datasets/$$g.sqlite --csv data/$${g}_right.csv.gz || exit 1; \
	done

# The shipped models, learned from the shipped datasets (tests/unit/learn/test_shipped_models.cpp
# checks that this reproduces them), with their reports.
models: build
	for g in side top; do \
	  mkdir -p docs/reports/learn_$${g}_right && $(ARPLACE) learn --store data/$${g}_right.csv.gz --grasp $$g --arm right --out models/$${g}_right.gsm.json \
	    --report docs/reports/learn_$${g}_right --json docs/reports/learn_$${g}_right/learn.json || exit 1; \
	done
