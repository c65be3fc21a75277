#!/usr/bin/env python3
"""`jig pair` as a user's script calls it (cli.md): a generated cut pair with the goal
removed -> proposals as JSON (parsed here) -> the best within 0.5 mm / 1 degree of the
generator's truth -> the written scene plans and checks valid; bad input is one line, exit 2.
Usage: pair_cli.py JIG WORKDIR"""
import json, math, os, subprocess, sys

jig, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)

def run(*args, expect=0):
    p = subprocess.run([jig, *args], capture_output=True, text=True)
    if p.returncode != expect:
        sys.exit(f"jig {' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    return p

gen = os.path.join(work, "gen")
run("bench", "--generate", gen, "--from", "own", "--count", "3", "--seed", "5", "--cuts", "straight,stepped",
    "--max-distractors", "2", "--overlap", "false")
manifest = json.load(open(os.path.join(gen, "manifest.json")))
for inst in manifest["instances"]:
    scene = json.load(open(os.path.join(gen, inst["file"])))
    truth = scene.pop("goal")
    nogoal = os.path.join(work, "nogoal-" + inst["file"])
    json.dump(scene, open(nogoal, "w"))
    out = os.path.join(work, "paired-" + inst["file"])
    p = run("pair", nogoal, "--json", "-o", out, "--top", "3")
    doc = json.loads(p.stdout)
    props = doc["proposals"]
    assert 1 <= len(props) <= 3, props
    for q in props:
        assert set(["a", "b", "relative", "overlap", "score"]) <= set(q), q
        assert len(q["relative"]) == 3
    best = props[0]
    assert {best["a"], best["b"]} == {truth["a"], truth["b"]}, (inst["file"], best, truth)
    rel = best["relative"] if best["a"] == truth["a"] else None
    if rel is None:  # b relative to a is the inverse of the proposal
        tx, ty, th = best["relative"]
        c, s = math.cos(th), math.sin(th)
        rel = [-(c * tx + s * ty), -(-s * tx + c * ty), -th]
    b = next(o for o in scene["objects"] if o["id"] == truth["b"])["polygon"]
    def place(T, p):
        c, s = math.cos(T[2]), math.sin(T[2])
        return (c * p[0] - s * p[1] + T[0], s * p[0] + c * p[1] + T[1])
    err = max(math.dist(place(rel, v), place(truth["relative"], v)) for v in b)
    assert err <= 0.5, (inst["file"], err)
    written = json.load(open(out))
    assert written["goal"]["a"] == best["a"] and written["goal"]["b"] == best["b"], written["goal"]
    assert written["goal"]["overlap"] is False
    plan = os.path.join(work, "plan-" + inst["file"])
    run("plan", out, "-o", plan)
    run("check", out, plan)

# Bad input: a scene with one object and no goal.
one = os.path.join(work, "one.json")
json.dump({"format": "jig-scene/1", "units": "mm", "fixed": [], "objects": [{"id": "u", "polygon": [[0, 0], [9, 0], [9, 9]]}],
           "gripper": {"max_opening": 60, "min_opening": 0, "finger_radius": 4, "friction": 0.5},
           "support_friction": 0.4, "clearance": 10}, open(one, "w"))
p = run("pair", one, "-o", os.path.join(work, "never.json"), expect=2)
lines = p.stderr.strip().splitlines()
assert len(lines) == 1 and "pairing needs at least two" in lines[0], p.stderr
assert not os.path.exists(os.path.join(work, "never.json"))
print("ok")
