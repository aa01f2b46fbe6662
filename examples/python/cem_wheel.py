#!/usr/bin/env python3
"""A minimal cross-entropy method in numpy that teaches the wheel robot to move forward.

The policy is linear with a sigmoid: outputs = sigmoid(W obs + b), the wheel's two controller
outputs (the axle spring's stiffness and rest angle) from its `bodies` features. Each
generation samples `--population` parameter vectors around the mean, runs each for one episode
in a gaitlab.VectorEnv (one world per sample, stepped together on 2 threads), and refits the
mean and spread to the best `--elite`. The return is the episode loop's reward summed: the
distance the robot's least x moved forward.

  PYTHONPATH=build/python python3 examples/python/cem_wheel.py [--backend box2d]
"""

import argparse
import os

import numpy as np

import gaitlab

WHEEL = os.path.join(gaitlab.SOURCE_DIR, "robots/models/wheel.toml")


def returns(vec, params, obs_size, act_size):
    """One episode per row of `params`, all at once; the sum of each episode's rewards."""
    n = len(params)
    w = params[:, : act_size * obs_size].reshape(n, act_size, obs_size)
    b = params[:, act_size * obs_size:]
    obs, _ = vec.reset(seed=0)
    total, done = np.zeros(n), np.zeros(n, dtype=bool)
    while not done.all():
        actions = 1.0 / (1.0 + np.exp(-(np.einsum("nao,no->na", w, obs) + b)))
        obs, rewards, terminated, truncated, _ = vec.step(actions)
        total += np.where(done, 0.0, rewards)
        done |= terminated | truncated
    return total


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--backend", default="box2d")
    parser.add_argument("--generations", type=int, default=60)
    parser.add_argument("--population", type=int, default=48)
    parser.add_argument("--elite", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=5.0, help="episode length")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    vec = gaitlab.VectorEnv(args.population, threads=2, robot=WHEEL, backend=args.backend,
                            seconds=args.seconds)
    obs_size = vec.single_observation_space.shape[0]
    act_size = vec.single_action_space.shape[0]
    rng = np.random.default_rng(args.seed)
    mean = np.zeros(act_size * (obs_size + 1))
    sigma = np.full_like(mean, 1.0)
    best = -np.inf
    for generation in range(args.generations):
        params = mean + sigma * rng.standard_normal((args.population, mean.size))
        params[0] = mean  # the mean itself is scored too
        score = returns(vec, params, obs_size, act_size)
        elite = params[np.argsort(score)[-args.elite:]]
        mean, sigma = elite.mean(axis=0), elite.std(axis=0) + 0.05
        best = max(best, score.max())
        print(f"generation {generation}: mean's return {score[0]:+.3f} m, best {score.max():+.3f} m")
    final, turn = replay(mean, args, obs_size, act_size)
    print(f"the final mean policy moves the wheel {final:+.3f} m in {args.seconds:g} s "
          f"({args.backend}), the wheel turning {turn:+.2f} rad; best sample {best:+.3f} m")
    return final, turn


def replay(mean, args, obs_size, act_size):
    """The mean policy in a single Env: the distance and how far the wheel turned (negative:
    clockwise, rolling forward)."""
    env = gaitlab.Env(robot=WHEEL, backend=args.backend, seconds=args.seconds)
    w, b = mean[: act_size * obs_size].reshape(act_size, obs_size), mean[act_size * obs_size:]
    obs, _ = env.reset(seed=0)
    names = env.body_states()["body_names"]
    start = env.body_states()["bodies"][0, names.index("wheel"), 2]
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(1.0 / (1.0 + np.exp(-(w @ obs + b))))
        total += reward
        done = terminated or truncated
    return total, env.body_states()["bodies"][0, names.index("wheel"), 2] - start


if __name__ == "__main__":
    main()
