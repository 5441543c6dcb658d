# scanlit — build, test, install.  See README.md.
#   make            libscanlit.a and the scanlit CLI in build/
#   make run        render models/sphere.scene to out/sphere.png (.ppm without libpng)
#   make test       install test dependencies if missing, build and run every test
#   make NO_PNG=1   leave libpng out;  make CC=clang;  make test SANITIZE=1
#   make install PREFIX=/usr/local   (and make uninstall; mk/install.mk)

CC      ?= cc
PREFIX  ?= /usr/local
BUILD   ?= build
OUT     ?= out
PKG_CONFIG ?= pkg-config
NM      ?= nm

WARN    := -std=c99 -Wall -Wextra -Wpedantic -Werror -Wshadow -Wstrict-prototypes
CFLAGS  ?= -O2 -g
ALL_CFLAGS = $(WARN) $(CFLAGS) -ffp-contract=off -Iinclude -D_POSIX_C_SOURCE=200809L
# The render path's small fixed loops (three corners, six varyings, eight
# lanes) unrolled: 9% fewer instructions a Gouraud frame at 128 stacks, the
# same bytes (no reassociation: -ffp-contract=off, no -ffast-math).
CORE_CFLAGS := -funroll-loops
LDLIBS_BASE := -lm -pthread

ifeq ($(SANITIZE),1)
  BUILD := build-san
  ALL_CFLAGS += -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer
  SAN_LDFLAGS := -fsanitize=address,undefined,float-cast-overflow
endif

# libpng: found with pkg-config, compiled out when absent or with NO_PNG=1.
ifneq ($(NO_PNG),1)
  PNG_CFLAGS := $(shell $(PKG_CONFIG) --cflags libpng 2>/dev/null)
  PNG_LIBS   := $(shell $(PKG_CONFIG) --libs libpng 2>/dev/null)
  ifneq ($(PNG_LIBS),)
    ALL_CFLAGS += -DSL_HAVE_PNG=1 $(PNG_CFLAGS)
  endif
endif
# OSMesa: the OpenGL reference renderer, built when found (NO_OSMESA=1 skips).
ifneq ($(NO_OSMESA),1)
  OSMESA_LIBS := $(shell $(PKG_CONFIG) --libs osmesa 2>/dev/null)
  ifneq ($(OSMESA_LIBS),)
    ALL_CFLAGS += -DSL_HAVE_OSMESA=1 $(shell $(PKG_CONFIG) --cflags osmesa 2>/dev/null)
  endif
endif
LIBS = $(PNG_LIBS) $(OSMESA_LIBS) $(LDLIBS_BASE)

# src/core is the allocation-free render path (what `make embedded` builds);
# scene, io and reference stand on it, the CLI on all of them.
CORE_SRC := $(wildcard src/core/*.c)
LIB_SRC  := $(CORE_SRC) $(wildcard src/scene/*.c) $(wildcard src/io/*.c) $(wildcard src/reference/*.c)
CLI_SRC  := $(wildcard src/cli/*.c) src/tools/font5x9.c
TEST_SRC := $(wildcard tests/test_*.c)
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/%.o)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
LIB      := $(BUILD)/libscanlit.a
CLI      := $(BUILD)/scanlit
HEADERS  := $(wildcard include/scanlit/*.h) $(wildcard src/*/*.h)

# The objects depend on the flags as well as on the sources: $(BUILD)/flags
# holds the compiler, flags and libraries of the last build and is rewritten
# when they change (libpng installed since, NO_PNG=1, CC=clang), so that
# nothing built for other flags is linked in.
BUILD_FLAGS := $(strip $(CC) $(ALL_CFLAGS) $(CORE_CFLAGS) | $(LIBS) | $(SAN_LDFLAGS))
ifneq ($(BUILD_FLAGS),$(strip $(shell cat $(BUILD)/flags 2>/dev/null)))
  $(shell mkdir -p $(BUILD))
  $(file >$(BUILD)/flags,$(BUILD_FLAGS))
endif

.PHONY: all lib run test check-deps check-core check-options clean

all: $(LIB) $(CLI)
lib: $(LIB)

# The core sees the public headers and its own, nothing above it: a call
# from the core into scene, I/O or CLI code does not compile (and
# `make check-core` checks the objects' symbols as well).
$(BUILD)/src/core/%.o: src/core/%.c $(HEADERS) $(BUILD)/flags
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(CORE_CFLAGS) -Isrc/core -c $< -o $@

$(BUILD)/%.o: %.c $(HEADERS) $(BUILD)/flags
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Isrc -c $< -o $@

$(LIB): $(LIB_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(CLI): $(CLI_OBJ) $(LIB) $(BUILD)/flags
	$(CC) $(SAN_LDFLAGS) -o $@ $(CLI_OBJ) $(LIB) $(LIBS)

$(BUILD)/tests/%: tests/%.c $(wildcard tests/*.h) $(BUILD)/tests/testutil.o $(LIB) $(BUILD)/flags
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests -Isrc -Isrc/core -DSL_BUILD_DIR=\"$(BUILD)\" -DSL_SAN_FLAGS=\"$(SAN_LDFLAGS)\" -DSL_SANITIZE=\"$(SANITIZE)\" -o $@ $< $(BUILD)/tests/testutil.o $(LIB) $(SAN_LDFLAGS) -lcmocka $(LIBS)

$(BUILD)/tests/testutil.o: tests/testutil.c tests/testutil.h $(HEADERS) $(BUILD)/flags
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests -c $< -o $@

run: all
	@mkdir -p $(OUT)
	@ext=ppm; if $(CLI) --features | grep -q png; then ext=png; fi; \
	$(CLI) render models/sphere.scene -o $(OUT)/sphere.$$ext && echo "wrote $(OUT)/sphere.$$ext"

check-deps:
	@sh tools/install-deps.sh

# Each test binary runs from the top of the tree; failing image tests write
# their images under $(OUT)/test-failures/.
test: check-deps
	@$(MAKE) --no-print-directory all-tests check-core firmware
	@LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 sh tools/run-tests.sh $(TEST_BIN)

CORE_OBJ := $(CORE_SRC:%.c=$(BUILD)/%.o)
check-core: $(CORE_OBJ)
	@sh tools/check-core.sh $(NM) $(CORE_OBJ)

# Every build-time option of README.md's table against the sources, and
# the library compiled with each (tools/check-options.sh).
check-options:
	@sh tools/check-options.sh $(OUT)/test-tmp/options

.PHONY: all-tests
all-tests: all $(TEST_BIN)

clean:
	rm -rf build build-san build-clang $(OUT)

# Further targets (benchmarks, gallery, fuzzing, embedded) live in mk/*.mk.
-include $(wildcard mk/*.mk)
