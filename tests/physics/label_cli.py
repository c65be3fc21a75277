#!/usr/bin/env python3
"""`jig label --physics` and `jig plan --friction-margin` as a user's script
calls them (issue 16). Labels: the same draws whatever the threshold, so a
stricter --physics-rate only turns good labels bad (good(1) <= good(0.5) <=
good(0), row by row); the counts add up (labels = drawn - no plan, replays =
labels * (1 + trials)); --jobs 2 writes the same file as --jobs 1; the file
trains (`jig train`). Friction margin: the plan made with --friction-margin M
passes `jig check` on the real scene and on the scene with the gripper's and
support's frictions scaled by M (the oracle: it is closed at the lower
frictions). Usage: label_cli.py JIG REGRESSION_DIR WORKDIR"""
import json
import os
import subprocess
import sys

jig, regression, work = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(work, exist_ok=True)
failures = []


def run(*args):
    return subprocess.run([jig, *args], capture_output=True, text=True, timeout=280)


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


scenes = [os.path.join(regression, f) for f in
          ("0000-star0-straight-post.json", "0015-star7-stepped-post.json", "0007-sheath-straight-post.json")]
trials = 3


def label(rate, jobs, name):
    out = os.path.join(work, name)
    r = run("label", "--physics", *scenes, "--per-scene", "4", "--physics-trials", str(trials), "--physics-rate",
            str(rate), "--jobs", str(jobs), "--seed", "3", "--json", "-o", out)
    check(r.returncode == 0, f"label --physics rate {rate}: exit {r.returncode}: {r.stderr}")
    j = json.loads(r.stdout) if r.returncode == 0 else {}
    with open(out) as f:
        rows = f.read().splitlines()
    return j, rows


j0, rows0 = label(0, 1, "r0.csv")
j5, rows5 = label(0.5, 2, "r5.csv")
j1, rows1 = label(1, 1, "r1.csv")
for j in (j0, j5, j1):
    check(j.get("labels") == j.get("good", -1) + j.get("bad", -1), f"good + bad != labels: {j}")
    check(j.get("labels") == j.get("tried", -1) - j.get("no_plan", -1), f"labels != drawn - no plan: {j}")
    check(j.get("replays") == j.get("labels", -1) * (1 + trials), f"replays != labels * (1 + trials): {j}")
    check(j.get("tried") == 12, f"4 grasps drawn per scene: {j}")
check(j0.get("labels", 0) >= 8, f"most drawn grasps have a plan: {j0}")
check(rows0[0] == "p1x,p1y,n1x,n1y,p2x,p2y,n2x,n2y,p3x,p3y,n3x,n3y,label", f"header {rows0[0]!r}")
check(len(rows0) == len(rows5) == len(rows1), "the same grasps whatever the threshold")
for a, b, c in zip(rows0[1:], rows5[1:], rows1[1:]):
    fa, fb, fc = a.rsplit(",", 1), b.rsplit(",", 1), c.rsplit(",", 1)
    check(fa[0] == fb[0] == fc[0], f"features differ across thresholds: {a} / {b} / {c}")
    la, lb, lc = int(fa[1]), int(fb[1]), int(fc[1])
    check(lc <= lb <= la, f"a stricter rate made a label good: {la} {lb} {lc}")
check(j0.get("good", 0) >= j1.get("good", 0), f"good counts {j0} {j1}")
# 0015's plain plan slips in the fingers: not every grasp is good even at rate 0.
check(j0.get("bad", 0) >= 1 or j1.get("bad", 0) >= 1, f"no bad label at all: {j0} {j1}")

# --jobs 2 gives the same file as --jobs 1.
j5b, rows5b = label(0.5, 1, "r5b.csv")
check(rows5 == rows5b, "--jobs 2 and --jobs 1 differ")

# The physics labels train (both classes present at rate 0.5 or, else, at 1).
# Twelve labels are too few for the folds' inner grid search: the rows are written three times.
src = rows5 if 0 < j5.get("good", 0) < j5.get("labels", 0) else rows1
with open(os.path.join(work, "train.csv"), "w") as f:
    f.write("\n".join(src[:1] + src[1:] * 3) + "\n")
r = run("train", os.path.join(work, "train.csv"), "-o", os.path.join(work, "m.model"), "--folds", "2", "--json")
check(r.returncode == 0 and '"folds":2' in r.stdout, f"train on physics labels: exit {r.returncode}: {r.stderr}")

# Bad input is one line, exit 2.
r = run("label", "--physics", scenes[0], "--physics-rate", "1.5", "-o", os.path.join(work, "x.csv"))
check(r.returncode == 2 and "--physics-rate" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
      f"bad --physics-rate: {r.returncode} {r.stderr!r}")
check(not os.path.exists(os.path.join(work, "x.csv")), "a failed label run left its output")

# --friction-margin: valid on the real scene and on the scene at the lower frictions.
m = 0.6
for s in scenes:
    plan = os.path.join(work, "fm_" + os.path.basename(s))
    r = run("plan", s, "-o", plan, "--friction-margin", str(m), "--json")
    check(r.returncode == 0, f"plan --friction-margin {m} {s}: exit {r.returncode}: {r.stderr}")
    if r.returncode != 0:
        continue
    r = run("check", s, plan)
    check(r.returncode == 0, f"margin plan fails jig check on the real scene {s}: {r.stdout} {r.stderr}")
    with open(s) as f:
        sc = json.load(f)
    sc["gripper"]["friction"] *= m
    sc["support_friction"] = sc.get("support_friction", 0.4) * m
    low = os.path.join(work, "low_" + os.path.basename(s))
    with open(low, "w") as f:
        json.dump(sc, f)
    r = run("check", low, plan)
    check(r.returncode == 0, f"margin plan is not closed at the scaled frictions {s}: {r.stdout} {r.stderr}")
# The margin bites: some default plan of these scenes is not valid at the scaled frictions.
bites = 0
for s in scenes:
    plan = os.path.join(work, "plain_" + os.path.basename(s))
    run("plan", s, "-o", plan)
    bites += run("check", os.path.join(work, "low_" + os.path.basename(s)), plan).returncode != 0
check(bites >= 1, "every default plan is already closed at the scaled frictions: the test shows nothing")

print("label_cli:", "FAILED" if failures else "ok", len(failures))
sys.exit(1 if failures else 0)
