#!/usr/bin/env python3
"""rig_tables: the per-rig tables of docs/pose-space.md and of the posing task (issues 14 and 17).

For every demo character (assets/) and, when present, every corpus character (../shared/corpus), reduces
the rig with the default kit (plans cached in OUT), then runs

  tangible interp-eval RIG PLAN --json   leave-one-out error of each pose-space configuration, and of
                                         `auto` (its choice nested: made without the held-out sample)
  tangible pose-eval RIG PLAN --json     the posing task: device IK with and without the fill, full IK

and prints two Markdown tables and their summary lines. Usage:

  tests/bench/rig_tables.py [--tangible build/app/tangible] [--out /tmp/tangible-rig-tables]

Errors are RMS joint-position errors over deforming joints as a fraction of the bind diagonal (the plan's
metric). "best" is the per-rig minimum over every configuration interp-eval measures except `auto:seen`
(which sees the held-out sample) and `auto` itself: an after-the-fact, optimistic yardstick.
"""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
CORPUS = os.path.normpath(os.path.join(ROOT, "..", "shared", "corpus"))

DEMO = ["dragon", "horse", "dancer", "scorpion"]
CORPUS_RIGS = [
    ("Fox", "KhronosFox/Fox.glb"),
    ("Apatosaurus", "QuaterniusApatosaurus/Apatosaurus.glb"),
    ("QDragon", "QuaterniusDragon/Dragon.glb"),
    ("QHorse", "QuaterniusHorse/Horse.glb"),
    ("Snake", "QuaterniusSnake/Snake.glb"),
    ("Wolf", "QuaterniusWolf/Wolf.glb"),
    ("RiggedFigure", "RiggedFigure/RiggedFigure.glb"),
    ("RiggedSimple", "RiggedSimple/RiggedSimple.glb"),
    ("RobotExpressive", "RobotExpressive/RobotExpressive.glb"),
]
PAPER = "delaunay:sample:all"
OLD_DEFAULT = "rbf:refit:leaves"


def rigs():
    out = [(n, os.path.join(ROOT, "assets", n + ".glb")) for n in DEMO]
    if os.path.isdir(CORPUS):
        out += [(n, os.path.join(CORPUS, p)) for n, p in CORPUS_RIGS]
    return out


def run_json(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("rig_tables: %s failed:\n%s" % (" ".join(cmd), r.stderr.strip()))
    return json.loads(r.stdout)


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tangible", default=os.path.join(ROOT, "build", "app", "tangible"))
    ap.add_argument("--out", default="/tmp/tangible-rig-tables")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    interp_rows, pose_rows = [], []
    for name, path in rigs():
        plan = os.path.join(a.out, name + ".plan.json")
        if not os.path.exists(plan):
            subprocess.run([a.tangible, "reduce", path, "-o", plan, "-q"], check=True)
        ie = run_json([a.tangible, "interp-eval", path, plan, "--json"])
        pe = run_json([a.tangible, "pose-eval", path, plan, "--json"])
        total = ie["total"]
        configs = {k: v for k, v in total.items() if k not in ("auto", "auto:seen")}
        best_name = min(configs, key=configs.get)
        choice = ie.get("auto_from_all_samples", {}).get("configuration", "?")
        interp_rows.append((name, total["rigid"], total[PAPER], total[OLD_DEFAULT], total["auto"],
                            configs[best_name], best_name, choice))
        t = pe["total"]
        pose_rows.append((name, t["start"], t["ik"], t["ik_fill"], t["full_ik"], t["remaining"]))
        print("rig_tables: %s done" % name, file=sys.stderr)

    print("| rig | rigid | paper | old default | auto | best | best is | auto chose (all samples) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in interp_rows:
        print("| %s | %.2f%% | %.2f%% | %.2f%% | %.2f%% | %.2f%% | %s | %s |" %
              (r[0], 100 * r[1], 100 * r[2], 100 * r[3], 100 * r[4], 100 * r[5], r[6], r[7]))
    col = lambda k: [r[k] for r in interp_rows]
    print("| RMS over rigs | %.2f%% | %.2f%% | %.2f%% | %.2f%% | %.2f%% | | |" %
          tuple(100 * rms(col(k)) for k in (1, 2, 3, 4, 5)))
    eps = 1e-9
    print("\nauto / best (RMS over rigs): %.3f" % (rms(col(4)) / rms(col(5))))
    print("auto beats rigid on %d of %d rigs with an error" %
          (sum(r[4] < r[1] for r in interp_rows if r[1] > eps), sum(r[1] > eps for r in interp_rows)))
    print("auto beats the paper's method on %d of %d rigs where it has an error" %
          (sum(r[4] < r[2] for r in interp_rows if r[2] > eps), sum(r[2] > eps for r in interp_rows)))

    print("\n| rig | start | ik | ik_fill | full_ik | remaining |")
    print("|---|---|---|---|---|---|")
    for r in pose_rows:
        print("| %s | %.2f%% | %.2f%% | %.2f%% | %.2f%% | %.1f%% |" %
              (r[0], 100 * r[1], 100 * r[2], 100 * r[3], 100 * r[4], 100 * r[5]))
    wins = sum(r[3] < r[4] for r in pose_rows)
    print("\nik_fill below full_ik on %d of %d rigs; mean remaining %.1f%%" %
          (wins, len(pose_rows), 100 * sum(r[5] for r in pose_rows) / len(pose_rows)))


if __name__ == "__main__":
    main()
