#!/usr/bin/env python3
"""`jig replay` as a user's script calls it: plan a regression instance, replay the
plan (--json, --png), replay a plan corrupted to slide past contact (exit 1, the
failure named), bad input (exit 2, one line); `jig plan --physics` rejecting
plans that fail their replay; `jig bench --physics`. Usage: replay_cli.py JIG REGRESSION_DIR WORKDIR"""
import json
import os
import subprocess
import sys

jig, regression, work = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(work, exist_ok=True)
failures = []


def run(*args):
    return subprocess.run([jig, *args], capture_output=True, text=True, timeout=240)


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


scene = os.path.join(regression, "0000-star0-straight-post.json")
plan = os.path.join(work, "plan.json")
r = run("plan", scene, "-o", plan)
check(r.returncode == 0, f"jig plan exit {r.returncode}: {r.stderr}")

png = os.path.join(work, "replay.png")
r = run("replay", scene, plan, "--json", "--png", png)
check(r.returncode in (0, 1), f"jig replay exit {r.returncode}: {r.stderr}")
out = json.loads(r.stdout)
for k in ("success", "reason", "trials", "success_rate"):
    check(k in out, f"--json lacks {k}: {r.stdout}")
check(out["trials"] == 1, f"trials {out['trials']}")
check((r.returncode == 0) == out["success"], f"exit {r.returncode} vs success {out['success']}")
check(out["success_rate"] == (1.0 if out["success"] else 0.0), f"success_rate {out['success_rate']}")
with open(png, "rb") as f:
    check(f.read(8) == b"\x89PNG\r\n\x1a\n", "--png is not a PNG")

# Noisy trials: a rate in [0, 1], the same for the same seed.
r1 = run("replay", scene, plan, "--json", "--trials", "3", "--noise", "--seed", "4")
r2 = run("replay", scene, plan, "--json", "--trials", "3", "--noise", "--seed", "4")
j1, j2 = json.loads(r1.stdout), json.loads(r2.stdout)
check(j1["trials"] == 3 and 0.0 <= j1["success_rate"] <= 1.0, f"trials json {j1}")
check(j1 == {**j2, "time_ms": j1["time_ms"]}, f"same seed, different result: {j1} vs {j2}")

# The verdict's references and move checks: a list of events in --json; a
# verdict under --strict, --carried or --move-checks is never kinder than the
# default's on the same trials (the default accepts either reference and
# counts move events only when the end state fails); --strict with --carried
# is refused in one line.
check(isinstance(j1.get("events"), list), f"--json lacks events: {j1}")
base = j1["trial_reasons"]
for flags in (["--strict"], ["--carried"], ["--move-checks"], ["--carried", "--move-checks"]):
    r = run("replay", scene, plan, "--json", "--trials", "3", "--noise", "--seed", "4", *flags)
    check(r.returncode in (0, 1), f"replay {flags}: exit {r.returncode}: {r.stderr}")
    reasons = json.loads(r.stdout)["trial_reasons"]
    check(all(b == "assembled" or x != "assembled" for b, x in zip(base, reasons)),
          f"{flags} accepts a trial the default fails: {base} vs {reasons}")
r = run("replay", scene, plan, "--strict", "--carried")
check(r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "--carried" in r.stderr,
      f"--strict --carried: exit {r.returncode}: {r.stderr}")

# Corrupted: the support move slides 8 mm further, past its contact.
with open(plan) as f:
    p = json.load(f)
m = p["moves"][0]
d = m["direction"]
m["to"][0] += 8 * d[0]
m["to"][1] += 8 * d[1]
m["distance"] += 8
bad = os.path.join(work, "corrupt.json")
with open(bad, "w") as f:
    json.dump(p, f)
r = run("replay", scene, bad, "--json")
check(r.returncode == 1, f"corrupted plan: exit {r.returncode}: {r.stderr}")
out = json.loads(r.stdout) if r.stdout else {}
check(not out.get("success", True), f"corrupted plan replayed as success: {out}")
check("jammed" in out.get("reason", "") or "slipped" in out.get("reason", ""), f"corrupted plan reason: {out}")

# Bad input: exit 2 with one line naming the file or field.
r = run("replay", scene, os.path.join(work, "missing.json"))
check(r.returncode == 2, f"missing plan: exit {r.returncode}")
check("missing.json" in r.stderr and len(r.stderr.strip().splitlines()) == 1, f"missing plan stderr: {r.stderr!r}")
with open(scene) as f:
    s = json.load(f)
s["physics"] = {"grip_force": -1}
bad_scene = os.path.join(work, "bad_scene.json")
with open(bad_scene, "w") as f:
    json.dump(s, f)
r = run("replay", bad_scene, plan)
check(r.returncode == 2 and "physics.grip_force" in r.stderr, f"bad physics: exit {r.returncode}: {r.stderr!r}")

