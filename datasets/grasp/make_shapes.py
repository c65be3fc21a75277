#!/usr/bin/env python3
"""Makes the project's own grasp shapes and scenes (datasets/grasp): a pen and
its cap, a screwdriver and a tip sheath (like the source paper's objects), and
two bad scenes for the CLI tests. Run from this folder: python3 make_shapes.py"""
import json, math


def arc(cx, cy, r, a0, a1, n):
    return [[round(cx + r * math.cos(a0 + (a1 - a0) * k / n), 4), round(cy + r * math.sin(a0 + (a1 - a0) * k / n), 4)]
            for k in range(n + 1)]


# Pen (local frame): rounded back end at x=0, body to x=120 (width 10), cone tip to x=135.
pen = arc(5, 0, 5, math.pi / 2, 3 * math.pi / 2, 6)
pen += [[120, -5], [133, -1.5], [135, -0.8], [135, 0.8], [133, 1.5], [120, 5]]
# Cap (local frame): open end at x=0, closed rounded end near x=50, clip on top.
cap = [[0, -6.5], [44, -6.5]] + arc(44, 0, 6.5, -math.pi / 2, math.pi / 2, 6)[1:-1] + \
      [[44, 6.5], [40, 6.5], [40, 9], [8, 9], [6, 6.5], [0, 6.5]]
# Screwdriver (local): handle 0..90 width 26 with grip ridges, ferrule, shaft 6 wide to 190, flat tip.
sd = [[0, -11], [4, -13]]
for k in range(6):
    x = 10 + 13 * k
    sd += [[x, -13], [x + 4, -11.5], [x + 9, -13]]
sd += [[90, -13], [96, -7], [100, -3], [186, -3], [190, -1.2], [190, 1.2], [186, 3], [100, 3], [96, 7], [90, 13]]
for k in reversed(range(6)):
    x = 10 + 13 * k
    sd += [[x + 9, 13], [x + 4, 11.5], [x, 13]]
sd += [[4, 13], [0, 11]]
# Sheath for the screwdriver tip (local): open end at x=0.
sheath = [[0, -5], [36, -5], [40, -3], [40, 3], [36, 5], [0, 5]]


def place(poly, dx, dy):
    return [[round(x + dx, 4), round(y + dy, 4)] for x, y in poly]


json.dump({"format": "jig-grasp-shapes/1", "units": "mm",
           "note": "Shapes made by this project (datasets/grasp/make_shapes.py), local frames.",
           "shapes": {"pen": pen, "cap": cap, "screwdriver": sd, "sheath": sheath}},
          open("shapes.json", "w"), indent=1)

wall = {"id": "wall", "polygon": [[-50, 0], [350, 0], [350, 15], [-50, 15]]}
grip = {"max_opening": 40, "min_opening": 0, "finger_radius": 4, "friction": 0.5}
# cap (a) at (100,100); pen (b) at (0,200); assembled: pen tip 45 mm into the cap,
# pen local -> cap local is a translation by (-90, 0).
pen_cap = {"format": "jig-scene/1", "units": "mm", "fixed": [wall],
           "objects": [{"id": "cap", "polygon": place(cap, 100, 100)}, {"id": "pen", "polygon": place(pen, 0, 200)}],
           "goal": {"a": "cap", "b": "pen", "relative": [100 - 90 - 0, 100 - 200, 0], "overlap": True},
           "support": "wall", "gripper": grip, "support_friction": 0.4, "clearance": 10}
json.dump(pen_cap, open("pen_cap.json", "w"), indent=1)
# screwdriver (b) at (0, 300); sheath (a) at (150, 80); shaft tip 30 mm into the sheath.
sd_scene = {"format": "jig-scene/1", "units": "mm", "fixed": [wall],
            "objects": [{"id": "sheath", "polygon": place(sheath, 150, 80)},
                        {"id": "screwdriver", "polygon": place(sd, 0, 300)}],
            "goal": {"a": "sheath", "b": "screwdriver", "relative": [150 + 30 - 190, 80 - 300, 0], "overlap": True},
            "support": "wall", "gripper": dict(grip), "support_friction": 0.4, "clearance": 10}
json.dump(sd_scene, open("screwdriver_sheath.json", "w"), indent=1)
# Bad scenes for the CLI: overlap not allowed, and an unknown id.
bad = dict(pen_cap)
bad["goal"] = dict(pen_cap["goal"], overlap=False)
json.dump(bad, open("bad_overlap.json", "w"), indent=1)
bad2 = dict(pen_cap)
bad2["goal"] = dict(pen_cap["goal"], b="pencil")
json.dump(bad2, open("bad_unknown_id.json", "w"), indent=1)
