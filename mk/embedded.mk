# The controller on a Cortex-M4 under QEMU, and the table-reader fuzzer.
# Included by the top-level Makefile; run from the repository root.
#
#   make embedded   build the CMake project cpp/embedded for the Cortex-M4
#                   (its toolchain file, arm-none-eabi.cmake) and for the
#                   host; check that no heap is linked into the firmware
#                   example, print its text/data/bss, run it under QEMU
#                   (netduinoplus2, an STM32F405) and require output
#                   byte-identical to the host build of the same program;
#                   print text/data/bss per memory region of the
#                   processor-in-the-loop firmware for the e-puck2 in each
#                   robot-sized configuration and for QEMU (a region that
#                   overflows fails the link or the check)
#   make pil-check  a table learned by a short phase 1 and `evite explore
#                   --target epuck2`, run in closed loop on QEMU
#                   (evite-controller pil): its per-epoch p1, p2, collisions
#                   must equal `evite-controller sim`'s byte for byte
#   make fuzz       libFuzzer + ASan/UBSan on the C++ table reader and on the
#                   arena parser, each for a fixed budget, from its checked-in seed corpus
#
# The firmware's flags are those of the controller's CMake targets (evite_controller_strict) and of the toolchain
# file; cpp/embedded/CMakeLists.txt lists them.

EMB_DIR      ?= build/embedded
# cmake and g++ count as there when the commands are, whichever installed them (as for make deps)
EMB_PKGS      = gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi qemu-system-arm libeigen3-dev \
                $(shell for t in cmake g++; do command -v $$t >/dev/null 2>&1 || printf '%s ' $$t; done)
EMB_SEED     ?= 2014
EMB_STEPS    ?= 500
EMB_TIMEOUT  ?= 120
FUZZ_SECONDS ?= 30
FUZZ_RUNS    ?= 2000000

EMB_QEMU     := qemu-system-arm -machine netduinoplus2 -display none -monitor none -serial none \
                -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost

# the e-puck2's capacities n_s x n_a x lambda x mu, read from the one file that holds them
EPUCK2_CAPACITIES_FILE := cpp/controller/include/evite/controller/epuck2_capacities.hpp
EPUCK2_CONFIG := $(shell awk '$$1 ~ /^.define$$/ && $$2 ~ /^EVITE_EPUCK2_/ { v[$$2] = $$3 } END { printf "%sx%sx%sx%s", v["EVITE_EPUCK2_MAX_S"], \
                   v["EVITE_EPUCK2_MAX_A"], v["EVITE_EPUCK2_LAMBDA"], v["EVITE_EPUCK2_MU"] }' $(EPUCK2_CAPACITIES_FILE))
# the processor-in-the-loop firmware: n_s x n_a x lambda x mu configurations
# of docs/controller.md that fit the e-puck2 (its own first), and the one run under QEMU
# (cpp/embedded/CMakeLists.txt has the same defaults; make passes these)
PIL_CONFIGS  ?= $(EPUCK2_CONFIG) 18x16x500x60 32x9x500x60
PIL_QEMU_CONFIG ?= $(EPUCK2_CONFIG)
PIL_ELFS      = $(foreach c,$(PIL_CONFIGS),$(EMB_DIR)/pil-epuck2-$(c).elf) $(EMB_DIR)/pil-qemu-$(PIL_QEMU_CONFIG).elf
PIL_EPOCHS   ?= 3
PIL_STEPS    ?= 300
PIL_SEED     ?= 7
PIL_DIR      ?= build/pil-check

.PHONY: embedded embedded-deps embedded-build embedded-pil no-allocator-selfcheck pil-check fuzz fuzz-deps

# $(call no_allocator,ELF): fails when malloc, free or sbrk is linked into ELF, and when nm cannot read ELF's
# symbols (a missing or damaged ELF has no allocator to find: that is no pass); the shell has no pipefail, so nm's
# status is taken before grep reads its output
no_allocator = syms=$$(arm-none-eabi-nm $(1)) || { echo "embedded: cannot read the symbols of $(1)" >&2; exit 1; }; \
	if printf '%s\n' "$$syms" | grep -E ' (malloc|_malloc_r|free|_free_r|realloc|calloc|sbrk|_sbrk|_sbrk_r)$$$$'; then \
	  echo "embedded: an allocator is linked into $(1)" >&2; exit 1; fi

