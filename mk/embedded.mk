# The controller on a Cortex-M4 under QEMU, and the table-reader fuzzer.
# Included by the top-level Makefile; run from the repository root.
#
#   make embedded   cross-compile the firmware example, check that no heap is
#                   linked, print text/data/bss, run it under QEMU
#                   (netduinoplus2, an STM32F405) and require output
#                   byte-identical to the host build of the same program
#                   then links the processor-in-the-loop firmware for the
#                   e-puck2 in each robot-sized configuration and for QEMU,
#                   printing text/data/bss per memory region (a region that
#                   overflows fails)
#   make pil-check  a table learned by a short phase 1 and `evite explore
#                   --target epuck2`, run in closed loop on QEMU
#                   (evite-controller pil): its per-epoch p1, p2, collisions
#                   must equal `evite-controller sim`'s byte for byte
#   make fuzz       libFuzzer + ASan/UBSan on the C++ table reader and on the
#                   arena parser, each for a fixed budget, from its checked-in seed corpus

EMB_DIR      ?= build/embedded
EMB_PKGS     := gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi qemu-system-arm libeigen3-dev
EMB_EIGEN    ?= /usr/include/eigen3
EMB_SEED     ?= 2014
EMB_STEPS    ?= 500
EMB_TIMEOUT  ?= 120
FUZZ_SECONDS ?= 30
FUZZ_RUNS    ?= 2000000

EMB_INCLUDES := -I$(EMB_EIGEN) -Icpp/random/include -Icpp/fields/include -Icpp/robot/include -Icpp/controller/include -Icpp/examples/firmware -Icpp/embedded
# the library's own rules: no heap for Eigen, no exceptions, no RTTI, no fused multiply-add
EMB_COMMON   := -std=c++17 -O2 -ffp-contract=off -fno-exceptions -fno-rtti -DNDEBUG -DEIGEN_NO_MALLOC -DEIGEN_NO_IO -Wall -Wextra
EMB_ARMFLAGS := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -fno-threadsafe-statics \
                -ffunction-sections -fdata-sections
EMB_LDFLAGS  := --specs=nosys.specs -nostartfiles -T cpp/embedded/stm32f405.ld -Wl,--gc-sections \
                -Wl,-Map=$(EMB_DIR)/firmware.map
