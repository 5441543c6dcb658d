# make fuzz [FUZZ_SECONDS=N] — builds the libFuzzer harnesses of tests/fuzz/
# with clang (-fsanitize=fuzzer,address,undefined; the library is compiled
# with coverage instrumentation into build-fuzz/) and runs each for N seconds
# (default 60), printing the executions and crashes of each target.  Seeds
# come from tests/fuzz/corpus/<target>/ (never written to); inputs libFuzzer
# finds go to build-fuzz/corpus/<target>/, crashes to
# build-fuzz/crashes/<target>/; the OBJ and MTL inputs are written under
# build-fuzz/tmp/.  Fails when any target crashed.  A crash input
# belongs under tests/fuzz/regressions/<target>/, where
# tests/test_fuzz_regressions.c replays it.
FUZZ_SECONDS ?= 60
FUZZ_CC      ?= clang
FUZZ_BUILD   := build-fuzz
FUZZ_TARGETS := obj mtl scene render
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_CFLAGS  := $(WARN) -g -O1 $(FUZZ_SAN) -Iinclude -D_POSIX_C_SOURCE=200809L
FUZZ_LIB_OBJ := $(LIB_SRC:%.c=$(FUZZ_BUILD)/%.o)
FUZZ_BINS    := $(FUZZ_TARGETS:%=$(FUZZ_BUILD)/fuzz_%)
FUZZ_SEED    ?=
FUZZ_OPTS    := -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 $(if $(FUZZ_SEED),-seed=$(FUZZ_SEED))

.PHONY: fuzz fuzz-build
fuzz: fuzz-build
	@status=0; \
	for t in $(FUZZ_TARGETS); do \
	    mkdir -p $(FUZZ_BUILD)/corpus/$$t $(FUZZ_BUILD)/crashes/$$t; \
	    dict=; [ -f tests/fuzz/$$t.dict ] && dict=-dict=tests/fuzz/$$t.dict; \
	    log=$(FUZZ_BUILD)/fuzz_$$t.log; \
	    rm -rf $(FUZZ_BUILD)/tmp; mkdir -p $(FUZZ_BUILD)/tmp; \
	    TMPDIR=$(FUZZ_BUILD)/tmp $(FUZZ_BUILD)/fuzz_$$t $(FUZZ_OPTS) $$dict -max_total_time=$(FUZZ_SECONDS) \
	        -artifact_prefix=$(FUZZ_BUILD)/crashes/$$t/ \
	        $(FUZZ_BUILD)/corpus/$$t tests/fuzz/corpus/$$t </dev/null >$$log 2>&1; rc=$$?; \
	    execs=$$(sed -n 's/^stat::number_of_executed_units: *//p' $$log | tail -n 1); \
	    secs=$$(sed -n 's/^stat::average_exec_per_sec: *//p' $$log | tail -n 1); \
	    crashes=$$(ls $(FUZZ_BUILD)/crashes/$$t | wc -l); \
	    echo "fuzz_$$t: $${execs:-0} executions in $(FUZZ_SECONDS) s ($${secs:-0}/s), $$crashes crash input(s) in $(FUZZ_BUILD)/crashes/$$t"; \
	    if [ $$rc -ne 0 ] || [ $$crashes -ne 0 ]; then status=1; grep -m 8 -E "runtime error|ERROR|fuzz_$$t:|SUMMARY" $$log; fi; \
	done; rm -rf $(FUZZ_BUILD)/tmp; exit $$status

fuzz-build: $(FUZZ_BINS)

$(FUZZ_BUILD)/src/core/%.o: src/core/%.c $(HEADERS)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Isrc/core -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_BUILD)/%.o: %.c $(HEADERS)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Isrc -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_BUILD)/libscanlit.a: $(FUZZ_LIB_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(FUZZ_BUILD)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/harness.h tests/fuzz/render_decode.h $(FUZZ_BUILD)/libscanlit.a
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer -Itests/fuzz -o $@ $< $(FUZZ_BUILD)/libscanlit.a -lm
