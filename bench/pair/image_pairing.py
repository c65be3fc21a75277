#!/usr/bin/env python3
"""Pairing on outlines traced in camera images, not on the exact polygons.

Generated cut pairs (`jig bench --generate`, true T_rel known) are rendered as the
demo's camera sees them (`jig_vision_datasets --scene F demo`: perspective, lighting,
blur, noise, JPEG), traced back (`jig bg learn`, `jig calib fit`, `jig scene --goal`,
which also names the bodies a, b as generated), and paired by `jig pair` in its
traced-outline setting (--tolerance 0.5 --merge 0.25 --joint-reach 1.5, what
`jig scene --auto-pair` uses). Per instance: whether the top proposal names the true
pair and the largest displacement of b's traced vertices between the proposed and
the true T_rel.

  bench/pair/image_pairing.py BUILD_DIR OUT_DIR [--count N] [--seed S]

writes OUT_DIR/image_pairing.json and prints a summary. Progress on stderr.
"""
import argparse, json, math, os, subprocess, sys, time

ap = argparse.ArgumentParser()
ap.add_argument("build")
ap.add_argument("out")
ap.add_argument("--count", type=int, default=20, help="instances per outline source")
ap.add_argument("--seed", type=int, default=3)
args = ap.parse_args()
jig = os.path.join(args.build, "app", "jig")
render = os.path.join(args.build, "vision", "jig_vision_datasets")
work = os.path.join(args.out, "work")
os.makedirs(work, exist_ok=True)

def run(cmd, check=True):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()[-300:]}")
    return p

def place(T, p):
    c, s = math.cos(T[2]), math.sin(T[2])
    return (c * p[0] - s * p[1] + T[0], s * p[0] + c * p[1] + T[1])

def inverse(T):
    c, s = math.cos(T[2]), math.sin(T[2])
    return [-(c * T[0] + s * T[1]), -(-s * T[0] + c * T[1]), -T[2]]

def compact(scene):
    """Objects side by side in a row above a 10 mm wall, each moved by a translation (the
    demo camera sees about 280 x 170 mm); the goal's T_rel follows: Tr(ta) o T_rel o Tr(-tb)."""
    shifts, x = {}, 0.0
    for o in scene["objects"]:
        n = len(o["polygon"])
        cx = sum(p[0] for p in o["polygon"]) / n
        cy = sum(p[1] for p in o["polygon"]) / n
        r = max(math.dist((cx, cy), p) for p in o["polygon"])
        x += r
        t = (x - cx, 25 + r - cy)
        o["polygon"] = [[p[0] + t[0], p[1] + t[1]] for p in o["polygon"]]
        shifts[o["id"]] = t
        x += r + 8
    scene["fixed"] = [{"id": scene["support"], "polygon": [[-10, 0], [x, 0], [x, 10], [-10, 10]]}]
    g = scene["goal"]
    ta, tb = shifts[g["a"]], shifts[g["b"]]
    R = g["relative"]
    c, s = math.cos(R[2]), math.sin(R[2])
    g["relative"] = [R[0] + ta[0] - (c * tb[0] - s * tb[1]), R[1] + ta[1] - (s * tb[0] + c * tb[1]), R[2]]
    scene.pop("workspace", None)

