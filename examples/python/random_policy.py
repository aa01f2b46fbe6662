#!/usr/bin/env python3
"""A random policy on every engine: the same humanoid, the same random actions (uniform in
[0, 1], a Controller's outputs), one episode per engine until the robot falls or the time is up.

  PYTHONPATH=build/python python3 examples/python/random_policy.py [--seconds 5]
"""

import argparse
import os

import numpy as np

import gaitlab

HUMANOID = os.path.join(gaitlab.SOURCE_DIR, "robots/models/humanoid.toml")


def episode(env, rng):
    obs, info = env.reset(seed=0)
    total, steps, done = 0.0, 0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(rng.uniform(size=env.action_space.shape))
        total, steps, done = total + reward, steps + 1, terminated or truncated
    return total, steps, terminated, info["time"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default=HUMANOID)
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--seed", type=int, default=0, help="of the random actions")
    args = parser.parse_args()
    print(f"{'engine':8} {'return':>8} {'steps':>6} {'end':>10} {'time':>6}")
    for backend in gaitlab.backend_names():
        env = gaitlab.Env(robot=args.robot, backend=backend, seconds=args.seconds)
        total, steps, fell, t = episode(env, np.random.default_rng(args.seed))
        print(f"{backend:8} {total:+8.3f} {steps:6d} {'fell' if fell else 'time up':>10} {t:6.2f}")
        env.close()


if __name__ == "__main__":
    main()
