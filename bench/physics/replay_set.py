#!/usr/bin/env python3
"""Physical success of jig's solved plans on a set of scenes (issue 16).

For each scene: `jig plan` (planning time from the plan's stats.time_ms), then
`jig replay --json` (the unperturbed replay: success and reason; its time) and,
with --trials N, `jig replay --json --trials N --noise --seed S` (the robust
success rate). Writes one JSON with the per-instance records, the summary
(solved, physical successes, failure reasons counted, success rate under noise,
median replay vs planning time) and the command.

    replay_set.py JIG OUT.json DIR_OR_SCENE... [--trials N] [--jobs J] [--plans DIR] [--ranker R]
                  [--physics] [--physics-trials N] [--physics-rate R] [--physics-fallback] [--seed S]
                  [--friction-margin M [--margin-fallback]] [--insert-cone M] [--first N]
                  [--replay-flags=...] [--reuse]

--replay-flags passes flags to every `jig replay` (e.g. --replay-flags="--carried
--move-checks": the verdict before 2026-12-24; the = keeps a leading -- a value); --reuse with --plans DIR
replays the plans an earlier run left there instead of planning (the same
plans under another verdict).

--insert-cone M plans with `jig plan --insert-cone M` (the insert slide
inside the support's friction cone narrowed by M).

--friction-margin M plans with `jig plan --friction-margin M` (frictions of
the gripper and support scaled by M for planning); every solved plan is also
checked by `jig check` against the real scene ("check_ok"). --first N takes
the first N scenes of each folder in name order (a seeded subset of a seeded
set). The summary also gives the first grasp tried (plans with stats.tried 1:
the ranker's first grasp) and the figures per folder.

--physics plans with `jig plan --physics` (plans that fail their replay, or
with --physics-trials N succeed in under R of N noisy replays seeded 1..N, are
rejected and the search backtracks; --physics-fallback keeps the first plan
that passed its unperturbed replay when none passes the trials); the evaluation's noisy replays use seeds
S.. (default 1001), apart from the ones the planner selected with.
"""
import argparse
import concurrent.futures as cf
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def one(jig, scene, plans, trials, seed, ranker, plan_args, replay_args, reuse):
    name = os.path.splitext(os.path.basename(scene))[0]
    plan = os.path.join(plans, name + ".plan.json")
    rec = {"instance": name, "scene": scene, "set": os.path.basename(os.path.dirname(os.path.abspath(scene)))}
    if reuse:
        # The plans of an earlier run (--plans DIR --reuse): replayed again, not planned.
        rec["reused_plan"] = True
        if not os.path.exists(plan):
            rec["solved"] = False
            rec["plan_error"] = "no plan in " + plans
            return rec
    else:
        t0 = time.monotonic()
        r = subprocess.run([jig, "plan", scene, "-o", plan, "--ranker", ranker, "--json"] + plan_args,
                           capture_output=True, text=True)
        try:
            out = json.loads(r.stdout)
            for k in ("physics_rejections", "physics_replays", "physics_fallback", "margin_fallback"):
                rec[k] = out.get(k)
        except ValueError:
            pass
        rec["plan_wall_ms"] = (time.monotonic() - t0) * 1000
    if (not reuse and r.returncode != 0) or not os.path.exists(plan):
        rec["solved"] = False
        rec["plan_error"] = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else f"exit {r.returncode}"
        return rec
    with open(plan) as f:
        p = json.load(f)
    rec["solved"] = p.get("status") == "solved"
    rec["planning_ms"] = p.get("stats", {}).get("time_ms")
    rec["tried"] = p.get("stats", {}).get("tried")
    if not rec["solved"]:
        return rec
    r = subprocess.run([jig, "check", scene, plan], capture_output=True, text=True)
    rec["check_ok"] = r.returncode == 0
    r = subprocess.run([jig, "replay", scene, plan, "--json"] + replay_args, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        rec["replay_error"] = r.stderr.strip()
        return rec
    j = json.loads(r.stdout)
    rec.update(success=j["success"], reason=j["reason"], failure=j["failure"], replay_ms=j["time_ms"])
    if trials > 0:
        r = subprocess.run([jig, "replay", scene, plan, "--json", "--trials", str(trials), "--noise", "--seed", str(seed)]
                           + replay_args, capture_output=True, text=True)
        j = json.loads(r.stdout)
        rec.update(noise_trials=j["trials"], noise_success_rate=j["success_rate"], noise_failures=j["failures"])
    return rec


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("jig")
    ap.add_argument("out")
    ap.add_argument("inputs", nargs="+")
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1001)
    ap.add_argument("--physics", action="store_true")
    ap.add_argument("--physics-trials", type=int, default=0)
    ap.add_argument("--physics-rate", type=float, default=0.9)
    ap.add_argument("--physics-fallback", action="store_true", help="jig plan --physics-fallback")
    ap.add_argument("--time-limit", type=float, default=None, help="jig plan --time-limit [s]")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--plans", default=None)
    ap.add_argument("--ranker", default="quality")
    ap.add_argument("--friction-margin", type=float, default=None, help="jig plan --friction-margin M")
    ap.add_argument("--insert-cone", type=float, default=None, help="jig plan --insert-cone M")
    ap.add_argument("--margin-fallback", action="store_true", help="jig plan --margin-fallback")
    ap.add_argument("--first", type=int, default=None, help="only the first N scenes of each folder")
    ap.add_argument("--replay-flags", default="", help="more flags for jig replay, e.g. \"--carried --move-checks\"")
    ap.add_argument("--reuse", action="store_true", help="replay the plans already in --plans DIR, do not plan")
    a = ap.parse_args()
    scenes = []
    for i in a.inputs:
        if os.path.isdir(i):
            found = sorted(s for s in glob.glob(os.path.join(i, "*.json"))
                           if os.path.basename(s) not in ("manifest.json", "expected.json"))
            scenes += found[:a.first] if a.first else found
        else:
            scenes.append(i)
    if a.reuse and not a.plans:
        ap.error("--reuse needs --plans DIR")
    plans = a.plans or tempfile.mkdtemp(prefix="replay_set_")
    os.makedirs(plans, exist_ok=True)
    plan_args = []
    if a.time_limit:
        plan_args += ["--time-limit", str(a.time_limit)]
    if a.friction_margin is not None:
        plan_args += ["--friction-margin", str(a.friction_margin)]
    if a.insert_cone is not None:
        plan_args += ["--insert-cone", str(a.insert_cone)]
    if a.margin_fallback:
        plan_args += ["--margin-fallback"]
    if a.physics:
        plan_args += ["--physics", "--physics-trials", str(a.physics_trials), "--physics-rate", str(a.physics_rate)]
        if a.physics_fallback:
            plan_args += ["--physics-fallback"]
    records = []
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = [ex.submit(one, a.jig, s, plans, a.trials, a.seed, a.ranker, plan_args, a.replay_flags.split(), a.reuse)
                for s in scenes]
        for k, f in enumerate(cf.as_completed(futs)):
            records.append(f.result())
            if (k + 1) % 10 == 0 or k + 1 == len(scenes):
                print(f"{k + 1}/{len(scenes)}", file=sys.stderr, flush=True)
    records.sort(key=lambda r: (r["set"], r["instance"]))
    summary = summarise(records, a)
    summary["per_set"] = {k: summarise([r for r in records if r["set"] == k], a)
                          for k in sorted({r["set"] for r in records})}
    out = {"command": " ".join([os.path.basename(sys.argv[0])] + sys.argv[1:]), "summary": summary, "records": records}
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(out, f, indent=1)
    os.replace(tmp, a.out)
    print(json.dumps(summary, indent=1))