records = []
t0 = time.time()
for source in ("esicup", "mpeg7"):
    gen = os.path.join(work, "gen-" + source)
    run([jig, "bench", "--generate", gen, "--from", source, "--count", str(args.count), "--seed", str(args.seed),
         "--cuts", "straight,stepped,peg", "--max-distractors", "1", "--overlap", "false", "--supports", "wall"])
    for inst in json.load(open(os.path.join(gen, "manifest.json")))["instances"]:
        name = source + "-" + inst["file"][:-5]
        rec = {"name": name, "cut": inst["cut"], "source": source}
        truth_scene = json.load(open(os.path.join(gen, inst["file"])))
        compact(truth_scene)  # all in the camera's view
        truth = truth_scene["goal"]["relative"]
        d = os.path.join(work, name)
        os.makedirs(d, exist_ok=True)
        laid = os.path.join(d, "laid_out.json")
        json.dump(truth_scene, open(laid, "w"))
        try:
            run([render, "--scene", laid, "demo", "--out", d])
            dd = os.path.join(d, "demo")
            run([jig, "bg", "learn", os.path.join(dd, "background1.jpg"), os.path.join(dd, "background2.jpg"), "-o", os.path.join(d, "bg.yml")])
            run([jig, "calib", "fit", os.path.join(dd, "points.json"), "-o", os.path.join(d, "calib.json")])
            sc = os.path.join(d, "scene.json")
            p = run([jig, "scene", os.path.join(dd, "image.jpg"), "--background", os.path.join(d, "bg.yml"), "--calib",
                     os.path.join(d, "calib.json"), "--goal", os.path.join(dd, "goal.json"), "-o", sc], check=False)
            if p.returncode != 0:
                rec["skipped"] = "not all bodies in view: " + p.stderr.strip().splitlines()[-1][:160]
                records.append(rec)
                continue
            p = run([jig, "pair", sc, "--tolerance", "0.5", "--merge", "0.25", "--joint-reach", "1.5", "--json", "--top", "3"], check=False)
            props = json.loads(p.stdout)["proposals"] if p.returncode == 0 else []
            scene = json.load(open(sc))
            b_poly = next(o for o in scene["objects"] if o["id"] == "b")["polygon"]
            rec["proposals"] = len(props)
            rec["top1_pair"] = bool(props) and {props[0]["a"], props[0]["b"]} == {"a", "b"}
            if rec["top1_pair"]:
                rel = props[0]["relative"] if props[0]["a"] == "a" else inverse(props[0]["relative"])
                rec["top1_error_mm"] = max(math.dist(place(rel, v), place(truth, v)) for v in b_poly)
                rec["top1_kind"] = props[0].get("kind")
            rec["top3_pair"] = any({q["a"], q["b"]} == {"a", "b"} for q in props)
        except RuntimeError as e:
            rec["skipped"] = str(e)[:200]
        records.append(rec)
        done = [r for r in records if "skipped" not in r]
        ok = sum(1 for r in done if r.get("top1_pair"))
        print(f"\r{len(records):3d} instances ({len(done)} in view): top-1 pair {ok}/{len(done)} ({time.time() - t0:.0f} s)",
              end="", file=sys.stderr)
print(file=sys.stderr)

done = [r for r in records if "skipped" not in r]
errs = sorted(r["top1_error_mm"] for r in done if "top1_error_mm" in r)
def pct(k):
    return 100.0 * sum(1 for r in done if r.get(k)) / max(1, len(done))
summary = {
    "instances": len(records), "in_view": len(done),
    "top1_pair_percent": pct("top1_pair"), "top3_pair_percent": pct("top3_pair"),
    "top1_error_mm_median": errs[len(errs) // 2] if errs else None,
    "top1_error_mm_90th": errs[int(len(errs) * 0.9)] if errs else None,
    "top1_within_0.5mm_percent": 100.0 * sum(1 for e in errs if e <= 0.5) / max(1, len(done)),
    "top1_within_1mm_percent": 100.0 * sum(1 for e in errs if e <= 1.0) / max(1, len(done)),
}
doc = {"format": "jig-image-pairing/1",
       "command": f"bench/pair/image_pairing.py BUILD {args.out} --count {args.count} --seed {args.seed}",
       "summary": summary, "instances": records}
tmp = os.path.join(args.out, "image_pairing.json.tmp")
json.dump(doc, open(tmp, "w"), indent=1)
os.replace(tmp, os.path.join(args.out, "image_pairing.json"))
print(json.dumps(summary, indent=1))
