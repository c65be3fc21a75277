#!/usr/bin/python3
"""The jig_ros node's end-to-end check (run by scripts/ros-test, against a real roscore).

Calls the ~plan service on a scene, checks the plan with `jig check` (another
process, the independent checker) and against `jig plan` (the same planner),
checks the markers against the scene file (read here as plain JSON, mm -> m),
the trajectory against the arm file (forward kinematics written out here, not
the node's inverse), then publishes the demo camera image and checks the scene
the node publishes against the rendered truth. Bad requests must come back as
an error with one line and leave the node serving. Exit 0 when all hold, 1
with every failure listed otherwise.

Needs Debian's python3-rospy and the message packages, and the jig_ros/Plan
module genpy made at build time (build/<preset>/ros/gen/python on PYTHONPATH).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import threading
import time

import rospy
from sensor_msgs.msg import Image
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory
from visualization_msgs.msg import Marker, MarkerArray

from jig_ros.srv import Plan, PlanRequest

TIMEOUT = 90.0  # [s] for every wait: generous, a loaded CI machine is slow
failures = []
node_pid = None  # the node's process: every wait gives up at once when it is gone


def node_alive():
    if node_pid is None:
        return True
    try:
        os.kill(node_pid, 0)
        return True
    except OSError:
        return False


def check(cond, what):
    if cond:
        print(f"ok    {what}", flush=True)
    else:
        print(f"FAIL  {what}", flush=True)
        failures.append(what)
    return cond


class Topic:
    """Every message of one topic, kept; wait() for one that satisfies a test."""

    def __init__(self, name, cls):
        self.msgs = []
        self.cv = threading.Condition()
        self.sub = rospy.Subscriber(name, cls, self._cb, queue_size=50)
        self.name = name

    def _cb(self, msg):
        with self.cv:
            self.msgs.append(msg)
            self.cv.notify_all()

    def count(self):
        with self.cv:
            return len(self.msgs)

    def wait(self, pred, what, since=0):
        """The first message from index `since` on that satisfies pred; exits after TIMEOUT."""
        end = time.monotonic() + TIMEOUT
        with self.cv:
            while True:
                for m in self.msgs[since:]:
                    if pred(m):
                        return m
                left = end - time.monotonic()
                if not node_alive():
                    raise SystemExit(f"ros-test: jig_ros died while waiting for {self.name} ({what})")
                if left <= 0:
                    raise SystemExit(f"ros-test: no message on {self.name} ({what}) within {TIMEOUT:.0f} s")
                self.cv.wait(min(left, 0.5))


def stamp_of_markers(a):
    return a.markers[0].header.stamp if a.markers else None


def apply(X, p):
    c, s = math.cos(X[2]), math.sin(X[2])
    return (c * p[0] - s * p[1] + X[0], s * p[0] + c * p[1] + X[1])


def forward_kinematics(arm, q):
    """Grasp point (x, y, z) [mm] in the table frame of joint angles q [rad] (README of datasets/arm:
    pan about the vertical, shoulder from the vertical, elbow and wrist relative, forward/down positive)."""
    L = arm["links"]
    a1, a2, a3 = q[1], q[1] + q[2], q[1] + q[2] + q[3]
    r = L["upper_arm"] * math.sin(a1) + L["forearm"] * math.sin(a2) + L["hand"] * math.sin(a3)
    h = L["base"] + L["upper_arm"] * math.cos(a1) + L["forearm"] * math.cos(a2) + L["hand"] * math.cos(a3)
    x, y = apply(arm["base_pose"], (r * math.cos(q[0]), r * math.sin(q[0])))
    return x, y, h - arm.get("table_height", 0)


def polygon_area_centroid(p):
    a = cx = cy = 0.0
    for i in range(len(p)):
        (x0, y0), (x1, y1) = p[i], p[(i + 1) % len(p)]
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    return a / 2, (cx / (3 * a), cy / (3 * a))


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def plan_checks(args, call, scene_text, scene, arm, topics):
    req = PlanRequest(scene_json=scene_text, arm_json=open(args.arm).read(), time_limit=60.0)
    t0 = time.monotonic()
    res = call(req)
    print(f"      service call: {time.monotonic() - t0:.2f} s: {res.message}", flush=True)
    check(res.success and res.status == "solved", f"plan service solved the demo scene ({res.message})")
    plan_path = f"{args.work}/plan.json"
    with open(plan_path, "w") as f:
        f.write(res.plan_json)
    plan = json.loads(res.plan_json)
    code, out, err = run([args.jig, "check", args.scene, plan_path])
    check(code == 0, f"`jig check` accepts the service's plan (exit {code}) {err.strip()[:200]}")
    # The same planner as `jig plan --arm`: the same moves and final placements.
    cli_path = f"{args.work}/plan-cli.json"
    code, _, err = run([args.jig, "plan", args.scene, "-o", cli_path, "--arm", args.arm])
    cli = json.load(open(cli_path)) if code == 0 else {}
    check(code == 0 and cli.get("moves") == plan["moves"] and cli.get("final") == plan["final"],
          f"the service's plan is the one `jig plan --arm` writes (exit {code})")

    stamp = res.stamp
    # Scene markers: DELETEALL, then per body an outline and a label, namespaces by scene id, metres.
    sm = topics["scene_markers"].wait(lambda a: stamp_of_markers(a) == stamp, "scene markers of the request")
    bodies = scene["fixed"] + scene["objects"]
    check(len(sm.markers) == 1 + 2 * len(bodies) and sm.markers[0].action == Marker.DELETEALL,
          f"scene markers: {len(sm.markers)} = 1 DELETEALL + 2 x {len(bodies)} bodies")
    keyed = {(m.ns, m.id): m for m in sm.markers[1:]}
    check({ns for ns, _ in keyed} == {"scene/" + b["id"] for b in bodies},
          f"scene marker namespaces {sorted({ns for ns, _ in keyed})}")
    check(all(m.header.frame_id == "table" for m in sm.markers), "every marker in frame \"table\"")
    for b in bodies:
        m = keyed.get(("scene/" + b["id"], 0))
        poly = b["polygon"]
        ok = m is not None and m.type == Marker.LINE_STRIP and len(m.points) == len(poly) + 1
        ok = ok and all(abs(m.points[k].x - poly[k % len(poly)][0] / 1000) < 1e-9 and
                        abs(m.points[k].y - poly[k % len(poly)][1] / 1000) < 1e-9 for k in range(len(poly) + 1))
        check(ok, f"scene/{b['id']}: closed LINE_STRIP of the file's {len(poly)} vertices in metres"
                  + (f" (vertex 0 {m.points[0].x:.6f}, {m.points[0].y:.6f} m = {poly[0]} mm)" if m else ""))

    # Plan markers: per move pre, to, slide arrow, fingers; per moved object its final outline.
    pm = topics["plan_markers"].wait(lambda a: stamp_of_markers(a) == stamp, "plan markers of the request")
    moves = plan["moves"]
    check(len(pm.markers) == 1 + 4 * len(moves) + len(plan["final"]),
          f"plan markers: {len(pm.markers)} = 1 + 4 x {len(moves)} moves + {len(plan['final'])} final")
    pk = {(m.ns, m.id): m for m in pm.markers[1:]}
    want = {f"plan/{i + 1}" for i in range(len(moves))} | {"final/" + k for k in plan["final"]}
    check({ns for ns, _ in pk} == want, f"plan marker namespaces {sorted({ns for ns, _ in pk})}")
    polys = {b["id"]: b["polygon"] for b in bodies}
    for i, mv in enumerate(moves):
        to = pk.get((f"plan/{i + 1}", 1))
        v = apply(mv["to"], polys[mv["object"]][0])
        check(to is not None and abs(to.points[0].x - v[0] / 1000) < 1e-9 and abs(to.points[0].y - v[1] / 1000) < 1e-9,
              f"plan/{i + 1}: {mv['object']}'s vertex 0 at `to` = ({v[0]:.3f}, {v[1]:.3f}) mm")
        arrow = pk.get((f"plan/{i + 1}", 2))
        if check(arrow is not None and arrow.type == Marker.ARROW and len(arrow.points) == 2, f"plan/{i + 1}: slide arrow"):
            dx, dy = arrow.points[1].x - arrow.points[0].x, arrow.points[1].y - arrow.points[0].y
            check(abs(math.hypot(dx, dy) - mv["distance"] / 1000) < 1e-9,
                  f"plan/{i + 1}: arrow length {math.hypot(dx, dy) * 1000:.3f} mm = distance {mv['distance']:.3f} mm")

    # The arm's trajectory: joint names, limits, times, and the grasp points by forward kinematics.
    tr = topics["trajectory"].wait(lambda t: t.header.stamp == stamp, "trajectory of the request")
    names = [j["name"] for j in arm["joints"]] + ["gripper"]
    check(list(tr.joint_names) == names, f"trajectory joints {list(tr.joint_names)}")
    code, out, _ = run([args.jig, "exec", plan_path, "--arm", args.arm, "--dry-run", "--json"])
    steps = json.loads(out)["steps"] if code == 0 else -1
    check(len(tr.points) == steps, f"trajectory: {len(tr.points)} points = {steps} steps of `jig exec --dry-run`")
    times = [p.time_from_start.to_sec() for p in tr.points]
    check(all(b >= a for a, b in zip(times, times[1:])) and times[-1] > 0, f"times increase, {times[-1]:.2f} s in all")
    lim_ok = all(math.radians(j["min_deg"]) - 1e-9 <= p.positions[k] <= math.radians(j["max_deg"]) + 1e-9
                 for p in tr.points for k, j in enumerate(arm["joints"]))
    check(lim_ok, "every point within the arm file's joint limits")
    home = [math.radians(d) for d in arm["motion"]["home_deg"]]
    check(all(abs(tr.points[e].positions[k] - home[k]) < 1e-9 for e in (0, -1) for k in range(4)),
          "starts and ends at home")
    for mv in moves:
        mid = ((mv["fingers"][0][0] + mv["fingers"][1][0]) / 2, (mv["fingers"][0][1] + mv["fingers"][1][1]) / 2)
        best = min(math.dist(forward_kinematics(arm, p.positions[:4]), (mid[0], mid[1], arm["motion"]["grasp_height"]))
                   for p in tr.points)
        check(best < 0.05, f"{mv['object']}: a point puts the grasp point on the fingers' midpoint "
                           f"({mid[0]:.2f}, {mid[1]:.2f}) mm at grasp height: {best:.4f} mm off")
    return res


def error_checks(call, scene_text):
    for what, req in [("not JSON", PlanRequest(scene_json="{", arm_json="", time_limit=0)),
                      ("missing objects", PlanRequest(scene_json=json.dumps({k: v for k, v in json.loads(scene_text).items()
                                                                             if k != "objects"}), arm_json="", time_limit=0)),
                      ("bad arm file", PlanRequest(scene_json=scene_text, arm_json="{}", time_limit=0))]:
        res = call(req)
        check(not res.success and res.status == "error" and res.message and "\n" not in res.message
              and res.plan_json == "", f"{what}: status error, one line: {res.message[:160]}")


def image_checks(args, topics):
    from PIL import Image as PILImage  # python3-pil (a dependency of python3-skimage, scripts/install-deps)
    pil = PILImage.open(args.image).convert("RGB")
    msg = Image(height=pil.height, width=pil.width, encoding="rgb8", is_bigendian=0, step=3 * pil.width,
                data=pil.tobytes())
    pub = rospy.Publisher("/jig_ros/image", Image, queue_size=1)
    end = time.monotonic() + TIMEOUT
    while pub.get_num_connections() == 0:
        if time.monotonic() > end or not node_alive():
            raise SystemExit("ros-test: the node never subscribed to /jig_ros/image")
        time.sleep(0.05)
    from_image = lambda m: json.loads(m.data)["source"] == "image"
    # A wrong encoding first: an error on ~status, and the node serves on.
    n = topics["status"].count()
    pub.publish(Image(height=2, width=2, encoding="16UC1", step=4, data=bytes(8)))
    s = json.loads(topics["status"].wait(from_image, "status of the bad image", since=n).data)
    check(s["status"] == "error" and "16UC1" in s["message"], f"bad image encoding: {s['message']}")
    n_scene, n_status, n_plan = topics["scene"].count(), topics["status"].count(), topics["plan_json"].count()
    t0 = time.monotonic()
    pub.publish(msg)
    sc = topics["scene"].wait(lambda m: True, "scene from the image", since=n_scene)
    print(f"      image -> scene: {time.monotonic() - t0:.2f} s", flush=True)
    scene = json.loads(sc.data)
    check([b["id"] for b in scene["fixed"]] == ["support"] and sorted(b["id"] for b in scene["objects"]) == ["a", "b"],
          f"image scene bodies: fixed {[b['id'] for b in scene['fixed']]}, objects {[b['id'] for b in scene['objects']]}")
    truth = json.load(open(args.truth))["polygons"]
    found = {b["id"]: b["polygon"] for b in scene["fixed"] + scene["objects"]}
    for mine, real in (("support", "bar"), ("a", "cap"), ("b", "pen")):
        if mine not in found:
            continue
        (a0, c0), (a1, c1) = polygon_area_centroid(found[mine]), polygon_area_centroid(truth[real])
        check(abs(a0 - a1) < 0.03 * a1 and math.dist(c0, c1) < 1.0,
              f"{mine} = {real}: area {a0:.1f} vs {a1:.1f} mm^2, centroid {math.dist(c0, c1):.3f} mm off")
    path = f"{args.work}/image-scene.json"
    with open(path, "w") as f:
        f.write(sc.data)
    # ~plan_images: the node plans the image's scene too; `jig check` on it.
    st = topics["status"].wait(lambda m: from_image(m) and json.loads(m.data)["status"] != "scene",
                               "plan of the image scene", since=n_status)
    s = json.loads(st.data)
    check(s["status"] == "solved", f"image scene planned: {s['message']}")
    pj = topics["plan_json"].wait(lambda m: True, "plan of the image scene", since=n_plan).data
    with open(f"{args.work}/image-plan.json", "w") as f:
        f.write(pj)
    code, _, err = run([args.jig, "check", path, f"{args.work}/image-plan.json"])
    check(code == 0, f"`jig check` accepts the image scene's plan (exit {code}) {err.strip()[:200]}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jig", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--arm", required=True)
    ap.add_argument("--image", required=True)
    ap.add_argument("--truth", required=True)
    ap.add_argument("--node-pid", type=int, help="the node's pid: waits give up when it is gone")
    args = ap.parse_args()
    rospy.init_node("jig_ros_test", anonymous=True, disable_signals=True)
    topics = {"scene_markers": Topic("/jig_ros/scene_markers", MarkerArray),
              "plan_markers": Topic("/jig_ros/plan_markers", MarkerArray),
              "trajectory": Topic("/jig_ros/trajectory", JointTrajectory),
              "plan_json": Topic("/jig_ros/plan_json", String),
              "scene": Topic("/jig_ros/scene", String),
              "status": Topic("/jig_ros/status", String)}
    global node_pid
    node_pid = args.node_pid
    end = time.monotonic() + TIMEOUT
    while True:  # rospy.wait_for_service, but giving up as soon as the node is gone
        try:
            rospy.wait_for_service("/jig_ros/plan", timeout=0.5)
            break
        except rospy.ROSException:
            if not node_alive():
                raise SystemExit("ros-test: jig_ros exited before its service came up (see its log)")
            if time.monotonic() > end:
                raise SystemExit(f"ros-test: no /jig_ros/plan service within {TIMEOUT:.0f} s")
    call = rospy.ServiceProxy("/jig_ros/plan", Plan)
    scene_text = open(args.scene).read()
    scene = json.loads(scene_text)
    arm = json.load(open(args.arm))
    plan_checks(args, call, scene_text, scene, arm, topics)
    error_checks(call, scene_text)
    image_checks(args, topics)
    # Still serving after the bad requests and images.
    res = call(PlanRequest(scene_json=scene_text, arm_json="", time_limit=0))
    check(res.status == "solved", f"the node still serves after the errors: {res.status}")
    print(f"ros-test: {len(failures)} failures" + (": " + "; ".join(failures) if failures else ""), flush=True)
    rospy.signal_shutdown("done")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
