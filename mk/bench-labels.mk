# tests/test_bench_labels.c compiles the bench chart code in: it is rebuilt
# when that code changes.
$(BUILD)/tests/test_bench_labels: src/cli/bench_svg.c src/cli/bench_labels.c src/cli/bench_util.c
