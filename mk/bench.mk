# mk/bench.mk — speed against accuracy (docs/bench.md).
#   make bench            the default sweep: $(OUT)/bench.csv and $(OUT)/bench.svg
#   make bench-callgrind  instructions per shaded pixel for each shading method
#   make bench-callgrind-front  the front against llvmpipe in instructions
#                         per frame (tools/callgrind-front.sh)
#
# BENCH_ARGS adds options to the sweep (e.g. BENCH_ARGS="--repeat 21");
# BENCH_ROUNDS is the sweeps whose medians the times are (--rounds).
# bench-callgrind renders $(CALLGRIND_SCENE) once per method at
# $(CALLGRIND_TESS) stacks under valgrind, counting only the draw calls
# (--toggle-collect=sl_draw_mesh: no parsing, building or clearing), and
# divides the instructions by the fragments the render tested.  The method
# names come from the CLI (`scanlit bench --list-methods`).

BENCH_ARGS      ?=
BENCH_ROUNDS    ?= 3
CALLGRIND_SCENE ?= models/sphere.scene
CALLGRIND_TESS  ?= 64
CALLGRIND_DIR   ?= $(OUT)/callgrind
# the front's tessellations and scanlit methods (default: every method)
CALLGRIND_FRONT_TESS    ?= 8 12 16 24 32 48 64 96 128
CALLGRIND_FRONT_METHODS ?=

.PHONY: bench bench-callgrind bench-callgrind-front

bench: $(CLI)
	@mkdir -p $(OUT)
	$(CLI) bench --rounds $(BENCH_ROUNDS) --csv $(OUT)/bench.csv --svg $(OUT)/bench.svg $(BENCH_ARGS)
	@echo "wrote $(OUT)/bench.csv and $(OUT)/bench.svg"

bench-callgrind: $(CLI)
	@command -v valgrind >/dev/null 2>&1 || { echo "bench-callgrind needs valgrind (apt-get install valgrind)"; exit 1; }
	@mkdir -p $(CALLGRIND_DIR)
	@echo "$(CALLGRIND_SCENE), tess $(CALLGRIND_TESS): instructions per shaded pixel (Ir of sl_draw_mesh / fragments_tested)"
	@printf '%-16s %14s %12s %10s\n' method Ir fragments Ir/pixel
	@set -e; for m in $$($(CLI) bench --list-methods); do \
	    f=$(CALLGRIND_DIR)/$$m.out; \
	    valgrind --tool=callgrind -q --toggle-collect=sl_draw_mesh --callgrind-out-file=$$f \
	        $(CLI) bench --callgrind-probe $$m $(CALLGRIND_SCENE) --tess $(CALLGRIND_TESS) \
	        > $(CALLGRIND_DIR)/$$m.stats; \
	    ir=$$(sed -n 's/^summary: *\([0-9]*\).*/\1/p' $$f); \
	    fr=$$(sed -n 's/^fragments_tested=//p' $(CALLGRIND_DIR)/$$m.stats); \
	    awk -v m="$$m" -v ir="$$ir" -v fr="$$fr" \
	        'BEGIN { printf "%-16s %14.0f %12.0f %10.1f\n", m, ir, fr, (fr > 0 ? ir / fr : 0) }'; \
	done

bench-callgrind-front: $(CLI)
	@m="$(CALLGRIND_FRONT_METHODS)"; [ -n "$$m" ] || m=$$($(CLI) bench --list-methods); \
	sh tools/callgrind-front.sh $(CLI) $(CALLGRIND_SCENE) $(OUT)/callgrind-front \
	    "$(CALLGRIND_FRONT_TESS)" "$$(echo $$m)"
