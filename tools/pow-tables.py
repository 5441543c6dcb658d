#!/usr/bin/env python3
"""pow-tables.py -- prints the tables of src/core/pow_tables.c (exact
Phong's power in vector lanes, src/core/pow_simd.h) as C99 hexadecimal
floats:

  sl_pow_r[j] = 1 / c_j rounded to 9 significant bits, c_j = 1 + (j + 1/2) / 128
  sl_pow_l[j] = -log2(sl_pow_r[j]), rounded to double
  sl_pow_t[j] = 2^(j / 64), rounded to double
"""
import math


def nine_bits(v):
    e = math.frexp(v)[1]
    return round(v * 2 ** (9 - e)) / 2 ** (9 - e)


def table(name, values):
    print("const double %s[%d] = {" % (name, len(values)))
    for i in range(0, len(values), 4):
        print("    " + ", ".join(float.hex(v) for v in values[i:i + 4]) + ",")
    print("};")


r = [nine_bits(1 / (1 + (j + 0.5) / 128)) for j in range(128)]
table("sl_pow_r", r)
table("sl_pow_l", [-math.log2(v) for v in r])
table("sl_pow_t", [2 ** (j / 64) for j in range(64)])
