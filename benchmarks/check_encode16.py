"""Exhaustive check of the exact 16-bit encode: every float32 from 0 to 1.

``lfw.color.encode.encode_srgb16`` (the table look-up; compiled when Numba is
there) against ``srgb16_formula`` (the float32 definition) on all
1,065,353,217 bit patterns from 0.0 to 1.0, 16 M at a time; also checks that
the formula rises by at most one code a step (what makes a threshold table
exact). About 15-20 s on one core. The tests check every threshold and its
neighbours; this is the whole range, once.

    python benchmarks/check_encode16.py
"""
from __future__ import annotations

import time

import numpy as np


def main() -> None:
    from lfw.color.codes import srgb16_formula
    from lfw.color.encode import encode_srgb16
    one = int(np.float32(1.0).view(np.int32))
    step = 1 << 24
    mismatches = jumps = 0
    previous = 0
    t0 = time.perf_counter()
    for start in range(0, one + 1, step):
        x = np.arange(start, min(one + 1, start + step), dtype=np.int32).view(np.float32)
        reference = srgb16_formula(x)
        mismatches += int((encode_srgb16(x) != reference).sum())
        steps = np.diff(np.concatenate([[previous], reference.astype(np.int64)]))
        jumps += int(((steps < 0) | (steps > 1)).sum())
        previous = int(reference[-1])
    print(f"{one + 1:,} float32 values from 0 to 1 in {time.perf_counter() - t0:.1f} s: "
          f"{mismatches} mismatches, {jumps} steps other than 0 or +1 code")


if __name__ == "__main__":
    main()
