#!/usr/bin/python3
"""isw_paper_numbers.py - the paper's quoted exceedance probabilities and qualitative claims,
computed from the cubes of jobs/paper-figures*.job and jobs/paper-section7*.job, printed as
Markdown (docs/paper-reproduction.md is written from its output).

  isw_paper_numbers.py --suite NAME FIGS.h5 SECTION7.h5 [--suite NAME FIGS.h5 SECTION7.h5 ...]
                       [--pga 0.8]

Probabilities are empirical: records exceeding / records at the level nearest --pga. The
paper's cases name their friction law by key (const, variable) and the measures by the start of
their names (acc, disp, resid); both are looked up in each cube (/cases/law flag_meanings,
/measure), never assumed by position.
"""
import argparse
import sys

import h5py
import numpy as np

# (label, case selector, [(measure, DS index 0-based, paper value %)])
QUOTED = [
    ("K 100, C 0, h1 1.0, h0 0.8, mu0 0.005, r 0.01",
     dict(K=100, C=0, h1=1.0, h0=0.8, mu0=0.005, r=0.01, law="const"),
     [("acc", 0, 26), ("disp", 2, 50), ("resid", 2, 60)]),
    ("K 100, C 50, h1 1.0, h0 0.8, mu0 0.005, r 0",
     dict(K=100, C=50, h1=1.0, h0=0.8, mu0=0.005, r=0, law="const"),
     [("acc", 0, 33), ("disp", 2, 40), ("resid", 2, 45)]),
    ("K 100, C 100, h1 1.0, h0 0.1, mu0 0.005, r 0",
     dict(K=100, C=100, h1=1.0, h0=0.1, mu0=0.005, r=0, law="const"),
     [("acc", 1, 26), ("disp", 2, 31), ("resid", 1, 17)]),
]
S7 = [(0.001, 0, 12.3, 40.6), (0.002, 0, 10.7, 41.4), (0.003, 0, 9.2, 42.2), (0.003, 10, 10.1, 39.6)]


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class Cube:
    def __init__(self, path, pga):
        f = h5py.File(path, "r")
        self.path = path
        self.levels = f["levels"][...]
        self.l = int(np.argmin(np.abs(self.levels - pga)))
        self.pga = self.levels[self.l]
        self.nrec = len(f["records/name"])
        self.counts = f["counts"][:, self.l, :, :]  # [case][measure][DS]
        g = f["cases"]
        self.par = {k: g[k][...] for k in ("K", "C", "h1", "h0", "mu0", "r", "vd", "law")}
        d = g["law"]
        keys = text(d.attrs["flag_meanings"]).split()
        self.laws = dict(zip(keys, (int(v) for v in d.attrs["flag_values"])))
        self.measures = [text(v) for v in f["measure"][...]]
        self.nds = self.counts.shape[2]

    def law(self, key):
        """The /cases/law value of law key; None when the cube has no such law."""
        return self.laws.get(key)

    def m(self, word):
        """The measure whose name starts with word."""
        hits = [i for i, n in enumerate(self.measures) if n.startswith(word)]
        if len(hits) != 1:
            sys.exit("isw_paper_numbers: %s: no one measure '%s' in %s" %
                     (self.path, word, ", ".join(self.measures)))
        return hits[0]

    def find(self, **kw):
        sel = np.ones(len(self.par["K"]), bool)
        for k, v in kw.items():
            if k == "law":
                if self.law(v) is None:
                    return None
                sel &= self.par[k] == self.law(v)
            else:
                sel &= np.abs(self.par[k] - v) <= 1e-9 * max(1.0, abs(v))
        idx = np.nonzero(sel)[0]
        return int(idx[0]) if len(idx) else None

    def p(self, c, m, k):
        return 100.0 * self.counts[c, self.m(m), k] / self.nrec