EMB_HEADERS  := $(wildcard cpp/random/include/evite/random/*.hpp cpp/fields/include/evite/fields/*.hpp cpp/robot/include/evite/robot/*.hpp cpp/controller/include/evite/*.hpp cpp/controller/include/evite/controller/*.hpp \
                  cpp/examples/firmware/*.hpp cpp/embedded/*.hpp)
EMB_QEMU     := qemu-system-arm -machine netduinoplus2 -display none -monitor none -serial none \
                -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost

# the e-puck2's capacities n_s x n_a x lambda x mu, read from the one file that holds them
EPUCK2_CAPACITIES_FILE := cpp/controller/include/evite/controller/epuck2_capacities.hpp
EPUCK2_CONFIG := $(shell awk '$$1 ~ /^.define$$/ && $$2 ~ /^EVITE_EPUCK2_/ { v[$$2] = $$3 } END { printf "%sx%sx%sx%s", v["EVITE_EPUCK2_MAX_S"], \
                   v["EVITE_EPUCK2_MAX_A"], v["EVITE_EPUCK2_LAMBDA"], v["EVITE_EPUCK2_MU"] }' $(EPUCK2_CAPACITIES_FILE))
# the processor-in-the-loop firmware: n_s x n_a x lambda x mu configurations
# of docs/controller.md that fit the e-puck2 (its own first), and the one run under QEMU
PIL_CONFIGS  ?= $(EPUCK2_CONFIG) 18x16x500x60 32x9x500x60
PIL_QEMU_CONFIG ?= $(EPUCK2_CONFIG)
PIL_SOURCES  := cpp/embedded/startup.cpp cpp/embedded/main_pil.cpp
PIL_LDS      := cpp/embedded/epuck2.ld cpp/embedded/netduinoplus2.ld cpp/embedded/stm32f4_pil_sections.ld
PIL_EPOCHS   ?= 3
PIL_STEPS    ?= 300
PIL_SEED     ?= 7
PIL_DIR      ?= build/pil-check

.PHONY: embedded embedded-deps embedded-pil no-allocator-selfcheck pil-check fuzz fuzz-deps

# $(call no_allocator,ELF): fails when malloc, free or sbrk is linked into ELF, and when nm cannot read ELF's
# symbols (a missing or damaged ELF has no allocator to find: that is no pass); the shell has no pipefail, so nm's
# status is taken before grep reads its output
no_allocator = syms=$$(arm-none-eabi-nm $(1)) || { echo "embedded: cannot read the symbols of $(1)" >&2; exit 1; }; \
	if printf '%s\n' "$$syms" | grep -E ' (malloc|_malloc_r|free|_free_r|realloc|calloc|sbrk|_sbrk|_sbrk_r)$$$$'; then \
	  echo "embedded: an allocator is linked into $(1)" >&2; exit 1; fi

# apt_missing: the Makefile's one installer
embedded-deps:
	@$(call apt_missing,$(EMB_PKGS))

$(EMB_DIR)/firmware.elf: cpp/embedded/startup.cpp cpp/embedded/main_semihost.cpp cpp/embedded/stm32f405.ld $(EMB_HEADERS) | embedded-deps
	@mkdir -p $(EMB_DIR)
	arm-none-eabi-g++ $(EMB_COMMON) $(EMB_ARMFLAGS) $(EMB_INCLUDES) \
	  -DEVITE_FIRMWARE_SEED=$(EMB_SEED) -DEVITE_FIRMWARE_STEPS=$(EMB_STEPS) \
	  cpp/embedded/startup.cpp cpp/embedded/main_semihost.cpp $(EMB_LDFLAGS) -o $@

$(EMB_DIR)/firmware_host: cpp/examples/firmware/main_host.cpp $(EMB_HEADERS)
	@mkdir -p $(EMB_DIR)
	$(CXX) $(EMB_COMMON) $(EMB_INCLUDES) cpp/examples/firmware/main_host.cpp -o $@

# $(call pil_defs,SxAxLxM): the capacity definitions of one configuration
pil_defs = $(shell echo $(1) | awk -Fx '{ printf "-DEVITE_PIL_MAX_S=%s -DEVITE_PIL_MAX_A=%s -DEVITE_PIL_LAMBDA=%s -DEVITE_PIL_MU=%s", $$1, $$2, $$3, $$4 }')

# pil-epuck2-SxAxLxM.elf links for the robot's memory map, pil-qemu-SxAxLxM.elf for QEMU 7.2's
pil_ld = cpp/embedded/$(if $(filter qemu-%,$(1)),netduinoplus2,epuck2).ld
$(EMB_DIR)/pil-%.elf: $(PIL_SOURCES) $(PIL_LDS) $(EMB_HEADERS) | embedded-deps
	@mkdir -p $(EMB_DIR)
	arm-none-eabi-g++ $(EMB_COMMON) $(EMB_ARMFLAGS) $(EMB_INCLUDES) $(call pil_defs,$(lastword $(subst -, ,$*))) \
	  $(PIL_SOURCES) --specs=nosys.specs -nostartfiles -Lcpp/embedded -T $(call pil_ld,$*) -Wl,--gc-sections \
	  -Wl,-Map=$(@:.elf=.map) -o $@

# every configuration links for the robot; sizes per region; no allocator
embedded-pil: $(foreach c,$(PIL_CONFIGS),$(EMB_DIR)/pil-epuck2-$(c).elf) $(EMB_DIR)/pil-qemu-$(PIL_QEMU_CONFIG).elf
	@for f in $^; do $(call no_allocator,$$f); sh mk/region-sizes.sh $$f $${f%.elf}.map || exit 1; done

# a firmware that does link malloc, for the no-heap check to fail on
$(EMB_DIR)/with_malloc.elf: cpp/embedded/startup.cpp tests/cpp/embedded/with_malloc.cpp cpp/embedded/stm32f405.ld | embedded-deps
	@mkdir -p $(EMB_DIR)
	arm-none-eabi-g++ $(EMB_COMMON) $(EMB_ARMFLAGS) $(EMB_INCLUDES) cpp/embedded/startup.cpp tests/cpp/embedded/with_malloc.cpp \
	  --specs=nosys.specs -nostartfiles -T cpp/embedded/stm32f405.ld -Wl,--gc-sections -Wl,--defsym=end=_ebss -o $@

# the no-heap check must fail on an ELF that links malloc and on one that is not there, or its pass says nothing
no-allocator-selfcheck: $(EMB_DIR)/with_malloc.elf
	@if ( $(call no_allocator,$(EMB_DIR)/with_malloc.elf) ) >/dev/null 2>&1; then \
	  echo "embedded: the no-heap check passed a firmware that links malloc" >&2; exit 1; fi
	@if ( $(call no_allocator,$(EMB_DIR)/no-such.elf) ) >/dev/null 2>&1; then \
	  echo "embedded: the no-heap check passed an ELF that does not exist" >&2; exit 1; fi
	@echo "embedded: the no-heap check fails on a firmware with malloc and on a missing ELF"

embedded: $(EMB_DIR)/firmware.elf $(EMB_DIR)/firmware_host embedded-pil no-allocator-selfcheck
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
pil-check: venv $(EMB_DIR)/pil-qemu-$(PIL_QEMU_CONFIG).elf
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
fuzz-deps:
	@$(call apt_missing,$(FUZZ_PKGS))

$(EMB_DIR)/fuzz_table_reader: tests/fuzz/table_reader_fuzz.cpp $(EMB_HEADERS) | fuzz-deps
	@mkdir -p $(EMB_DIR)
	clang++ -std=c++17 -g -O1 -ffp-contract=off -fno-exceptions -fno-rtti -DEIGEN_NO_MALLOC -DEIGEN_NO_IO \
	  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all $(EMB_INCLUDES) \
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
