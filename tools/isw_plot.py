#!/usr/bin/python3
"""isw_plot.py - offline plots of isosweep results, headless (matplotlib Agg).

  isw_plot.py fragility CUBE.h5 --cases 0,5 [--measure NAME] --out F.png
      empirical exceedance fractions (points) of the damage states per measure for chosen
      cases, and the fitted lognormal curves when the cube has /fragility (isosweep fragility),
      with the band of their confidence bounds when it has /fragility/theta_lo etc.; NAME: one
      of the cube's /measure names or the start of one (acc, disp, resid)
  isw_plot.py bars CUBE.h5 [--pga 0.8] [--law NAME] [--PARAM VALUE ...] --out F.png
      the paper's Figures 4-12: P(exceed) at one PGA versus h0/h1 for the cases of friction law
      NAME (a key of /cases/law's flag_meanings; default: the first) whose case parameters
      PARAM (K, C, h1, mu0, r, vd: the /cases datasets) have the given values: one panel per
      measure, one bar per damage state. A parameter of the law not given must have one value
      among those cases.
  isw_plot.py pareto OPT.csv [--x P_acc_DS1] [--y P_disp_DS3] [--c P_resid_DS2] --out F.png
      scatter of the cases of an `isosweep optimize --csv` file, Pareto set highlighted
  isw_plot.py forces A.csv[:LABEL] [B.csv[:LABEL] ...] --out F.png
      Figure 13: spring force F_sh and friction capacity F_f versus x (`isosweep forces`)
  isw_plot.py hysteresis HIST.csv [--mass 300] --out F.png
      isolator force -m a_s and spring force F_sh versus x (`isosweep simulate --history`)
  isw_plot.py batch FILE
      one of the commands above per line (shell-like quoting), in one process: matplotlib
      starts once (`isosweep report` uses this); stops at the first failing line

Needs Debian's python3-matplotlib, python3-h5py, python3-numpy. Exit 0 ok, 1 bad data, 2 usage.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DS_COLORS = ["#4daf4a", "#377eb8", "#ff7f00", "#e41a1c"]
DPI = 110


class DataError(Exception):
    pass


def fail(msg, code=1):
    print("isw_plot: " + msg, file=sys.stderr)
    sys.exit(code)


def open_cube(path):
    import h5py

    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise DataError("%s: cannot open as HDF5 (%s)" % (path, e))
    for name in ("levels", "counts", "damage_states", "cases/K", "records/name"):
        if name not in f:
            raise DataError("%s: not an isosweep cube: /%s is missing" % (path, name))
    return f


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def ds_color(k):
    return DS_COLORS[k] if k < len(DS_COLORS) else "C%d" % k


def cube_measures(f):
    """The measure axis: names (/measure) and units (/damage_states measure_units), the unit
    in matplotlib's mathtext where it has a power."""
    import re

    names = [text(v) for v in f["measure"][...]]
    units = [u.strip() for u in text(f["damage_states"].attrs.get("measure_units", "")).split(",")]
    if len(units) != len(names):
        units = [""] * len(names)
    return names, [re.sub(r"\^(\w+)", r"$^{\1}$", u) for u in units]


def measure_index(f, word):
    """A measure by its name or the start of it (case-insensitive), from the cube."""
    names = cube_measures(f)[0]
    hits = [m for m, n in enumerate(names) if n.lower().startswith(word.lower())]
    if len(hits) != 1:
        raise DataError("--measure %s: not one of %s (or the start of one)" %
                        (word, ", ".join(names)))
    return hits[0]


def ds_names(f):
    return [text(v) for v in f["damage_state"][...]]


def cube_laws(f):
    """The friction laws' keys by /cases/law value (CF flag_values, flag_meanings)."""
    d = f["cases/law"]
    keys = text(d.attrs.get("flag_meanings", b"")).split()
    vals = [int(v) for v in d.attrs.get("flag_values", range(len(keys)))]
    if not keys or len(vals) != len(keys):
        raise DataError("/cases/law has no flag_values/flag_meanings naming the laws")
    return dict(zip(vals, keys))


