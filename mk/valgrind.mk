# make valgrind — every test binary under valgrind memcheck, and the
# programs the tests start (the CLI, through /bin/sh) with it, but not the
# system's own tools under /usr (make, cc, install): full leak check; any
# error or leak (definite, indirect or possible) fails.  Builds the plain suite
# first (not with SANITIZE=1: AddressSanitizer and valgrind do not mix).
# Per test, the output goes to $(BUILD)/valgrind/<test>.out and valgrind's
# report, one per process, to $(BUILD)/valgrind/<test>.<pid>.log; one line
# per binary says whether it passed and how long it took.
# tests/valgrind.supp suppresses only what Mesa and LLVM leak inside their
# own libraries.
VALGRIND      ?= valgrind
VALGRIND_OPTS ?= --error-exitcode=99 --leak-check=full \
                 --show-leak-kinds=definite,indirect,possible \
                 --errors-for-leak-kinds=definite,indirect,possible \
                 --suppressions=tests/valgrind.supp --num-callers=30 --trace-children=yes \
                 --trace-children-skip='/usr/*,/sbin/*'

.PHONY: valgrind
valgrind:
ifeq ($(SANITIZE),1)
	@echo "make valgrind runs the plain build; leave out SANITIZE=1" >&2; exit 2
endif
	@$(MAKE) --no-print-directory all-tests
	@mkdir -p $(BUILD)/valgrind
	@status=0; for t in $(TEST_BIN); do \
	    n=$$(basename $$t); dir=$(BUILD)/valgrind; rm -f $$dir/$$n.*.log; start=$$(date +%s); \
	    $(VALGRIND) $(VALGRIND_OPTS) --log-file=$$dir/$$n.%p.log $$t >$$dir/$$n.out 2>&1; rc=$$?; \
	    secs=$$(( $$(date +%s) - start )); \
	    errs=$$(cat $$dir/$$n.*.log | sed -n 's/^==[0-9]*== ERROR SUMMARY: \([0-9]*\) errors.*/\1/p' | \
	            awk '{ s += $$1 } END { print s + 0 }'); \
	    if [ $$rc -eq 0 ] && [ $$errs -eq 0 ]; then echo "$$n: ok, 0 errors ($$secs s)"; \
	    elif [ $$errs -ne 0 ]; then echo "$$n: $$errs valgrind errors ($$secs s), see $$dir/$$n.*.log"; status=1; \
	    else echo "$$n: failed, exit status $$rc ($$secs s), see $$dir/$$n.out"; status=1; fi; \
	done; exit $$status
