#!/usr/bin/env python3
"""How far the hand's rotation goals are from the block's start, on our port and on the original (issue 22, item 4).

For EPISODES resets (seeds SEED + i, the trainer's evaluation seeds by default) of each task and
backend, the angle between the start orientation (achieved_goal[3:], after the settling) and the
goal (desired_goal[3:]):

  shortest   the smallest rotation taking the block there, 2 arccos |<q0, g>|;
  asked      the rotation the reward measures, 2 arccos <q0, g>: the hand tasks' distance has no
             absolute value on w (tasks.md 5), so a goal with <q0, g> < 0 is met only after turning
             the block the long way, by more than 180 degrees.

  PYTHONPATH=build/python /usr/bin/python3 bench/hand_goal_rotations.py --episodes 300
(--backend reference needs the reference assets: GOALBENCH_REFERENCE_DIR or ../shared/reference-assets.)
"""
import argparse

import numpy as np

import goalbench

TASKS = ["HandManipulateBlockRotateZ-v0", "HandManipulateBlockRotateXYZ-v0", "HandManipulateBlockRotateParallel-v0"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1000000000)
    parser.add_argument("--backends", default="bullet,reference")
    parser.add_argument("--tasks", default=",".join(TASKS))
    args = parser.parse_args()
    print("| task | backend | shortest: median (deg) | within 90 deg | asked: median (deg) | asked > 180 deg |")
    print("| --- | --- | ---: | ---: | ---: | ---: |")
    for task in args.tasks.split(","):
        for backend in args.backends.split(","):
            env = goalbench.make(task, backend=backend)
            shortest, asked = [], []
            for i in range(args.episodes):
                obs, _ = env.reset(seed=args.seed + i)
                d = float(np.clip(np.dot(obs["achieved_goal"][3:], obs["desired_goal"][3:]), -1, 1))
                shortest.append(np.degrees(2 * np.arccos(abs(d))))
                asked.append(np.degrees(2 * np.arccos(d)))
            shortest, asked = np.array(shortest), np.array(asked)
            print(f"| {task} | {backend} | {np.median(shortest):.1f} | {np.mean(shortest < 90):.3f} | "
                  f"{np.median(asked):.1f} | {np.mean(asked > 180):.3f} |")


if __name__ == "__main__":
    main()
