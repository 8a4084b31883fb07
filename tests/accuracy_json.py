"""The shape of `isosweep accuracy --json` that every accuracy test checks first (used by
accuracy_cli.sh and accuracy_reference.sh): load(path) returns the object, the list of failed
checks and need(ok, what), which appends `what` to that list when ok is false."""
import json

TOP_KEYS = ["records_spec", "records", "synthetic", "mean_npts", "analyses", "cases_per_record",
            "levels_per_case", "never_slip", "floors", "tolerances", "quantile", "reference",
            "candidates"]


def load(path):
    d = json.load(open(path))
    bad = []

    def need(ok, what):
        if not ok:
            bad.append(what)

    for k in TOP_KEYS:
        need(k in d, "top-level key " + k)
    return d, bad, need
