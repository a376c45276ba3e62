# The README's two set-up commands: `make demo` and `make test`.
BUILD   ?= build
WERROR  ?= OFF
JOBS    ?= $(shell nproc)

.PHONY: all deps configure build test demo bench clean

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

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

demo: build
	@bash scripts/demo.sh $(BUILD)

bench: build
	@bash bench/run-all.sh $(BUILD)

clean:
	rm -rf $(BUILD)