# apt_missing: the Makefile's one installer
embedded-deps:
	@$(call apt_missing,$(EMB_PKGS))

# the CMake project cpp/embedded, configured twice: with the Cortex-M4 toolchain file in $(EMB_DIR)/arm (every ELF,
# with its map), without it in $(EMB_DIR)/host (firmware_host); the programs go to $(EMB_DIR). Configured at every
# call, so that a changed make variable reaches the build; CMake finds what to rebuild.
embedded-build: embedded-deps
	cmake -S cpp/embedded -B $(EMB_DIR)/arm --log-level=WARNING -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/cpp/embedded/arm-none-eabi.cmake \
	  -DCMAKE_RUNTIME_OUTPUT_DIRECTORY=$(abspath $(EMB_DIR)) -DEVITE_FIRMWARE_SEED=$(EMB_SEED) -DEVITE_FIRMWARE_STEPS=$(EMB_STEPS) \
	  "-DEVITE_PIL_CONFIGS=$(PIL_CONFIGS)" -DEVITE_PIL_QEMU_CONFIG=$(PIL_QEMU_CONFIG)
	cmake --build $(EMB_DIR)/arm --parallel $(JOBS)
	cmake -S cpp/embedded -B $(EMB_DIR)/host --log-level=WARNING -DCMAKE_CXX_COMPILER=$(CXX) \
	  -DCMAKE_RUNTIME_OUTPUT_DIRECTORY=$(abspath $(EMB_DIR))
	cmake --build $(EMB_DIR)/host --parallel $(JOBS)

# every configuration links for the robot; sizes per region; no allocator
embedded-pil: embedded-build
	@for f in $(PIL_ELFS); do $(call no_allocator,$$f); sh mk/region-sizes.sh $$f $${f%.elf}.map || exit 1; done

# the no-heap check must fail on an ELF that links malloc and on one that is not there, or its pass says nothing
# (with_malloc.elf, a firmware that does link malloc)
no-allocator-selfcheck: embedded-build
	@if ( $(call no_allocator,$(EMB_DIR)/with_malloc.elf) ) >/dev/null 2>&1; then \
	  echo "embedded: the no-heap check passed a firmware that links malloc" >&2; exit 1; fi
	@if ( $(call no_allocator,$(EMB_DIR)/no-such.elf) ) >/dev/null 2>&1; then \
	  echo "embedded: the no-heap check passed an ELF that does not exist" >&2; exit 1; fi
	@echo "embedded: the no-heap check fails on a firmware with malloc and on a missing ELF"

embedded: embedded-build embedded-pil no-allocator-selfcheck
	@# no allocator may be linked
	@$(call no_allocator,$(EMB_DIR)/firmware.elf)
	@echo "embedded: no malloc/sbrk linked"
	arm-none-eabi-size $(EMB_DIR)/firmware.elf
	$(EMB_DIR)/firmware_host $(EMB_SEED) $(EMB_STEPS) > $(EMB_DIR)/host.txt
	@rc=0; timeout $(EMB_TIMEOUT) $(EMB_QEMU) -kernel $(EMB_DIR)/firmware.elf > $(EMB_DIR)/qemu.txt || rc=$$?; \
	if [ $$rc -ne 0 ]; then echo "embedded: QEMU run failed or timed out (status $$rc)" >&2; exit 1; fi
	@if ! cmp -s $(EMB_DIR)/host.txt $(EMB_DIR)/qemu.txt; then \
	  echo "embedded: QEMU output differs from the host build:" >&2; \
	  diff $(EMB_DIR)/host.txt $(EMB_DIR)/qemu.txt | head -20 >&2; exit 1; fi
	@echo "embedded: QEMU (Cortex-M4) output identical to host, $$(wc -l < $(EMB_DIR)/qemu.txt) lines, $$(tail -1 $(EMB_DIR)/qemu.txt)"

