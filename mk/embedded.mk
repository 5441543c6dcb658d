# mk/embedded.mk — the freestanding render core for Cortex-M4, and the examples.
#
#   make embedded   cross-compiles the render core (no parsers, no stdio, no
#                   heap, single precision) into $(BUILD)/embedded/libscanlit_core.a,
#                   links examples/embedded_demo.c against it for Cortex-M4 with
#                   --gc-sections, and prints the .text/.data/.bss the core
#                   takes (per object, before and after unused code is dropped)
#                   and what it pulls from libm/libc/libgcc.  Fails when
#                   double-precision arithmetic reaches the link; says
#                   whether malloc does, and why.  Installs gcc-arm-none-eabi
#                   through apt-get when it is missing.  See docs/embedded.md.
#   make embedded-run
#                   builds the test firmware examples/embedded_check.c for
#                   QEMU's mps2-an386 (Cortex-M4F), boots it under
#                   qemu-system-arm -icount shift=0, checks that its bands are
#                   byte for byte those of the same source built for the host,
#                   and prints instructions per frame and per shaded pixel and
#                   the stack's high-water mark for every case.
#   make examples   builds the host examples into $(BUILD)/examples/.
#
# The demo's link has no startup code or linker script of a real board
# (-nostartfiles; the demo's _start is the entry): it exists to measure what
# the core costs in flash, not to run.  The test firmware has both
# (examples/cm4/).
#
# Budgets, each failing the build or run that breaks it: the core's .text
# in the demo link at most EMB_TEXT_MAX bytes (default methods only; the
# fast methods are measured, not budgeted), no malloc, no double-precision
# arithmetic linked, and the stack's high-water mark at most EMB_STACK_MAX
# bytes in every case of the emulated run.

EMB_CC    ?= arm-none-eabi-gcc
EMB_SIZE  ?= arm-none-eabi-size
EMB_AR    ?= arm-none-eabi-ar
EMB_NM    ?= arm-none-eabi-nm
EMB_FAST  ?= 0
# EMB_TEX=1 adds texturing (SL_TEXTURES: RGB565 or gray const texels in
# flash, every filter); measured, not budgeted (docs/embedded.md).
EMB_TEX   ?= 0
EMB_TEXT_MAX  ?= 16384
# 2 KiB, the firmware's own frames included: the deepest case today takes
# 2 032 bytes (Phong; see docs/embedded.md); the faster variants
# (EMB_FAST=1) reach more (bishop-weimer's quadratics).
EMB_STACK_MAX ?= $(if $(filter 1,$(EMB_FAST)),4096,2048)
# The test firmware's image is FW_SIDE x FW_SIDE pixels.
FW_SIDE       ?= 64
# The two builds keep their objects apart: switching EMB_FAST must not link
# objects compiled for the other setting.
EMB_DIR   := $(BUILD)/embedded$(if $(filter 1,$(EMB_FAST)),-fast)$(if $(filter 1,$(EMB_TEX)),-tex)
EMB_ARCH  := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
# SL_NO_STDIO: error.c fills messages without printf (see docs/embedded.md).
# EMB_FAST=1 adds phong-fast, bishop-weimer and adaptive (SL_FAST_METHODS):
# about 10.6 KiB more; without them those modes shade as phong.
EMB_CFLAGS := $(EMB_ARCH) -Os -ffunction-sections -fdata-sections -std=c99 -Wall -Wextra \
              -Wpedantic -Werror -Wdouble-promotion -ffp-contract=off -DSL_NO_STDIO -DSL_JOBS=0 -DSL_FAST_METHODS=$(EMB_FAST) -DSL_TEXTURES=$(EMB_TEX) \
              -Iinclude -Isrc/core
# The render path is src/core/, whole: every shading method's span loop
# that is built (the method is chosen at run time), no parsers, loaders,
# procedural meshes or image writers.
EMB_OBJ   := $(CORE_SRC:src/core/%.c=$(EMB_DIR)/%.o)
# As $(BUILD)/flags for the host: the cross-compiled objects depend on the
# flags they were built with, rewritten here when they change.
FW_CFLAGS  = -Iexamples -DFW_SIDE=$(FW_SIDE) -DFW_STACK_MAX=$(EMB_STACK_MAX)
EMB_FLAGS := $(EMB_DIR)/flags
ifneq ($(strip $(EMB_CC) $(EMB_CFLAGS) $(FW_CFLAGS)),$(strip $(shell cat $(EMB_FLAGS) 2>/dev/null)))
  $(shell mkdir -p $(EMB_DIR))
  $(file >$(EMB_FLAGS),$(EMB_CC) $(EMB_CFLAGS) $(FW_CFLAGS))
endif
EMB_LIB   := $(EMB_DIR)/libscanlit_core.a
EMB_ELF   := $(EMB_DIR)/embedded_demo.elf
EMB_MAP   := $(EMB_DIR)/embedded_demo.map

.PHONY: embedded embedded-build examples

embedded:
	@sh tools/install-arm-toolchain.sh $(EMB_CC)
	@$(MAKE) --no-print-directory embedded-build

$(EMB_DIR)/%.o: src/core/%.c $(HEADERS) $(EMB_FLAGS)
	@mkdir -p $(dir $@)
	$(EMB_CC) $(EMB_CFLAGS) -c $< -o $@

$(EMB_LIB): $(EMB_OBJ)
	@rm -f $@
	$(EMB_AR) rcs $@ $^

