#!/usr/bin/env python3
"""Is our Fetch scene the original's where learning would notice? (issue 22, item 4)

The recipe learns FetchPush faster on the original model (`reference`) than on our scene, on Bullet
and on libmujoco alike. A learner sees the task through the reset, what random actions do and what
a push does; this measures each on every backend from the same seeds, so a difference in the scene
that could slow learning shows as a number:

  reset       the largest difference from the first backend's observation at reset, per part
              (gripper, object, goal), over the episodes;
  random      uniform random actions (what the learner does before it has learned): the gripper's
              mean height and 5th percentile, how far it moves per step against the commanded
              0.05 m x action, and the episodes whose object ends > 1 cm and > 5 cm from its start
              (the hindsight signal) with the object's mean displacement;
  expert      the task's scripted expert run closed loop: success at the last step, the median first
              step on the goal, the cube's median peak spin and its mean path length.

  PYTHONPATH=build/python /usr/bin/python3 bench/fetch_scene_probe.py --episodes 300 \
      [--task FetchPush-v1] [--backends reference,mujoco,bullet] [--json]

The reference backend needs the reference assets (GOALBENCH_REFERENCE_DIR or ../shared/reference-assets).
"""
import argparse
import json
import sys

import numpy as np

import goalbench

DT = 0.04  # the Fetch tasks' control step (s): the observation's velocities are per step


def reset_observations(env, episodes, seed):
    return [env.reset(seed=seed + e)[0] for e in range(episodes)]


def random_policy(env, episodes, seed):
    rng = np.random.default_rng(seed)
    heights, step_ratio, displacement = [], [], []
    for e in range(episodes):
        obs = env.reset(seed=seed + e)[0]
        start = obs["achieved_goal"].copy()
        for _ in range(env.max_episode_steps):
            action = rng.uniform(-1, 1, env.action_space.shape)
            before = obs["observation"][:3].copy()
            obs = env.step(action)[0]
            heights.append(obs["observation"][2])
            step_ratio.append(np.linalg.norm(obs["observation"][:3] - before) / np.linalg.norm(0.05 * action[:3]))
        displacement.append(np.linalg.norm(obs["achieved_goal"] - start))
    heights, displacement = np.array(heights), np.array(displacement)
    return {"gripper_z_mean": heights.mean(), "gripper_z_p5": np.percentile(heights, 5),
            "step_over_commanded": float(np.median(step_ratio)),
            "object_moved_1cm": float(np.mean(displacement > 0.01)),
            "object_moved_5cm": float(np.mean(displacement > 0.05)),
            "object_displacement_mean": displacement.mean()}


def expert(env, task, episodes, seed):
    policy = goalbench.policy("scripted", task)
    success, first, spin, path = [], [], [], []
    for e in range(episodes):
        obs = env.reset(seed=seed + e)[0]
        policy.reset(seed + e)
        previous, peak, length, first_on_goal, reward = obs["achieved_goal"].copy(), 0.0, 0.0, env.max_episode_steps, -1
        for t in range(env.max_episode_steps):
            obs, reward, _, _, _ = env.step(policy.act(obs))
            peak = max(peak, np.linalg.norm(obs["observation"][17:20]) / DT)  # object_velr x dt
            length += np.linalg.norm(obs["achieved_goal"] - previous)
            previous = obs["achieved_goal"].copy()
            if reward == 0 and first_on_goal == env.max_episode_steps:
                first_on_goal = t + 1
        success.append(reward == 0)
        first.append(first_on_goal)
        spin.append(peak)
        path.append(length)
    return {"success": float(np.mean(success)), "first_step_on_goal_median": float(np.median(first)),
            "peak_spin_median": float(np.median(spin)), "object_path_mean": float(np.mean(path))}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="FetchPush-v1")
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1000, help="episode e resets with seed + e")
    parser.add_argument("--backends", default="reference,mujoco,bullet", help="comma-separated; the first is compared against")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.episodes < 1:
        parser.error("--episodes must be at least 1")
    backends = args.backends.split(",")
    if len(backends) < 1 or not all(backends):
        parser.error("--backends must name at least one backend")
    rows, first_resets = [], None
    for backend in backends:
        env = goalbench.make(args.task, backend=backend, terminate_on_success=False)
        resets = reset_observations(env, args.episodes, args.seed)
        if first_resets is None:
            first_resets = resets
        reset = {part: max(float(np.abs(o["observation"][sl] - f["observation"][sl]).max()) for o, f in zip(resets, first_resets))
                 for part, sl in (("gripper", slice(0, 3)), ("object", slice(3, 6)))}
        reset["goal"] = max(float(np.abs(o["desired_goal"] - f["desired_goal"]).max()) for o, f in zip(resets, first_resets))
        rows.append({"backend": backend, "reset_max_difference": reset,
                     "random": random_policy(env, args.episodes, args.seed),
                     "expert": expert(env, args.task, args.episodes, args.seed)})
    if args.json:
        json.dump({"task": args.task, "episodes": args.episodes, "seed": args.seed, "backends": rows}, sys.stdout, indent=2)
        print()
        return
    print(f"{args.task}, {args.episodes} episodes from seed {args.seed}; reset differences against {backends[0]} (mm)")
    print()
    print("| backend | reset: gripper / object / goal (mm) | random: gripper z mean / p5 (m) | step / commanded |"
          " object moved > 1 cm / > 5 cm | mean displacement (mm) | expert: success | first step on goal |"
          " peak spin (rad/s) | object path (m) |")
    print("| --- | --- | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        d, q, x = r["reset_max_difference"], r["random"], r["expert"]
        print(f"| {r['backend']} | {d['gripper'] * 1e3:.1f} / {d['object'] * 1e3:.1f} / {d['goal'] * 1e3:.1f} |"
              f" {q['gripper_z_mean']:.4f} / {q['gripper_z_p5']:.4f} | {q['step_over_commanded']:.3f} |"
              f" {q['object_moved_1cm']:.3f} / {q['object_moved_5cm']:.3f} | {q['object_displacement_mean'] * 1e3:.1f} |"
              f" {x['success']:.2f} | {x['first_step_on_goal_median']:.0f} | {x['peak_spin_median']:.2f} | {x['object_path_mean']:.3f} |")


if __name__ == "__main__":
    main()
