#!/usr/bin/env python3
"""Compare two Google Benchmark JSON outputs (--benchmark_out=FILE --benchmark_out_format=json).

    scripts/bench-compare.py BASELINE.json NEW.json [--metric real_time|cpu_time]

For each benchmark present in both (with repetitions: the *_median aggregate when present, else
the median of the repetitions), prints baseline, new, ratio new/baseline, and the cost counter of
both; then the geometric mean of the ratios. Only the standard library: any python3 works.
"""
import json
import math
import statistics
import sys


def load(path, metric):
    with open(path) as f:
        doc = json.load(f)
    runs, medians, cost = {}, {}, {}
    for b in doc.get("benchmarks", []):
        if b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = b[metric]
            continue
        runs.setdefault(name, []).append(b[metric])
        if "cost" in b:
            cost[name] = b["cost"]
    out = {n: medians.get(n, statistics.median(v)) for n, v in runs.items()}
    for n, v in medians.items():
        out.setdefault(n, v)
    return out, cost, doc.get("context", {})


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    metric = "real_time"
    for a in argv[1:]:
        if a.startswith("--metric="):
            metric = a.split("=", 1)[1]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    (a, ca, xa), (b, cb, xb) = load(args[0], metric), load(args[1], metric)
    print(f"baseline: {xa.get('tebench_commit', '?')[:12]}  new: {xb.get('tebench_commit', '?')[:12]}  ({metric})")
    ratios = []
    width = max([len(n) for n in a] + [10])
    print(f"{'benchmark':<{width}} {'baseline':>12} {'new':>12} {'new/base':>9} {'cost base':>12} {'cost new':>12}")
    for n in sorted(set(a) & set(b)):
        r = b[n] / a[n] if a[n] > 0 else float("nan")
        if r > 0:
            ratios.append(math.log(r))
        print(f"{n:<{width}} {a[n]:>12.4g} {b[n]:>12.4g} {r:>9.3f} {ca.get(n, float('nan')):>12.6g} {cb.get(n, float('nan')):>12.6g}")
    for n in sorted(set(a) ^ set(b)):
        print(f"{n:<{width}} only in {'baseline' if n in a else 'new'}")
    if ratios:
        print(f"geometric mean of new/baseline over {len(ratios)} benchmark(s): {math.exp(sum(ratios) / len(ratios)):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