# a real (short) phase 1, a robot-sized exploration long enough that states
# leave babbling, then the learned table in closed loop on QEMU against the
# host simulator
pil-check: venv embedded-build
	rm -rf $(PIL_DIR) && mkdir -p $(PIL_DIR)
	$(VENV)/bin/evite evolve --arena easy --generations 2 --parents 2 --offspring 4 --steps 300 --archive-epochs 1 \
	  --seed $(PIL_SEED) --out $(PIL_DIR)/phase1 --no-progress > $(PIL_DIR)/evolve.log
	$(VENV)/bin/evite explore --methods evite --target epuck2 --arenas easy --phase1 $(PIL_DIR)/phase1 \
	  --epochs 20 --steps 2000 --restarts 1 --seed $(PIL_SEED) --out $(PIL_DIR)/explore > $(PIL_DIR)/explore.log
	EVITE_PIL_FIRMWARE=$(EMB_DIR)/pil-qemu-$(PIL_QEMU_CONFIG).elf EVITE_PIL_MAX_S=$(firstword $(subst x, ,$(PIL_QEMU_CONFIG))) \
	  sh mk/pil-check.sh $(VENV)/bin/evite-controller \
	  $(PIL_DIR) arenas/easy.arena $(PIL_EPOCHS) $(PIL_STEPS) $(PIL_SEED)

# clang, and the runtime of libFuzzer and the sanitizers (only a Recommends of clang in Debian 12)
FUZZ_PKGS := clang libclang-rt-dev
# the table reader's headers: the controller's and what it includes
FUZZ_INCLUDES := -I/usr/include/eigen3 -Icpp/random/include -Icpp/fields/include -Icpp/robot/include -Icpp/controller/include
FUZZ_HEADERS  := $(wildcard cpp/random/include/evite/random/*.hpp cpp/fields/include/evite/fields/*.hpp \
                   cpp/robot/include/evite/robot/*.hpp cpp/controller/include/evite/*.hpp cpp/controller/include/evite/controller/*.hpp)
fuzz-deps:
	@$(call apt_missing,$(FUZZ_PKGS))

$(EMB_DIR)/fuzz_table_reader: tests/fuzz/table_reader_fuzz.cpp $(FUZZ_HEADERS) | fuzz-deps
	@mkdir -p $(EMB_DIR)
	clang++ -std=c++17 -g -O1 -ffp-contract=off -fno-exceptions -fno-rtti -DEIGEN_NO_MALLOC -DEIGEN_NO_IO \
	  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all $(FUZZ_INCLUDES) \
	  tests/fuzz/table_reader_fuzz.cpp -o $@

$(EMB_DIR)/fuzz_arena_parser: tests/fuzz/arena_parser_fuzz.cpp cpp/sim/arena.cpp cpp/sim/arena.hpp cpp/sim/epuck.hpp | fuzz-deps
	@mkdir -p $(EMB_DIR)
	clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Icpp -Icpp/robot/include \
	  tests/fuzz/arena_parser_fuzz.cpp cpp/sim/arena.cpp -o $@

# the checked-in corpus seeds a scratch copy, so the run never writes into the tree
fuzz: $(EMB_DIR)/fuzz_table_reader $(EMB_DIR)/fuzz_arena_parser
	rm -rf $(EMB_DIR)/fuzz-corpus && mkdir -p $(EMB_DIR)/fuzz-corpus && cp tests/fuzz/corpus/* $(EMB_DIR)/fuzz-corpus/
	timeout $$(( $(FUZZ_SECONDS) + 60 )) $(EMB_DIR)/fuzz_table_reader -max_total_time=$(FUZZ_SECONDS) -runs=$(FUZZ_RUNS) \
	  -timeout=5 -rss_limit_mb=2048 -max_len=8192 -seed=1 -print_final_stats=1 \
	  -artifact_prefix=$(EMB_DIR)/fuzz- $(EMB_DIR)/fuzz-corpus
	rm -rf $(EMB_DIR)/fuzz-arena-corpus && mkdir -p $(EMB_DIR)/fuzz-arena-corpus && cp tests/fuzz/arena-corpus/* $(EMB_DIR)/fuzz-arena-corpus/
	timeout $$(( $(FUZZ_SECONDS) + 60 )) $(EMB_DIR)/fuzz_arena_parser -max_total_time=$(FUZZ_SECONDS) -runs=$(FUZZ_RUNS) \
	  -timeout=5 -rss_limit_mb=2048 -max_len=8192 -seed=1 -print_final_stats=1 \
	  -artifact_prefix=$(EMB_DIR)/fuzz-arena- $(EMB_DIR)/fuzz-arena-corpus
