#!/usr/bin/env python3
"""A subset of a replay_set.py result: the records of the first N scenes (name
order) of each named set, summarised as replay_set.py does. The plans and
replays are deterministic (seeded noise), so this equals a replay_set.py run
with --first N on those folders; it saves re-running the quality ranker.

    subset.py IN.json N SET[,SET...] OUT.json
"""
import importlib.util
import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("replay_set", os.path.join(here, "replay_set.py"))
rs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(rs)

src, n, sets, out = sys.argv[1], int(sys.argv[2]), sys.argv[3].split(","), sys.argv[4]
d = json.load(open(src))


class Args:
    # The source run's options, as its summary shows them.
    physics = d["summary"].get("physics_rejections") is not None
    margin_fallback = d["summary"].get("margin_fallbacks") is not None
    trials = d["summary"]["noise_trials_per_plan"]


records = []
for s in sets:
    records += sorted((r for r in d["records"] if r["set"] == s), key=lambda r: r["instance"])[:n]
summary = rs.summarise(records, Args)
summary["per_set"] = {s: rs.summarise([r for r in records if r["set"] == s], Args) for s in sets}
with open(out, "w") as f:
    json.dump({"command": " ".join(["subset.py"] + sys.argv[1:]) + f" (of: {d['command']})", "summary": summary,
               "records": records}, f, indent=1)
