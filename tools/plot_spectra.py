#!/usr/bin/python3
"""plot_spectra.py - the paper's Figure 2: target spectrum, the suite's mean scaled spectrum and
every scaled record, on log axes, as a PNG. The spectra come from isosweep itself (no spectra
are re-computed here):

    isosweep records scale --records LIB.h5 --json --plot-periods 0.05:10:150log > s.json
    tools/plot_spectra.py s.json figure2.png          (or -o figure2.png)

Two suites side by side: the median spectral displacement Sd(T) = PSA g (T / 2 pi)^2 of the
scaled records, with their 16-84 % band, of s.json next to other.json's (and the target's):

    tools/plot_spectra.py s.json --compare other.json sd.png

or in one go (runs the isosweep binary given, with the same record and target options):

    tools/plot_spectra.py --isosweep build/isosweep --records LIB.h5 -o figure2.png

Needs Debian's python3-matplotlib (Agg backend, headless)."""
import argparse
import json
import shlex
import subprocess
import sys

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(args):
    if args.json:
        with open(args.json) if args.json != "-" else sys.stdin as f:
            return json.load(f)
    cmd = [args.isosweep, "records", "scale", "--records", args.records, "--json",
           "--plot-periods", args.periods] + args.extra
    out = subprocess.run(cmd, check=True, stdout=subprocess.PIPE).stdout
    return json.loads(out)


def spectra(d):
    """periods, target PSA (g, None where undefined), scaled record PSA rows (g)."""
    if "plot" in d:
        p = d["plot"]
        return p["periods"], p["target_g"], p["scaled_psa_g"]
    return d["periods"], d["target_g"], [[r["factor"] * v for v in r["psa_g"]]
                                         for r in d["records"]]


def quantile(v, q):
    """The q-quantile of v, linear between order statistics."""
    v = sorted(v)
    x = q * (len(v) - 1)
    i = int(math.floor(x))
    j = min(i + 1, len(v) - 1)
    return v[i] + (x - i) * (v[j] - v[i])


def sd_m(psa_g, t, g):
    return psa_g * g * (t / (2 * math.pi)) ** 2


def plot_compare(args, suites):
    """Median Sd(T) and 16-84 % band of each suite (scaled records), log axes."""
    g = args.g
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    colors = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    targets = set()
    for k, (label, d) in enumerate(suites):
        periods, target, rows = spectra(d)
        keep = [i for i, t in enumerate(periods) if t > 0]
        px = [periods[i] for i in keep]
        sd = [[sd_m(row[i], periods[i], g) for row in rows] for i in keep]
        c = colors[k % len(colors)]
        ax.fill_between(px, [quantile(v, 0.16) for v in sd], [quantile(v, 0.84) for v in sd],
                        color=c, alpha=0.15, lw=0)
        ax.plot(px, [quantile(v, 0.5) for v in sd], color=c, lw=2.0,
                label="%s: median of %d (16-84 %% shaded)" % (label, len(rows)))
        name = d.get("target", "?")
        if name not in targets:  # each different target once, dashed in its suite's colour
            tx = [(periods[i], sd_m(target[i], periods[i], g)) for i in keep
                  if target[i] is not None]
            ax.plot([a for a, _ in tx], [b for _, b in tx], "--", lw=1.4,
                    color="k" if not targets else c, label="target: %s" % name)
            targets.add(name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("period T (s)")
    ax.set_ylabel("spectral displacement Sd (m), %g%% damping, scaled to the target"
                  % (100 * suites[0][1].get("damping", 0.05)))
    ax.set_title(args.title or "median spectral displacement of the scaled records", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(args.out, dpi=args.dpi)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("json", nargs="?", help="output of 'isosweep records scale --json "
                    "--plot-periods ...' ('-' for stdin)")
    ap.add_argument("png", nargs="?", help="PNG to write (or -o)")
    ap.add_argument("-o", "--out", help="PNG to write")
    ap.add_argument("--compare", action="append", default=[], metavar="JSON",
                    help="another suite's 'records scale --json --plot-periods' output: draw "
                    "the median Sd(T) and 16-84 %% band of both (repeatable)")
    ap.add_argument("--label", action="append", default=[],
                    help="with --compare: a name per suite, in order (default: the file names)")
    ap.add_argument("--g", type=float, default=9.81, help="g for Sd, m/s^2 (9.81)")
    ap.add_argument("--isosweep", help="run this isosweep binary instead of reading JSON")
    ap.add_argument("--records", help="with --isosweep: the records (folder, LIB.h5, ...)")
    ap.add_argument("--periods", default="0.05:10:150log", help="with --isosweep: plot grid")
    ap.add_argument("--title", default=None)
    ap.add_argument("--dpi", type=int, default=150)
    ap.add_argument("--scale-args", default="",
                    help="with --isosweep: further options for 'records scale', one string "
                    "(e.g. \"--site II --group 2\")")
    args = ap.parse_intermixed_args()
    args.extra = shlex.split(args.scale_args)
    if args.isosweep and args.json and not args.png and not args.out:
        args.json, args.png = None, args.json  # one positional with --isosweep: the PNG
    if args.out and args.png:
        ap.error("give the PNG once (positional or -o)")
    args.out = args.out or args.png
    if not args.out:
        ap.error("no PNG to write (positional or -o)")
    if not args.json and not (args.isosweep and args.records):
        ap.error("give a JSON file, or --isosweep BIN --records SPEC")
    d = load(args)
    if args.compare:
        suites = [(args.json or args.records, d)]
        for c in args.compare:
            with open(c) as f:
                suites.append((c, json.load(f)))
        for k, lab in enumerate(args.label[:len(suites)]):
            suites[k] = (lab, suites[k][1])
        return plot_compare(args, suites)
    periods, target, rows = spectra(d)
    mean = d["plot"]["mean_scaled_g"] if "plot" in d else d["mean_scaled_g"]
    keep = [i for i, t in enumerate(periods) if t > 0]  # log axes
    px = [periods[i] for i in keep]

    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    for k, row in enumerate(rows):
        ax.plot(px, [row[i] for i in keep], color="0.65", lw=0.7,
                label="scaled records (%d)" % len(rows) if k == 0 else None)
    ax.plot(px, [mean[i] for i in keep], color="tab:blue", lw=2.2, label="suite mean")
    tx = [(periods[i], target[i]) for i in keep if target[i] is not None]
    ax.plot([a for a, _ in tx], [b for _, b in tx], "k--", lw=2.0, label="target")
    lo, hi = d.get("band_s", [None, None])
    if lo:
        ax.axvspan(lo, hi, color="tab:orange", alpha=0.07, label="matching band")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("period T (s)")
    ax.set_ylabel("pseudo-spectral acceleration (g), %g%% damping" % (100 * d.get("damping",
                                                                                0.05)))
    ax.set_title(args.title or "%s\nmethod %s: mean-spectrum misfit max %.1f %%, mean %.1f %%"
                 % (d.get("target", "target"), d.get("method", "?"), d["misfit_max_pct"],
                    d["misfit_mean_pct"]), fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(args.out, dpi=args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(main())