# jig plan --physics: the plain plan of 0015 fails its replay (held object slips);
# --physics rejects such plans, counts them, and the plan it keeps replays assembled.
scene15 = os.path.join(regression, "0015-star7-stepped-post.json")
plain, phys = os.path.join(work, "plain15.json"), os.path.join(work, "phys15.json")
r = run("plan", scene15, "-o", plain, "--json")
check(r.returncode == 0 and "physics_rejections" not in json.loads(r.stdout), f"plain plan: {r.stdout} {r.stderr}")
r = run("replay", scene15, plain)
check(r.returncode == 1, f"plain plan of 0015 replays with exit {r.returncode} (the case --physics is for)")
r = run("plan", scene15, "-o", phys, "--json", "--physics")
out = json.loads(r.stdout) if r.returncode == 0 else {}
check(out.get("status") == "solved" and out.get("physics_rejections", 0) >= 1, f"plan --physics: {r.stdout} {r.stderr}")
check("plans rejected" in r.stderr, f"plan --physics stderr: {r.stderr!r}")
# Without noisy trials, one replay per plan the checker accepted: the rejected ones and the kept one.
check(out.get("physics_replays") == out.get("physics_rejections", -9) + 1, f"plan --physics replays: {r.stdout}")
# With --physics-trials N the noisy trials of a plan stop once its verdict is known
# (rate 1: at its first failure), so a run needs at most 1 + N replays per plan, and
# the kept plan replays assembled in all N (jig replay, the same seeds 1..N).
r = run("plan", scene15, "-o", phys, "--json", "--physics", "--physics-trials", "4", "--physics-rate", "1")
out = json.loads(r.stdout) if r.returncode == 0 else {}
rej = out.get("physics_rejections", -9)
check(out.get("status") == "solved" and rej + 5 <= out.get("physics_replays", -1) <= 5 * (rej + 1),
      f"plan --physics-trials 4: {r.stdout} {r.stderr}")
r = run("replay", scene15, phys, "--json", "--trials", "4", "--noise", "--seed", "1")
check(r.returncode == 0 and json.loads(r.stdout)["success_rate"] == 1.0, f"kept plan under its own noise: {r.stdout}")
r = run("replay", scene15, phys)
check(r.returncode == 0, f"plan --physics replays with exit {r.returncode}: {r.stderr}")
# --physics-fallback: 0001's first grasp per role (--max-grasps 1) gives no plan that passes
# 10 noisy replays; without the fallback the plan is infeasible, with it the command keeps
# the first plan that passed its unperturbed replay: the plan of plain --physics.
scene01 = os.path.join(regression, "0001-star9-peg-post.json")
fb, ph1 = os.path.join(work, "fb01.json"), os.path.join(work, "ph01.json")
strict = ["--physics", "--physics-trials", "10", "--physics-rate", "1", "--max-grasps", "1"]
r = run("plan", scene01, "-o", fb, "--json", *strict)
check(r.returncode == 1 and json.loads(r.stdout)["status"] == "infeasible", f"0001 strict trials: {r.stdout} {r.stderr}")
r = run("plan", scene01, "-o", fb, "--json", *strict, "--physics-fallback")
out = json.loads(r.stdout) if r.returncode == 0 else {}
check(out.get("status") == "solved" and out.get("physics_fallback") is True, f"0001 fallback: {r.stdout} {r.stderr}")
r = run("plan", scene01, "-o", ph1, "--physics", "--max-grasps", "1")
with open(fb) as f1, open(ph1) as f2:
    check(json.load(f1)["moves"] == json.load(f2)["moves"], "the fallback is the plain --physics plan")
r = run("check", scene01, fb)
check(r.returncode == 0, f"the fallback plan passes jig check: {r.stderr}")
r = run("plan", scene15, "-o", phys, "--physics", "--physics-rate", "2")
check(r.returncode == 2 and "--physics-rate" in r.stderr, f"bad --physics-rate: exit {r.returncode}: {r.stderr!r}")

# --margin-fallback: regression 0006 has no closed grasp at 0.7 times its frictions
# (infeasible in milliseconds); with the fallback the command plans with the
# scene's own frictions, says so in --json, and the plan passes jig check.
scene06 = os.path.join(regression, "0006-star4-stepped-corner.json")
mf = os.path.join(work, "margin_fallback.json")
r = run("plan", scene06, "-o", mf, "--json", "--friction-margin", "0.7")
check(r.returncode == 1 and json.loads(r.stdout).get("reason") == "no closed grasp", f"0006 margin: {r.stdout} {r.stderr}")
r = run("plan", scene06, "-o", mf, "--json", "--friction-margin", "0.7", "--margin-fallback")
j = json.loads(r.stdout) if r.stdout.strip() else {}
check(r.returncode == 0 and j.get("status") == "solved" and j.get("margin_fallback") is True,
      f"0006 --margin-fallback: exit {r.returncode}: {r.stdout} {r.stderr}")
check(run("check", scene06, mf).returncode == 0, "0006 --margin-fallback plan fails jig check")
r = run("plan", scene15, "-o", mf, "--json", "--friction-margin", "0.7", "--margin-fallback")
j = json.loads(r.stdout) if r.stdout.strip() else {}
check(r.returncode == 0 and j.get("margin_fallback") is False, f"0015 solved with the margin: {r.stdout}")
r = run("plan", scene06, "-o", mf, "--margin-fallback")
check(r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "--friction-margin" in r.stderr,
      f"--margin-fallback without a margin: exit {r.returncode}: {r.stderr!r}")

# jig bench --physics: the physical success beside solved/invalid, in the table and the JSON,
# agreeing with jig replay on the same plan.
bj = os.path.join(work, "bench.json")
r = run("bench", scene15, "--physics", "--json", bj, "--plans", os.path.join(work, "bench_plans"))
check(r.returncode == 0, f"bench --physics exit {r.returncode}: {r.stderr}")
check("physics" in r.stderr and "assembled" in r.stderr, f"bench --physics table: {r.stderr!r}")
with open(bj) as f:
    b = json.load(f)
ph = b["summary"]["physics"]
check(ph["replayed"] == 1 and ph["assembled"] == 0 and ph["success_rate"] == 0.0, f"bench physics summary {ph}")
check(b["instances"][0]["physics_failure"] == "slipped_in_fingers", f"bench physics record {b['instances'][0]}")

sys.exit(1 if failures else 0)