def pct(v):
    return "n/a" if v is None else "%.1f" % v


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--suite", nargs=3, action="append", metavar=("NAME", "FIGS", "S7"),
                    required=True)
    ap.add_argument("--pga", type=float, default=0.8)
    a = ap.parse_args(argv)
    suites = [(n, Cube(f, a.pga), Cube(s, a.pga)) for n, f, s in a.suite]
    names = [s[0] for s in suites]
    out = []
    out.append("### Quoted exceedance probabilities (%%), PGA %g g\n" % a.pga)
    out.append("| case | P(measure > DS) | paper | " + " | ".join(names) + " |")
    out.append("|---|---|---|" + "---|" * len(names))
    for label, sel, items in QUOTED:
        for m, k, paper in items:
            vals = []
            for _, fc, _ in suites:
                c = fc.find(**sel)
                vals.append(pct(fc.p(c, m, k) if c is not None else None))
            out.append("| %s | %s > DS%d | %g | %s |" % (label, m, k + 1, paper, " | ".join(vals)))
    for vd, C, pa, pd in S7:
        label = "variable law, mu0 0.001, K 100, h1 1.0, h0 0.8, Vd %g, C %g" % (vd, C)
        for m, k, paper in (("acc", 0, pa), ("disp", 2, pd)):
            vals = []
            for _, _, sc in suites:
                c = sc.find(vd=vd, C=C, law="variable")
                vals.append(pct(sc.p(c, m, k) if c is not None else None))
            out.append("| %s | %s > DS%d | %g | %s |" % (label, m, k + 1, paper, " | ".join(vals)))
        vals = []
        for _, _, sc in suites:
            c = sc.find(vd=vd, C=C, law="variable")
            vals.append("n/a" if c is None else
                        "%.1f" % max(sc.p(c, "resid", k) for k in range(sc.nds)))
        out.append("| %s | resid > any DS (max) | 0 | %s |" % (label, " | ".join(vals)))

    out.append("\n### Qualitative claims (PGA %g g)\n" % a.pga)
    for name, fc, sc in suites:
        out.append("**%s** (%s: %d records; %s)\n" % (name, fc.path, fc.nrec, sc.path))
        # (a) looser spring: h0/h1 up -> acceleration down, residual up (K 100, C 0, mu0 .005, r 0)
        for h1 in (0.5, 1.0):
            hs = sorted({float(h) for h, hh in zip(fc.par["h0"], fc.par["h1"]) if abs(hh - h1) < 1e-9})
            rows = []
            for h0 in hs:
                c = fc.find(K=100, C=0, h1=h1, h0=h0, mu0=0.005, r=0, law="const")
                if c is not None:
                    rows.append((h0 / h1, fc.p(c, "acc", 0), fc.p(c, "acc", 1), fc.p(c, "resid", 0),
                                 fc.p(c, "resid", 2)))
            if rows:
                out.append("- looser spring (K 100, C 0, mu0 0.005, r 0, h1 %g), h0/h1 -> "
                           "P(acc>DS1), P(acc>DS2), P(resid>DS1), P(resid>DS3) %%: " % h1 +
                           "; ".join("%.2f: %.0f, %.0f, %.0f, %.0f" % r for r in rows))
        # (b) damping: C 0 / 50 / 100 at h1 1.0 for several h0
        for h0 in (0.1, 0.4, 0.8):
            rows = []
            for C in (0, 50, 100):
                c = fc.find(K=100, C=C, h1=1.0, h0=h0, mu0=0.005, r=0, law="const")
                if c is not None:
                    rows.append((C, fc.p(c, "disp", 1), fc.p(c, "disp", 2), fc.p(c, "acc", 0),
                                 fc.p(c, "acc", 1)))
            if rows:
                out.append("- damping (K 100, h1 1.0, h0 %g, mu0 0.005, r 0), C -> P(disp>DS2), "
                           "P(disp>DS3), P(acc>DS1), P(acc>DS2) %%: " % h0 +
                           "; ".join("%g: %.0f, %.0f, %.0f, %.0f" % r for r in rows))
        # (c) variable law: residual exceedance
        vlaw = sc.law("variable")
        var = [] if vlaw is None else np.nonzero(sc.par["law"] == vlaw)[0]
        if len(var):
            mx = max(sc.p(c, "resid", 0) for c in var)
            out.append("- variable law: the largest P(resid > DS1) over its %d cases: %.1f %%"
                       % (len(var), mx))
        # (d) trade-off: rank correlation of P(acc>DS1) and P(disp>DS3) over the cube's cases
        acc, disp = fc.m("acc"), fc.m("disp")
        pa = fc.counts[:, acc, 0].astype(float)
        pdp = fc.counts[:, disp, 2].astype(float)
        pa2 = fc.counts[:, acc, 1].astype(float)
        pd2 = fc.counts[:, disp, 1].astype(float)

        def spearman(x, y):
            rx = np.argsort(np.argsort(x)).astype(float)
            ry = np.argsort(np.argsort(y)).astype(float)
            if rx.std() == 0 or ry.std() == 0:
                return float("nan")
            return float(np.corrcoef(rx, ry)[0, 1])

        out.append("- trade-off over the %d cases: Spearman rank correlation of P(acc>DS1) with "
                   "P(disp>DS3) %.2f, of P(acc>DS2) with P(disp>DS2) %.2f (negative = trade-off)"
                   % (len(pa), spearman(pa, pdp), spearman(pa2, pd2)))
        out.append("")
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
