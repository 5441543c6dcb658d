/* fuzz_mtl.c — libFuzzer target for the MTL loader: the bytes as an MTL file,
 * loaded and checked
 * (tests/fuzz/harness.h).  Built and run by `make fuzz` (mk/fuzz.mk).
 * A misbehaviour that does not crash by itself (a write outside a buffer,
 * a bad value in a result) is turned into a crash so libFuzzer keeps the
 * input. */
#include "harness.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char msg[256];
    if (fuzz_mtl_one(data, size, msg, sizeof msg)) {
        fprintf(stderr, "fuzz_mtl: %s\n", msg);
        abort();
    }
    return 0;
}