def summarise(records, a):
    solved = [r for r in records if r.get("solved") and "success" in r]
    ok = [r for r in solved if r["success"]]
    reasons = {}
    for r in solved:
        if not r["success"]:
            reasons[r["failure"]] = reasons.get(r["failure"], 0) + 1
    noise = [r for r in solved if "noise_success_rate" in r]
    noise_fail = {}
    for r in noise:
        for k, n in r["noise_failures"].items():
            noise_fail[k] = noise_fail.get(k, 0) + n
    summary = {
        "instances": len(records),
        "solved": len(solved),
        "physical_success": len(ok),
        "physical_success_rate": len(ok) / len(solved) if solved else None,
        "failures": reasons,
        "noise_trials_per_plan": a.trials,
        "noise_success_rate": statistics.mean(r["noise_success_rate"] for r in noise) if noise else None,
        "noise_plans_all_trials_succeed": sum(1 for r in noise if r["noise_success_rate"] == 1.0),
        "noise_failures": noise_fail,
        "median_replay_ms": statistics.median(r["replay_ms"] for r in solved) if solved else None,
        "median_planning_ms": statistics.median(r["planning_ms"] for r in solved) if solved else None,
        "physics_rejections": sum(r.get("physics_rejections") or 0 for r in records) if a.physics else None,
        "physics_replays": sum(r.get("physics_replays") or 0 for r in records) if a.physics else None,
        "physics_fallbacks": sum(1 for r in solved if r.get("physics_fallback")) if a.physics else None,
        "margin_fallbacks": sum(1 for r in solved if r.get("margin_fallback")) if a.margin_fallback else None,
        "check_failed": sum(1 for r in solved if not r.get("check_ok", True)),
        "noise_plans_at_least_95": sum(1 for r in noise if r["noise_success_rate"] >= 0.95),
    }
    first = [r for r in solved if r.get("tried") == 1]
    first_noise = [r for r in first if "noise_success_rate" in r]
    summary["first_grasp"] = {
        "plans": len(first),
        "physical_success": sum(1 for r in first if r["success"]),
        "physical_success_rate": sum(1 for r in first if r["success"]) / len(first) if first else None,
        "noise_success_rate": statistics.mean(r["noise_success_rate"] for r in first_noise) if first_noise else None,
    }
    return summary


if __name__ == "__main__":
    main()
