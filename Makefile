# flexode — the two quick-start commands and a few more.
#   make demo   install what is missing, build, run the tow case 2, say where the plots are
#   make test   install what is missing, build, run the whole CTest suite
BUILD ?= build
JOBS  ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=RelWithDebInfo
DEMO_OUT ?= out/case2
DEMO_FLAGS ?= --video

.PHONY: all deps build demo test test-asan test-fuzz test-tsan test-mutation bench update-golden clean
all: build

deps:
	@bash tools/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) > $(BUILD).cmake.log 2>&1 || { cat $(BUILD).cmake.log; exit 1; }
	@cmake --build $(BUILD) -j$(JOBS)

demo: build
	$(BUILD)/bin/flexode-tow --case 2 $(DEMO_FLAGS) --out $(DEMO_OUT)
	@echo "demo: plots in $(DEMO_OUT)/plots/ (tow.png, deflection.png, tension.png, phi.png, distance.png, energy.png)"
	@[ -f $(DEMO_OUT)/video.mp4 ] && echo "demo: movie $(DEMO_OUT)/video.mp4 (frames in $(DEMO_OUT)/frames/)" || true
	@[ -f $(DEMO_OUT)/video.webp ] && echo "demo: movie $(DEMO_OUT)/video.webp (animated WebP: open it in a web browser)" || true

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS) -LE mutation

# Mutants of flex/, engine/ and scenarios/ must each fail a test (tests/mutation/, docs/verification.md).
test-mutation: build
	@cd $(BUILD) && ctest --output-on-failure -L mutation

# The same suite under AddressSanitizer + UndefinedBehaviorSanitizer.
test-asan: deps
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DFX_SANITIZE=ON > build-asan.cmake.log 2>&1 || { cat build-asan.cmake.log; exit 1; }
	@cmake --build build-asan -j$(JOBS)
	@cd build-asan && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  ctest --output-on-failure -j$(JOBS) -LE "slurm"

# libFuzzer harnesses (tests/fuzz) under ASan + UBSan, FUZZ_SECONDS each (needs clang).
FUZZ_SECONDS ?= 25
FUZZ_TARGETS = fuzz_config fuzz_spec fuzz_expr fuzz_png fuzz_scene
test-fuzz: deps
	@CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFX_FUZZ=ON -DFX_FUZZ_SECONDS=$(FUZZ_SECONDS) > build-fuzz.cmake.log 2>&1 || { cat build-fuzz.cmake.log; exit 1; }
	@cmake --build build-fuzz -j$(JOBS) --target $(FUZZ_TARGETS)
	@cd build-fuzz && ctest --output-on-failure -L fuzz

# ThreadSanitizer over the frame writer thread: the image tests (and the
# fault tests that write frames) in build-tsan/.
test-tsan: deps
	@cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFX_TSAN=ON > build-tsan.cmake.log 2>&1 || { cat build-tsan.cmake.log; exit 1; }
	@cmake --build build-tsan -j$(JOBS)
	@cd build-tsan && TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" ctest --output-on-failure -j$(JOBS) -L "image|tsan"

bench: build
	@bash bench/run.sh $(BUILD)

update-golden: build
	@bash tools/update-golden.sh $(BUILD)

clean:
	rm -rf $(BUILD) build-asan build-fuzz build-tsan $(BUILD).cmake.log build-asan.cmake.log build-fuzz.cmake.log build-tsan.cmake.log