def case_params(f):
    """The case parameters in the cube's order (/counts' coordinates), each with the keys of
    the laws it enters (its friction_laws attribute; None: it enters every case)."""
    g = f["cases"]
    order = text(f["counts"].attrs.get("coordinates", b"")).split() or sorted(g)
    out = []
    for n in order:
        if n in g and n != "law" and g[n].dtype.kind == "f":
            fl = g[n].attrs.get("friction_laws")
            out.append((n, None if fl is None else text(fl).split()))
    return out


def enters(laws_of, key):
    return laws_of is None or key in laws_of


def phi(z):
    from math import erfc, sqrt

    return np.array([0.5 * erfc(-v / sqrt(2.0)) for v in np.atleast_1d(z)])


def level_label(f):
    """The axis label of the cube's levels: what they measure (/levels intensity_measure)."""
    a = f["levels"].attrs
    im = a.get("intensity_measure", b"target_pga")
    im = im.decode() if isinstance(im, bytes) else str(im)
    if im == "sa":
        return "Sa(T1 = %g s, %g %% damping) (g)" % (a["period_s"], 100 * a["damping"])
    return "PGA of each record (g)" if im == "pga" else "PGA of the target spectrum (g)"


def box_band(xs, tlo, thi, blo, bhi):
    """The lowest and highest Phi(ln(x/theta)/beta) over theta in [tlo, thi], beta in
    [blo, bhi] at each x (bounds may be 0 or inf where the data do not bound them)."""
    def extreme(t, b_pos, b_neg):
        if not t > 0:
            return np.ones_like(xs)
        if np.isinf(t):
            return np.zeros_like(xs)
        z = np.log(xs / t)
        b = np.where(z >= 0, b_pos, b_neg)
        with np.errstate(divide="ignore", invalid="ignore"):
            q = np.where(np.isinf(b), 0.0, z / np.where(b > 0, b, 1.0))
            q = np.where(b > 0, q, np.sign(z) * np.inf)
        return phi(np.where(z == 0, 0.0, q))
    return extreme(thi, bhi, blo), extreme(tlo, blo, bhi)


def case_label(f, c):
    """case C (LAW): the parameters that describe a case of its law, but the mass."""
    g = f["cases"]
    key = cube_laws(f).get(int(g["law"][c]), "law %d" % int(g["law"][c]))
    ps = ["%s %g" % (n, g[n][c]) for n, laws_of in case_params(f)
          if n != "mass" and enters(laws_of, key)]
    return "case %d (%s): %s" % (c, key, ", ".join(ps))


