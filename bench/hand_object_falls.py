#!/usr/bin/env python3
"""How often the object leaves the Shadow hand, from `goalbench rollout --trace` files (issue 22, item 4).

For each trace of a HandManipulate task (achieved and desired goals: position then quaternion, ag0..6
and dg0..6, tasks.md), prints over its episodes:

  success     at the last step (the trace's own column);
  position    the last step's position within 1 cm of the goal's, and
  rotation    its whole orientation within 0.1 rad (the task's two thresholds; a variant may use only
              one, and the pen's success ignores the turn about its own axis, which this counts);
  fell        episodes whose object came 5 cm below where it started (off the palm: the palm's cup
              is ~2 cm deep), and at which step it first did, in bins of 10 steps;
  lost        those of them that do not end on the goal (a policy that swings the object down
              with the wrist and back takes it 5 cm low without losing it).

The same policy traced on two backends shows whether the physics holds the object alike:

  goalbench rollout --task HandManipulateEgg-v0 --policy RUN --episodes 1000 --seed 2000000000 \
      --terminate-on-success --backend B --trace egg-B.csv
  bench/hand_object_falls.py egg-bullet.csv egg-reference.csv
"""
import collections
import csv
import math
import sys

FALL = 0.05  # m below the object's start


def angle(q, r):
    """The rotation angle between two unit quaternions, in [0, pi] (q and -q alike)."""
    d = min(1.0, abs(sum(a * b for a, b in zip(q, r))))
    return 2.0 * math.acos(d)


def summary(path):
    start, last, fell_at = {}, {}, {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            e = int(row["episode"])
            z = float(row["ag2"])
            start.setdefault(e, z)
            if e not in fell_at and z < start[e] - FALL:
                fell_at[e] = int(row["t"])
            last[e] = row
    if not last:
        raise SystemExit(f"{path}: no rows")
    n = len(last)
    success = position = rotation = 0
    for row in last.values():
        ag = [float(row[f"ag{i}"]) for i in range(7)]
        dg = [float(row[f"dg{i}"]) for i in range(7)]
        success += row["success"] in ("1", "1.0", "true")
        position += math.dist(ag[:3], dg[:3]) < 0.01
        rotation += angle(ag[3:], dg[3:]) < 0.1
    lost = sum(1 for e in fell_at if last[e]["success"] not in ("1", "1.0", "true"))
    bins = collections.Counter(min(t // 10, 9) for t in fell_at.values())
    steps = " ".join(f"{10 * k}-{10 * k + 9}:{bins[k]}" for k in range(10))
    return (f"{path}: {n} episodes; success {success / n:.3f}, position {position / n:.3f}, "
            f"rotation {rotation / n:.3f}; fell {len(fell_at)} ({len(fell_at) / n:.3f}), lost {lost}, first at steps {steps}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    for p in sys.argv[1:]:
        print(summary(p))
