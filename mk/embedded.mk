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
#   make examples   builds the host examples into $(BUILD)/examples/.
#
# The link has no startup code or linker script of a real board
# (-nostartfiles; the demo's _start is the entry): it exists to measure what
# the core costs in flash, not to run.

EMB_CC    ?= arm-none-eabi-gcc
EMB_SIZE  ?= arm-none-eabi-size
EMB_AR    ?= arm-none-eabi-ar
EMB_NM    ?= arm-none-eabi-nm
EMB_FAST  ?= 0
# The two builds keep their objects apart: switching EMB_FAST must not link
# objects compiled for the other setting.
EMB_DIR   := $(BUILD)/embedded$(if $(filter 1,$(EMB_FAST)),-fast)
EMB_ARCH  := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
# SL_NO_STDIO: error.c fills messages without printf (see docs/embedded.md).
# EMB_FAST=1 adds phong-fast, bishop-weimer and adaptive (SL_FAST_METHODS):
# about 10.6 KiB more; without them those modes shade as phong.
EMB_CFLAGS := $(EMB_ARCH) -Os -ffunction-sections -fdata-sections -std=c99 -Wall -Wextra \
              -Wpedantic -Werror -Wdouble-promotion -DSL_NO_STDIO -DSL_FAST_METHODS=$(EMB_FAST) \
              -Iinclude -Isrc/core
# The render path is src/core/, whole: every shading method's span loop
# that is built (the method is chosen at run time), no parsers, loaders,
# procedural meshes or image writers.
EMB_OBJ   := $(CORE_SRC:src/core/%.c=$(EMB_DIR)/%.o)
EMB_LIB   := $(EMB_DIR)/libscanlit_core.a
EMB_ELF   := $(EMB_DIR)/embedded_demo.elf
EMB_MAP   := $(EMB_DIR)/embedded_demo.map

.PHONY: embedded embedded-build examples

embedded:
	@sh tools/install-arm-toolchain.sh $(EMB_CC)
	@$(MAKE) --no-print-directory embedded-build

$(EMB_DIR)/%.o: src/core/%.c $(HEADERS)
	@mkdir -p $(dir $@)
	$(EMB_CC) $(EMB_CFLAGS) -c $< -o $@

$(EMB_LIB): $(EMB_OBJ)
	@rm -f $@
	$(EMB_AR) rcs $@ $^

$(EMB_DIR)/embedded_demo.o: examples/embedded_demo.c $(HEADERS)
	@mkdir -p $(dir $@)
	$(EMB_CC) $(EMB_CFLAGS) -DSL_DEMO_FIRMWARE -c $< -o $@

$(EMB_ELF): $(EMB_DIR)/embedded_demo.o $(EMB_LIB)
	$(EMB_CC) $(EMB_ARCH) -nostartfiles --specs=nano.specs --specs=nosys.specs \
	    -Wl,--gc-sections -Wl,-Map=$(EMB_MAP) -o $@ $< $(EMB_LIB) -lm

embedded-build: $(EMB_ELF)
	@echo "== core objects as compiled (every function, before --gc-sections)"
	@$(EMB_SIZE) -t $(EMB_OBJ)
	@echo "== in the Cortex-M4 link of examples/embedded_demo.c (after --gc-sections)"
	@sh tools/embedded-size.sh $(EMB_MAP) libscanlit_core.a
	@$(EMB_SIZE) $(EMB_ELF)
	@if $(EMB_NM) $(EMB_ELF) | grep -E ' __aeabi_(d[a-z]+|f2d|[il]2d|ui2d|ul2d)$$'; then \
	    echo "embedded: double-precision arithmetic was linked"; exit 1; \
	 else echo "double precision: none linked"; fi

# Host examples, linked against the full library.
EXAMPLES := $(BUILD)/examples/embedded_demo

examples: $(EXAMPLES)

$(BUILD)/examples/%: examples/%.c $(HEADERS) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Wdouble-promotion -o $@ $< $(LIB) $(SAN_LDFLAGS) $(LIBS)