def cmd_fragility(a):
    f = open_cube(a.cube)
    counts = f["counts"]
    nc = counts.shape[0]
    nrec = len(f["records/name"])
    x = f["levels"][...]
    ds = f["damage_states"][...]
    cases = [int(v) for v in a.cases.split(",")] if a.cases else [0]
    for c in cases:
        if c < 0 or c >= nc:
            raise DataError("case %d out of range (0..%d)" % (c, nc - 1))
    names, units = cube_measures(f)
    dsn = ds_names(f)
    meas = [measure_index(f, a.measure)] if a.measure else list(range(len(names)))
    fitted = "fragility" in f
    if fitted:
        theta = f["fragility/theta"][...]
        beta = f["fragility/beta"][...]
        flag = f["fragility/flag"][...]
    band = fitted and "theta_lo" in f["fragility"]
    if band:
        bnd = [f["fragility/" + k][...] for k in ("theta_lo", "theta_hi", "beta_lo", "beta_hi")]
        level = float(f["fragility/theta_lo"].attrs.get("level", float("nan")))
    xs = np.linspace(max(x[0], 1e-3), x[-1], 200)
    fig, axes = plt.subplots(len(cases), len(meas), figsize=(4.2 * len(meas), 3.3 * len(cases)),
                             squeeze=False)
    for i, c in enumerate(cases):
        block = counts[c, :, :, :]  # [level][measure][DS]
        for j, m in enumerate(meas):
            ax = axes[i][j]
            for k in range(len(dsn)):
                p = block[:, m, k] / float(nrec)
                lab = "%s (> %g %s)" % (dsn[k], ds[m, k], units[m])
                ax.plot(x, p, "o", ms=3, color=ds_color(k), label=lab)
                if fitted:
                    t, b, fl = theta[c, m, k], beta[c, m, k], int(flag[c, m, k])
                    if np.isfinite(t) and np.isfinite(b) and b > 0:
                        ax.plot(xs, phi(np.log(xs / t) / b), "-", color=ds_color(k), lw=1.2)
                        b4 = [v[c, m, k] for v in bnd] if band else [np.nan]
                        # a band only where all four bounds are finite and positive: with
                        # beta unbounded the box reaches P = 0.5 everywhere below theta_lo
                        if np.all(np.isfinite(b4)) and min(b4) > 0:
                            lo, hi = box_band(xs, *b4)
                            ax.fill_between(xs, lo, hi, color=ds_color(k), alpha=0.15, lw=0)
                    elif fl & 4 and np.isfinite(t):  # step: the limit curve
                        ax.plot(xs, (xs > t).astype(float), "--", color=ds_color(k), lw=1)
            ax.set_ylim(-0.03, 1.03)
            ax.set_xlim(0, x[-1] * 1.02)
            ax.grid(alpha=0.3)
            ax.set_xlabel(level_label(f))
            ax.set_ylabel("P(exceed)")
            ax.set_title("%s\n%s" % (names[m], case_label(f, c)), fontsize=7)
            if i == 0 and j == 0:
                ax.legend(fontsize=6, loc="lower right")
    fig.suptitle("Fragility: points = records exceeding / %d records%s%s" %
                 (nrec, "; lines = lognormal ML fits" if fitted else "",
                  "; bands = P over the %g%% bounds of theta and beta (none where a bound is "
                  "not finite)" % (100 * level)
                  if band else ""), fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=DPI)
    return 0


def bars_cases(f, a):
    """The bar chart's cases: law a.law (default: the cube's first), the given parameters
    (a.params: name -> value) and h0 ascending; the law key and the fixed parameters."""
    g = f["cases"]
    laws = cube_laws(f)
    key = a.law or laws[min(laws)]
    if key not in laws.values():
        raise DataError("--law %s: the cube's laws are %s" % (key, ", ".join(laws.values())))
    params = dict(case_params(f))
    sel = g["law"][...] == [v for v, k in laws.items() if k == key][0]
    for n, v in a.params.items():
        if n not in params:
            raise DataError("--%s: not a case parameter (%s)" % (n, ", ".join(params)))
        if not enters(params[n], key):
            raise DataError("--%s: law %s does not use it" % (n, key))
        sel &= np.abs(g[n][...] - v) <= 1e-9 * max(1.0, abs(v))
    idx = np.nonzero(sel)[0]
    if len(idx) == 0:
        raise DataError("no case of law %s with %s" %
                        (key, ", ".join("%s %g" % nv for nv in a.params.items()) or "any values"))
    fixed, vary = [], []
    for n, laws_of in params.items():
        if n in ("h0", "mass") or not enters(laws_of, key):
            continue
        v = np.unique(g[n][idx])
        (fixed if len(v) == 1 else vary).append((n, v[0]))
    if vary:
        raise DataError("the cases of law %s differ in %s: give %s" %
                        (key, ", ".join(n for n, _ in vary),
                         " ".join("--%s VALUE" % n for n, _ in vary)))
    return key, idx[np.argsort(g["h0"][idx])], fixed


