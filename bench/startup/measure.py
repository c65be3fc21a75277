#!/usr/bin/env python3
"""Start-up cost of `jig` commands, two binaries in one run (issue 20: "jig --help
alone costs 0.1 s loading 161 shared libraries").

  bench/startup/measure.py BEFORE_JIG AFTER_JIG [--reps N]

For each command: the shared objects the process loads (LD_DEBUG=files, every
"generating link map", dlopen'ed plugins included) and the median wall time of
N runs, the two binaries alternating so that both see the same machine load.
Prints one table (the data of bench/startup/results.txt).
"""
import argparse, os, statistics, subprocess, sys, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
demo = os.path.join(root, "datasets", "demo")


def loaded(cmd):
    env = dict(os.environ, LD_DEBUG="files")
    p = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    return sum(1 for l in p.stderr.splitlines() if "generating link map" in l), p.returncode


def wall(cmd):
    t = time.perf_counter()
    rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    return time.perf_counter() - t, rc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--reps", type=int, default=5)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="jig-startup.")
    scene = os.path.join(demo, "scene.json")
    plan = os.path.join(tmp, "plan.json")
    subprocess.run([a.after, "plan", scene, "-o", plan], check=True, stderr=subprocess.DEVNULL)
    commands = {
        "--help": ["--help"],
        "check SCENE PLAN": ["check", scene, plan],
        "plan SCENE": ["plan", scene, "-o", os.path.join(tmp, "p.json")],
        "bg learn (reads 2 JPEGs)": ["bg", "learn", os.path.join(demo, "background1.jpg"),
                                     os.path.join(demo, "background2.jpg"), "-o", os.path.join(tmp, "bg.yml")],
    }
    with open("/proc/loadavg") as f:
        load = " ".join(f.read().split()[:3])
    print(f"# bench/startup/measure.py {a.before} {a.after} --reps {a.reps}; load average {load}; "
          f"{os.cpu_count()} cores")
    print(f"{'command':28s} {'libs before':>11s} {'libs after':>10s} {'wall before':>11s} {'wall after':>10s} {'ratio':>6s}")
    for name, args in commands.items():
        lb, rb = loaded([a.before] + args)
        la, ra = loaded([a.after] + args)
        if rb != ra:
            sys.exit(f"{name}: exit {rb} before, {ra} after")
        tb, ta = [], []
        for _ in range(a.reps):
            tb.append(wall([a.before] + args)[0])
            ta.append(wall([a.after] + args)[0])
        mb, ma = statistics.median(tb), statistics.median(ta)
        print(f"{name:28s} {lb:11d} {la:10d} {mb:10.3f}s {ma:9.3f}s {ma / mb:6.2f}")


if __name__ == "__main__":
    main()
