#!/usr/bin/env python3
"""Plan time against outline size from `jig bench --json` files, one per size.

    bench/scaling/exponent.py OUT.json R64.json R128.json ... [--made-by TEXT] [--date TEXT]

Each input is `jig bench DIR --json` of one resampled set (`jig bench --generate
DIR --resample N`). Per size: median vertices, solved count, median solved
time_ms, median candidates, and the instances not solved with their times.
The exponent is the least-squares slope of log(median solved time) on
log(median vertices); local slopes are between neighbouring sizes. Infeasible
and timed-out instances are compared with the solved ones of the same size
(median and max time_ms)."""
import json, math, statistics as st, sys, argparse

ap = argparse.ArgumentParser()
ap.add_argument("out")
ap.add_argument("inputs", nargs="+")
ap.add_argument("--made-by", default="")
ap.add_argument("--date", default="")
a = ap.parse_args()
sizes, xs, ys = [], [], []
for path in a.inputs:
    inst = json.load(open(path))["instances"]
    solved = [i for i in inst if i["status"] == "solved"]
    other = [i for i in inst if i["status"] != "solved"]
    row = {
        "input": path,
        "instances": len(inst),
        "median_vertices": st.median(i["vertices"] for i in inst),
        "solved": len(solved),
        "median_solved_ms": round(st.median(i["time_ms"] for i in solved), 2) if solved else None,
        "max_solved_ms": round(max(i["time_ms"] for i in solved), 2) if solved else None,
        "median_candidates": st.median(i["candidates"] for i in solved) if solved else None,
        "not_solved": [{"file": i["file"], "status": i["status"], "reason": i["reason"], "time_ms": round(i["time_ms"], 2)}
                       for i in other],
    }
    sizes.append(row)
    if solved:
        xs.append(math.log(row["median_vertices"]))
        ys.append(math.log(row["median_solved_ms"]))
n = len(xs)
mx, my = sum(xs) / n, sum(ys) / n
slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
local = [round((ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]), 3) for k in range(n - 1)]
unsolved = [(r["median_solved_ms"], u["time_ms"]) for r in sizes for u in r["not_solved"]]
out = {
    "made_by": a.made_by, "date": a.date, "sizes": sizes,
    "exponent": round(slope, 3), "local_slopes": local, "top_local_slope": local[-1] if local else None,
    "not_solved_slower_than_median_solved": sum(1 for m, t in unsolved if m is not None and t > m),
    "not_solved": len(unsolved),
}
tmp = a.out + ".tmp"
with open(tmp, "w") as f:
    f.write(json.dumps(out, indent=1) + "\n")
import os
os.replace(tmp, a.out)
print(f"exponent {out['exponent']}, local slopes {local}; not solved {len(unsolved)}, "
      f"slower than their size's median solved: {out['not_solved_slower_than_median_solved']}")
