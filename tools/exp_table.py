#!/usr/bin/env python3
"""Prints the rows of `EXP_TABLE` and the split constants of src/elementary.rs.

Row j is (h_j, t_j): h_j = 2^(j/128) rounded to double, t_j = (2^(j/128) - h_j)/h_j rounded.
Needs mpmath (`pip install mpmath`); the crate never runs this script, its output is pasted.
"""
import struct

import mpmath

mpmath.mp.prec = 200
N = 128


def bits(x: float) -> str:
    return "0x%016X" % struct.unpack("<Q", struct.pack("<d", x))[0]


for j in range(N):
    v = mpmath.mpf(2) ** (mpmath.mpf(j) / N)
    h = float(v)
    t = float((v - h) / h)
    print(f"    [f64::from_bits({bits(h)}), f64::from_bits({bits(t)})],")

ln2_n = mpmath.log(2) / N
quantum = mpmath.mpf(2) ** (mpmath.floor(mpmath.log(ln2_n, 2)) - 35)  # 36 significant bits
hi = float(mpmath.nint(ln2_n / quantum) * quantum)
lo = float(ln2_n - hi)
print("EXP_N_OVER_LN2", bits(float(N / mpmath.log(2))))
print("LN2_N_HI", bits(hi), "LN2_N_LO", bits(lo))
