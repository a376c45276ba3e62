# The README's two set-up commands: `make demo` and `make test`.
BUILD   ?= build
WERROR  ?= OFF
JOBS    ?= $(shell nproc)

SANITIZE ?=
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60

.PHONY: all deps configure build test demo bench fuzz lint clean

all: build

deps:
	@bash scripts/install-deps.sh --quiet

# Configure once; later runs only rebuild what changed (ninja decides).
configure: deps
	@if [ ! -f $(BUILD)/build.ninja ]; then \
	  cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DKFGI_WERROR=$(WERROR); \
	fi

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# SANITIZE=1: the unit tests, built in build-sanitize with AddressSanitizer and UBSan.
ifeq ($(SANITIZE),1)
test: deps
	@if [ ! -f build-sanitize/build.ninja ]; then \
	  cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Release -DKFGI_WERROR=$(WERROR) -DKFGI_SANITIZE=ON; \
	fi
	@cmake --build build-sanitize -j $(JOBS) --target unit-tests
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir build-sanitize -L unit --output-on-failure -j $(JOBS)
else
test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
endif

# The libFuzzer targets (clang-19), FUZZ_SECONDS each: make fuzz FUZZ_SECONDS=600
fuzz: deps
	@if [ ! -f $(FUZZ_BUILD)/build.ninja ]; then \
	  CXX=clang++-19 cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DKFGI_FUZZ=ON; \
	fi
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz-all
	@bash scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

# clang-format and clang-tidy (scripts/lint.sh; .clang-format, .clang-tidy).
lint: build
	@bash scripts/lint.sh $(BUILD)

demo: build
	@bash scripts/demo.sh $(BUILD)

bench: build
	@bash bench/run-all.sh $(BUILD)

clean:
	rm -rf $(BUILD) build-sanitize $(FUZZ_BUILD)
