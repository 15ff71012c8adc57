"""Figure 2.6b of docs/validation.md: where the saltation layer's high hops come from, from the
hop and impact files of `studies/examples/hop_origins.rs` (DEM-bed runs, splash-bed runs) and a
splash table.

Left: the rebound's vertical speed over the impact speed against the impactor's spin (as a
fraction of rolling, -omega r / v; +1 rolling the way it moves), impacts faster than 0.5 m/s at
10-30 degrees: each coupled run that has spins (the DEM bed's, the spin-matched splash bed's),
and the table's shots. Right: hops per second and metre
of bed whose apex (the grain's bottom above the surface) exceeds a height, for each set of runs.
Printed: the same numbers, and the rebound statistics by impact speed.

    python3 docs/scripts/hop_origins.py --dem 'hops/dem*' --splash 'old=hops/sp*' \
        --splash 'spin=hops/spn*' --table splash_table.json --out docs/img/hop_origins.svg

`--dem` and `--splash` are glob patterns of the example's `--out` prefixes (each matching
PREFIX-hops.csv and PREFIX-impacts.csv), recorded from `--from` (1 s) to `run.t_max` (3.5 s) on
a strip of `--length` (0.05 m).
"""
import argparse
import csv
import glob
import json
import math
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

BINS = [(-1.01, -0.5), (-0.5, 0.0), (0.0, 0.5), (0.5, 1.01)]
HEIGHTS_CM = [0.5, 1, 2, 3, 4, 5, 6, 8]


def rows(pattern, kind):
    files = sorted(glob.glob(f"{pattern}-{kind}.csv"))
    out = []
    for f in files:
        for r in csv.DictReader(open(f)):
            out.append({k: (v if k == "origin" else float(v)) for k, v in r.items()})
    return out, len(files)


def rolling(spin, radius, speed):
    return -spin * radius / speed


def by_spin(points):
    """[(bin centre, mean, standard error, n)] of (rolling fraction, vy/v) points."""
    out = []
    for lo, hi in BINS:
        ys = [y for f, y in points if lo <= f < hi]
        if len(ys) > 4:
            out.append((0.5 * (lo + hi), statistics.mean(ys), statistics.stdev(ys) / len(ys) ** 0.5, len(ys)))
    return out


def exceedance(hops, runs, seconds, length):
    norm = 1.0 / (runs * seconds * length)
    return [sum(1 for h in hops if h["apex"] > z / 100) * norm for z in HEIGHTS_CM]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dem", required=True)
    ap.add_argument("--splash", action="append", default=[], help="LABEL=PATTERN")
    ap.add_argument("--table")
    ap.add_argument("--from", dest="start", type=float, default=1.0)
    ap.add_argument("--t-max", type=float, default=3.5)
    ap.add_argument("--length", type=float, default=0.05)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    seconds = a.t_max - a.start

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    sets = [("DEM bed", a.dem)] + [tuple(s.split("=", 1)) for s in a.splash]
    for k, (label, pattern) in enumerate(sets):
        color = f"C{k}"  # one colour per set of runs, in both panels
        hops, runs = rows(pattern, "hops")
        impacts, _ = rows(pattern, "impacts")
        ex = exceedance(hops, runs, seconds, a.length)
        print(f"{label}: {runs} runs, {len(impacts)} impacts")
        print("  hops/s/m with apex above " + ", ".join(f"{z} cm: {e:.0f}" for z, e in zip(HEIGHTS_CM, ex)))
        for lo, hi in [(0.5, 1.0), (1.0, 2.0), (2.0, 6.0)]:
            xs = [r for r in impacts if lo <= r["speed"] < hi]
            rb = [r["vout_y"] / r["speed"] for r in xs if r["rebound"] == 1]
            if len(rb) > 4:
                q = sorted(rb)
                print(
                    f"  impacts {lo}-{hi} m/s: {len(xs) / runs:.1f} per run, rebound {len(rb) / len(xs):.2f}, "
                    f"vy/v mean {statistics.mean(rb):.3f} ± {statistics.stdev(rb) / len(rb) ** 0.5:.3f}, "
                    f"90 % {q[int(0.9 * len(q))]:.2f}, 97 % {q[int(0.97 * len(q))]:.2f}"
                )
        right.semilogy(HEIGHTS_CM, ex, "o-", color=color, label=f"{label} ({runs} runs)")
        # The coupled run's impacts by the impactor's spin (a run without spins has none to show).
        pts = [
            (r["topspin"], r["vout_y"] / r["speed"])
            for r in impacts
            if "topspin" in r and r["speed"] > 0.5 and 10 <= r["angle_deg"] < 30 and r["rebound"] == 1
        ]
        if any(f != 0.0 for f, _ in pts):
            sb = by_spin(pts)
            left.errorbar([c for c, *_ in sb], [m for _, m, *_ in sb], yerr=[2 * e for *_, e, _ in sb],
                          fmt="o-", capsize=3, color=color, label=f"{label}, coupled run (impacts)")
            print("  vy/v by rolling fraction: " + ", ".join(f"{c:+.2f}: {m:.3f} ± {e:.3f} ({n})" for c, m, e, n in sb))
            spins = sorted(r["topspin"] for r in impacts if "topspin" in r and r["speed"] > 0.5)
            print("  impactor spin (rolling fraction), impacts > 0.5 m/s, 5/25/50/75/95 %: "
                  + ", ".join(f"{spins[int(q * (len(spins) - 1))]:+.2f}" for q in (0.05, 0.25, 0.5, 0.75, 0.95)))
    if a.table:
        t = json.load(open(a.table))
        pts = [
            (rolling(s["spin"], s["radius"], s["speed"]), s["rebound"][1] / s["speed"])
            for s in t["shots"]
            if s["speed"] >= 0.5 and 10 <= s["angle_deg"] < 30 and s["rebound"]
        ]
        s = by_spin(pts)
        left.errorbar([c + 0.03 for c, *_ in s], [m for _, m, *_ in s], yerr=[2 * e for *_, e, _ in s],
                      fmt="s--", capsize=3, color="0.3", label="splash table (shots into a quiet bed)")
        print("table: vy/v by rolling fraction: " + ", ".join(f"{c:+.2f}: {m:.3f} ± {e:.3f} ({n})" for c, m, e, n in s))
    left.set_xlabel("impactor spin, fraction of rolling  −ω r / v")
    left.set_ylabel("rebound v_y / impact speed")
    left.set_title("rebound against spin (v > 0.5 m/s, 10–30°; ± 2 s.e.)", fontsize=10)
    left.legend(fontsize=8)
    left.grid(alpha=0.3)
    right.set_xlabel("apex height above the surface (cm)")
    right.set_ylabel("hops per s per m of bed above it")
    right.set_title("the high-hop tail", fontsize=10)
    right.legend(fontsize=8)
    right.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
