#!/usr/bin/python3
"""plot_spectra.py - the paper's Figure 2: target spectrum, the suite's mean scaled spectrum and
every scaled record, on log axes, as a PNG. The spectra come from isosweep itself (no spectra
are re-computed here):

    isosweep records scale --records LIB.h5 --json --plot-periods 0.05:10:150log > s.json
    tools/plot_spectra.py s.json -o figure2.png

or in one go (runs the isosweep binary given, with the same record and target options):

    tools/plot_spectra.py --isosweep build/isosweep --records LIB.h5 -o figure2.png

Needs Debian's python3-matplotlib (Agg backend, headless)."""
import argparse
import json
import shlex
import subprocess
import sys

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


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("json", nargs="?", help="output of 'isosweep records scale --json "
                    "--plot-periods ...' ('-' for stdin)")
    ap.add_argument("-o", "--out", required=True, help="PNG to write")
    ap.add_argument("--isosweep", help="run this isosweep binary instead of reading JSON")
    ap.add_argument("--records", help="with --isosweep: the records (folder, LIB.h5, ...)")
    ap.add_argument("--periods", default="0.05:10:150log", help="with --isosweep: plot grid")
    ap.add_argument("--title", default=None)
    ap.add_argument("--dpi", type=int, default=150)
    ap.add_argument("--scale-args", default="",
                    help="with --isosweep: further options for 'records scale', one string "
                    "(e.g. \"--site II --group 2\")")
    args = ap.parse_args()
    args.extra = shlex.split(args.scale_args)
    if not args.json and not (args.isosweep and args.records):
        ap.error("give a JSON file, or --isosweep BIN --records SPEC")
    d = load(args)
    if "plot" in d:
        p = d["plot"]
        periods, target, mean, rows = p["periods"], p["target_g"], p["mean_scaled_g"], \
            p["scaled_psa_g"]
    else:  # only the band: scale the stored unscaled spectra
        periods, target, mean = d["periods"], d["target_g"], d["mean_scaled_g"]
        rows = [[r["factor"] * v for v in r["psa_g"]] for r in d["records"]]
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
