#!/usr/bin/env python3
"""How energy-based replay shares its draws among episodes of random actions (issue 22, item 4).

The suite's recipe replays an episode with probability proportional to its trajectory energy
(Zhao & Tresp 2018; learner/include/goalbench/learner/replay_buffer.hpp, goalbench.trajectory_energy): the sum over steps of the
energy the achieved goal (the object, unit mass) gained, E_t = 9.81 (z_t - z_0) + |p_t - p_{t-1}|^2 /
(2 dt^2), each step's gain clipped to [0, clip]. An episode whose object never moves has energy 0 and
is never drawn. This plays uniform random actions from fixed seeds on each backend and prints the
share of replay draws that goes to the episodes whose object moved < 1 mm, 1 mm - 1 cm and > 1 cm.

  PYTHONPATH=build/python /usr/bin/python3 bench/replay_energy_shares.py \\
      [--task FetchPush-v1] [--episodes 300] [--backends reference,mujoco,bullet]
"""
import argparse

import numpy as np

import goalbench

DT = 0.04      # the Fetch tasks' control step (s)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="FetchPush-v1")
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--seed", type=int, default=5000, help="episode e resets with seed + e")
    parser.add_argument("--backends", default="reference,mujoco,bullet")
    args = parser.parse_args()
    if args.episodes < 1:
        parser.error("--episodes must be at least 1")
    print(f"{args.task}, {args.episodes} episodes of uniform random actions from seed {args.seed}")
    print("| backend | moved < 1 mm: episodes / replay | 1 mm - 1 cm | > 1 cm |")
    print("| --- | --- | --- | --- |")
    for backend in args.backends.split(","):
        env = goalbench.make(args.task, backend=backend, terminate_on_success=False)
        rng = np.random.default_rng(7)
        energies, moved = [], []
        for e in range(args.episodes):
            obs = env.reset(seed=args.seed + e)[0]
            achieved = [obs["achieved_goal"].copy()]
            for _ in range(env.max_episode_steps):
                obs = env.step(rng.uniform(-1, 1, env.action_space.shape))[0]
                achieved.append(obs["achieved_goal"].copy())
            energies.append(goalbench.trajectory_energy(np.array(achieved), DT))  # the learner's, clip 0.5
            moved.append(np.linalg.norm(achieved[-1] - achieved[0]))
        energies, moved = np.array(energies), np.array(moved)
        total = energies.sum()
        cells = []
        for mask in (moved < 1e-3, (moved >= 1e-3) & (moved < 1e-2), moved >= 1e-2):
            share = energies[mask].sum() / total if total > 0 else float("nan")
            cells.append(f"{mask.mean():.2f} / {share:.3f}")
        print(f"| {backend} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
