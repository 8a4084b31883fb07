#!/usr/bin/python3
"""resume_compare.py A.h5 B.h5 - exit 0 when two cubes have bit-identical /counts, /failed,
/unsettled and /peaks (NaN compared by bits too) and both are complete; else print what
differs and exit 1."""
import sys

import h5py
import numpy as np


def main(a, b):
    bad = []
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        for f, name in ((fa, a), (fb, b)):
            if int(f.attrs.get("complete", 0)) != 1:
                bad.append(f"{name}: not complete")
        for ds in ("counts", "failed", "unsettled", "peaks"):
            if (ds in fa) != (ds in fb):
                bad.append(f"/{ds} in one file only")
                continue
            if ds not in fa:
                continue
            x, y = fa[ds][...], fb[ds][...]
            if x.shape != y.shape or x.dtype != y.dtype:
                bad.append(f"/{ds}: shape/type {x.shape} {x.dtype} vs {y.shape} {y.dtype}")
            elif x.tobytes() != y.tobytes():
                n = int(np.count_nonzero(x.view(np.uint8) != y.view(np.uint8)))
                bad.append(f"/{ds}: {n} bytes differ")
    for m in bad:
        print(f"resume_compare: {m}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