$(EMB_DIR)/embedded_demo.o: examples/embedded_demo.c $(HEADERS) $(EMB_FLAGS)
	@mkdir -p $(dir $@)
	$(EMB_CC) $(EMB_CFLAGS) -DSL_DEMO_FIRMWARE -c $< -o $@

$(EMB_ELF): $(EMB_DIR)/embedded_demo.o $(EMB_LIB)
	$(EMB_CC) $(EMB_ARCH) -nostartfiles --specs=nano.specs --specs=nosys.specs \
	    -Wl,--gc-sections -Wl,-Map=$(EMB_MAP) -o $@ $< $(EMB_LIB) -lm

embedded-build: $(EMB_ELF)
	@echo "== core objects as compiled (every function, before --gc-sections)"
	@$(EMB_SIZE) -t $(EMB_OBJ)
	@echo "== in the Cortex-M4 link of examples/embedded_demo.c (after --gc-sections)"
	@sh tools/embedded-budget.sh $(EMB_NM) $(EMB_MAP) $(EMB_ELF) \
	    $(if $(filter 1,$(EMB_FAST)),0,$(EMB_TEXT_MAX))
	@$(EMB_SIZE) $(EMB_ELF)

# The test firmware: the scenes as const arrays (made on the host by
# src/tools/flash_scene.c at FW_SIDE x FW_SIDE), reset code and linker
# script for mps2-an386, and the same source built for the host.
FW_SCENES  := sphere=models/sphere.scene teapot=models/teapot.scene
FW_GEN     := $(BUILD)/tools/flash_scene
FW_C       := $(BUILD)/firmware/fw_scenes.c
FW_ELF     := $(EMB_DIR)/embedded_check.elf
FW_HOST    := $(BUILD)/examples/embedded_check$(if $(filter 1,$(EMB_FAST)),-fast)
FW_RUN     := $(EMB_DIR)/embedded_check.out
FW_HDRS    := examples/fw_scene.h examples/cm4/cm4.h $(HEADERS) $(EMB_FLAGS)

.PHONY: embedded-run firmware firmware-build

$(FW_GEN): src/tools/flash_scene.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Iexamples -o $@ $< $(LIB) $(SAN_LDFLAGS) $(LIBS)

$(FW_C): $(FW_GEN) $(wildcard models/*.scene models/*.obj)
	@mkdir -p $(dir $@)
	$(FW_GEN) --size $(FW_SIDE)x$(FW_SIDE) -o $@ $(FW_SCENES)

$(EMB_DIR)/embedded_check.o: examples/embedded_check.c $(FW_HDRS)
	@mkdir -p $(dir $@)
	$(EMB_CC) $(EMB_CFLAGS) $(FW_CFLAGS) -DSL_DEMO_FIRMWARE -c $< -o $@

$(EMB_DIR)/startup.o: examples/cm4/startup.c examples/cm4/cm4.h $(EMB_FLAGS)
	@mkdir -p $(dir $@)
	$(EMB_CC) $(EMB_CFLAGS) -c $< -o $@

$(EMB_DIR)/fw_scenes.o: $(FW_C) $(FW_HDRS)
	$(EMB_CC) $(EMB_CFLAGS) -Iexamples -c $< -o $@

$(FW_ELF): $(EMB_DIR)/startup.o $(EMB_DIR)/embedded_check.o $(EMB_DIR)/fw_scenes.o $(EMB_LIB) \
           examples/cm4/mps2_an386.ld
	$(EMB_CC) $(EMB_ARCH) -nostartfiles --specs=nano.specs --specs=nosys.specs \
	    -Wl,--gc-sections -T examples/cm4/mps2_an386.ld -Wl,-Map=$(EMB_DIR)/embedded_check.map \
	    -o $@ $(filter %.o,$^) $(EMB_LIB) -lm

$(FW_HOST): examples/embedded_check.c $(FW_C) $(FW_HDRS) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Wdouble-promotion $(FW_CFLAGS) -DSL_FAST_METHODS=$(EMB_FAST) \
	    -o $@ $< $(FW_C) $(LIB) $(SAN_LDFLAGS) $(LIBS)

# Both builds of the test firmware; the budgets of its link.
firmware-build: $(FW_ELF) $(FW_HOST)
	@sh tools/embedded-budget.sh $(EMB_NM) $(EMB_DIR)/embedded_check.map $(FW_ELF) 0 >/dev/null

# What `make test` builds: the firmware when the cross compiler and QEMU
# are there, else a line saying the emulated check is skipped.
firmware: $(LIB)
	@if command -v $(EMB_CC) >/dev/null 2>&1 && command -v qemu-system-arm >/dev/null 2>&1; then \
	    $(MAKE) --no-print-directory firmware-build; \
	 else echo "embedded check: skipped ($(EMB_CC) or qemu-system-arm is missing)"; fi

embedded-run:
	@sh tools/install-arm-toolchain.sh $(EMB_CC) qemu
	@$(MAKE) --no-print-directory firmware-build
	@st=0; sh tools/qemu-run.sh $(FW_ELF) $(FW_RUN) || st=$$?; \
	 $(FW_HOST) | sh tools/embedded-table.sh $(FW_RUN) $(EMB_STACK_MAX) && exit $$st

# Host examples, linked against the full library.
EXAMPLES := $(BUILD)/examples/embedded_demo

examples: $(EXAMPLES)

$(BUILD)/examples/%: examples/%.c $(HEADERS) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Wdouble-promotion -o $@ $< $(LIB) $(SAN_LDFLAGS) $(LIBS)
