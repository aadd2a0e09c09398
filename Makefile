# flexode — the two quick-start commands and a few more.
#   make demo   install what is missing, build, run the tow case 2, say where the plots are
#   make test   install what is missing, build, run the whole CTest suite
BUILD ?= build
JOBS  ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=RelWithDebInfo
DEMO_OUT ?= out/case2
DEMO_FLAGS ?= --video

.PHONY: all deps build demo test test-asan bench update-golden clean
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
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The same suite under AddressSanitizer + UndefinedBehaviorSanitizer.
test-asan: deps
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DFX_SANITIZE=ON > build-asan.cmake.log 2>&1 || { cat build-asan.cmake.log; exit 1; }
	@cmake --build build-asan -j$(JOBS)
	@cd build-asan && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  ctest --output-on-failure -j$(JOBS) -LE "slurm"

bench: build
	@bash bench/run.sh $(BUILD)

update-golden: build
	@bash tools/update-golden.sh $(BUILD)

clean:
	rm -rf $(BUILD) build-asan $(BUILD).cmake.log build-asan.cmake.log
