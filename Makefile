# Thin wrapper over the CMake presets (CMakePresets.json).
#   make demo   install missing packages, build Release, run `jig demo`
#   make test   install missing packages, build Release, run every test
#               (JUnit report in build/release/ctest-junit.xml, read by scripts/check-skips)
#   make asan   the tests under AddressSanitizer + UBSan (build/asan)
#   make bench  the Google Benchmark binaries (build/release/bench)
JOBS ?= $(shell nproc)

.PHONY: deps build demo test asan bench clean
deps:
	@bash scripts/install-deps

build: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

demo: build
	./build/release/app/jig demo --out out/demo

test: build
	ctest --preset release -j $(JOBS) --output-junit $(CURDIR)/build/release/ctest-junit.xml

asan: deps
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS)

bench: build
	@for b in build/release/bench/bench_*; do echo "== $$b"; $$b; done

clean:
	rm -rf build out