def cmd_bars(a):
    f = open_cube(a.cube)
    g = f["cases"]
    x = f["levels"][...]
    nrec = len(f["records/name"])
    lv = int(np.argmin(np.abs(x - a.pga)))
    if abs(x[lv] - a.pga) > 1e-9 * max(1.0, a.pga):
        print("isw_plot: bars: no level at %g g: using %g g" % (a.pga, x[lv]), file=sys.stderr)
    key, idx, fixed = bars_cases(f, a)
    names = cube_measures(f)[0]
    dsn = ds_names(f)
    ratios = g["h0"][idx] / g["h1"][idx]
    counts = f["counts"]
    fig, axes = plt.subplots(1, len(names), figsize=(4.33 * len(names), 3.8), squeeze=False)
    w = 0.8 / len(dsn)
    pos = np.arange(len(idx))
    for m in range(len(names)):
        ax = axes[0][m]
        for k in range(len(dsn)):
            p = np.array([counts[c, lv, m, k] for c in idx]) / float(nrec)
            ax.bar(pos + (k - (len(dsn) - 1) / 2.0) * w, 100 * p, w, color=ds_color(k),
                   label=dsn[k])
        ax.set_xticks(pos)
        ax.set_xticklabels(["%.2f" % v for v in ratios])
        ax.set_xlabel("h0 / h1")
        ax.set_ylabel("P(exceed) (%)")
        ax.set_ylim(0, 100)
        ax.set_title(names[m], fontsize=9)
        ax.grid(axis="y", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    unit = {n: text(g[n].attrs.get("units", b"")) for n, _ in fixed}
    fig.suptitle("PGA %g g, law %s: %s (%d records)" %
                 (x[lv], key, ", ".join(("%s %g %s" % (n, v, unit[n]) if unit[n] != "1" else
                                         "%s %g" % (n, v)) for n, v in fixed), nrec), fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=DPI)
    return 0


def read_csv(path):
    try:
        with open(path, newline="") as fp:
            rows = list(csv.DictReader(fp))
    except OSError as e:
        raise DataError("%s: %s" % (path, e))
    if not rows:
        raise DataError("%s: no rows" % path)
    return rows


def col(rows, name, path):
    if name not in rows[0]:
        raise DataError("%s: no column '%s' (have: %s)" % (path, name, ", ".join(rows[0].keys())))
    return np.array([float(r[name]) if r[name] not in ("", "nan") else np.nan for r in rows])


def label_of(name):
    if name.startswith("P_") and "_DS" in name:
        m, k = name[2:].split("_DS")
        return "P(%s > DS%s) (%%)" % (m, k)
    if name.startswith("mean_"):
        return "mean over DS of P(%s > DS) (%%)" % name[5:]
    return name


def cmd_pareto(a):
    rows = read_csv(a.csv)
    px, py, pc = col(rows, a.x, a.csv), col(rows, a.y, a.csv), col(rows, a.c, a.csv)
    par = col(rows, "pareto", a.csv) > 0
    feas = col(rows, "feasible", a.csv) > 0
    fig, ax = plt.subplots(figsize=(6.4, 5))
    ax.scatter(100 * px[~feas], 100 * py[~feas], s=10, c="#bbbbbb", label="infeasible")
    sc = ax.scatter(100 * px[feas], 100 * py[feas], s=14, c=100 * pc[feas], cmap="viridis",
                    vmin=0, vmax=max(1e-9, 100 * np.nanmax(pc)) if len(pc) else 1,
                    label="feasible")
    ax.scatter(100 * px[par], 100 * py[par], s=60, facecolors="none", edgecolors="#d62728",
               linewidths=1.5, label="Pareto set (%d)" % int(par.sum()))
    cb = fig.colorbar(sc, ax=ax)
    cb.set_label(label_of(a.c))
    ax.set_xlabel(label_of(a.x))
    ax.set_ylabel(label_of(a.y))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(a.title or os.path.basename(a.csv), fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=DPI)
    return 0


def cmd_forces(a):
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for i, spec in enumerate(a.csv):
        path, _, label = spec.partition(":")
        rows = read_csv(path)
        x, fsh, ff = col(rows, "x_m", path), col(rows, "fsh_kn", path), col(rows, "ff_kn", path)
        lab = label or os.path.basename(path)
        color = "C%d" % i
        ax.plot(x, fsh, "-", color=color, label="F_sh " + lab)
        ax.plot(x, ff, "--", color=color, label="F_f " + lab)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("force (kN)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("Spring force and friction capacity versus displacement (Figure 13)", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=DPI)
    return 0


def cmd_hysteresis(a):
    rows = read_csv(a.csv)
    x, acc, fsh = col(rows, "x_m", a.csv), col(rows, "as_mps2", a.csv), col(rows, "fsh_kn", a.csv)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    ax.plot(x, -a.mass * acc, "-", lw=0.8, label="isolator force -m a_s")
    ax.plot(x, fsh, "-", lw=1.2, label="spring F_sh")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("force (kN)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("Hysteresis (%s, m = %g t)" % (os.path.basename(a.csv), a.mass), fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=DPI)
    return 0


def bars_params(extra, ap):
    """bars' --PARAM VALUE pairs (the case parameters are the cube's, checked against it)."""
    out = {}
    for i in range(0, len(extra), 2):
        n = extra[i]
        if not n.startswith("--") or i + 1 >= len(extra):
            ap.error("bars: '%s': expected --PARAM VALUE" % n)
        try:
            out[n[2:]] = float(extra[i + 1])
        except ValueError:
            ap.error("bars: %s %s: not a number" % (n, extra[i + 1]))
    return out


def main(argv):
    ap = argparse.ArgumentParser(prog="isw_plot.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd")
    p = sub.add_parser("fragility")
    p.add_argument("cube")
    p.add_argument("--cases", default="0")
    p.add_argument("--measure")
    p.add_argument("--out", required=True)
    p = sub.add_parser("bars", allow_abbrev=False)
    p.add_argument("cube")
    p.add_argument("--pga", type=float, default=0.8)
    p.add_argument("--law")
    p.add_argument("--out", required=True)
    p = sub.add_parser("pareto")
    p.add_argument("csv")
    p.add_argument("--x", default="P_acc_DS1")
    p.add_argument("--y", default="P_disp_DS3")
    p.add_argument("--c", default="P_resid_DS2")
    p.add_argument("--title")
    p.add_argument("--out", required=True)
    p = sub.add_parser("forces")
    p.add_argument("csv", nargs="+")
    p.add_argument("--out", required=True)
    p = sub.add_parser("hysteresis")
    p.add_argument("csv")
    p.add_argument("--mass", type=float, default=300.0)
    p.add_argument("--out", required=True)
    p = sub.add_parser("batch")
    p.add_argument("file")
    a, extra = ap.parse_known_args(argv)
    if a.cmd == "bars":
        a.params = bars_params(extra, ap)
    elif extra:
        ap.error("unrecognized arguments: %s" % " ".join(extra))
    if not a.cmd:
        ap.print_usage(sys.stderr)
        return 2
    if a.cmd == "batch":
        import shlex

        try:
            with open(a.file) as fp:
                lines = [ln for ln in fp.read().splitlines() if ln.strip() and not ln.startswith("#")]
        except OSError as e:
            fail("batch: %s: %s" % (a.file, e))
        for n, ln in enumerate(lines, 1):
            rc = main(shlex.split(ln))
            if rc:
                fail("batch: %s:%d: '%s' failed" % (a.file, n, ln), rc)
        return 0
    try:
        return {"fragility": cmd_fragility, "bars": cmd_bars, "pareto": cmd_pareto,
                "forces": cmd_forces, "hysteresis": cmd_hysteresis}[a.cmd](a)
    except DataError as e:
        fail("%s: %s" % (a.cmd, e))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
