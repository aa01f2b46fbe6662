#!/usr/bin/env python3
"""The Python binding's cost: steps per second of gaitlab.Env.step called from Python against
the same loop run in C++ in the same process (gaitlab._core.cpp_step_loop: step with one action,
reset at the episode's end), and of VectorEnv(2) and VectorEnv(8) at 1 and 2 threads (env
steps per second: n worlds a step). The minimum time of several repeats each: the single Env's
loops by the CPU time of the thread that runs them (both run on the calling thread, so what
other processes take of the cores does not count), VectorEnv by wall time (its point is the
other threads). Read the ratios, not the absolute numbers.

  PYTHONPATH=build/python python3 benchmarks/python_env_bench.py [--backend all] [--steps N]
"""

import argparse
import json
import os
import time

import numpy as np

import gaitlab
from gaitlab import _core

HUMANOID = os.path.join(gaitlab.SOURCE_DIR, "robots/models/humanoid.toml")


def best_of(repeats, run):
    return min(run() for _ in range(repeats))


def python_loop(env, action, steps):
    step, reset = env.step, env.reset
    reset(seed=0)
    done = False
    t0, w0 = time.thread_time(), time.perf_counter()
    for _ in range(steps):
        if done:
            reset()
        _, _, terminated, truncated, _ = step(action)
        done = terminated or truncated
    return time.thread_time() - t0, time.perf_counter() - w0


def cpp_loop(env, action, steps):
    env.reset(seed=0)
    t0 = time.thread_time()
    _core.cpp_step_loop(env._core, action, steps)  # on this thread, the GIL released
    return time.thread_time() - t0


def vector_loop(vec, actions, steps):
    vec.reset(seed=0)
    t0 = time.perf_counter()
    for _ in range(steps):
        vec.step(actions)
    return time.perf_counter() - t0


def bench_backend(backend, steps, repeats, robot):
    env = gaitlab.Env(robot=robot, backend=backend, seconds=steps / 60.0 + 1.0)
    action = np.full(env.action_space.shape, 0.5)
    # Both loops run on this thread, timed by its CPU time (what other processes take of the
    # cores does not count), taking turns so that the machine's state hits both alike.
    cpp, py, py_wall = float("inf"), float("inf"), float("inf")
    for _ in range(repeats):
        cpp = min(cpp, cpp_loop(env, action, steps))
        cpu, wall = python_loop(env, action, steps)
        py, py_wall = min(py, cpu), min(py_wall, wall)
    row = {"backend": backend, "steps": steps, "cpp_steps_per_s": steps / cpp,
           "python_steps_per_s": steps / py, "overhead": py / cpp,
           "python_wall_steps_per_s": steps / py_wall}
    for n in (2, 8):
        for threads in (1, 2):
            vec = gaitlab.VectorEnv(n, threads=threads, robot=robot, backend=backend,
                                    seconds=steps / 60.0 + 1.0)
            actions = np.full((n, env.action_space.shape[0]), 0.5)
            t = best_of(repeats, lambda: vector_loop(vec, actions, steps // n * 2))
            row[f"vector{n}_threads{threads}_env_steps_per_s"] = n * (steps // n * 2) / t
        row[f"vector{n}_speedup_2_threads"] = (row[f"vector{n}_threads2_env_steps_per_s"]
                                               / row["python_wall_steps_per_s"])
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--backend", default="all", help="an engine or all")
    parser.add_argument("--steps", type=int, default=2000, help="control steps per repeat")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--robot", default=HUMANOID)
    parser.add_argument("--json", action="store_true", help="print a JSON array instead")
    args = parser.parse_args()
    backends = gaitlab.backend_names() if args.backend == "all" else [args.backend]
    rows = [bench_backend(b, args.steps, args.repeats, args.robot) for b in backends]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print("| backend | C++ steps/s (CPU) | Python steps/s (CPU) | overhead | Python steps/s (wall) "
          "| VectorEnv(2) 1 thread | 2 threads | / one Env | VectorEnv(8) 1 thread | 2 threads "
          "| / one Env |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        vectors = " | ".join(f"{r[f'vector{n}_threads1_env_steps_per_s']:.0f} | "
                             f"{r[f'vector{n}_threads2_env_steps_per_s']:.0f} | "
                             f"{r[f'vector{n}_speedup_2_threads']:.2f}x" for n in (2, 8))
        print(f"| {r['backend']} | {r['cpp_steps_per_s']:.0f} | {r['python_steps_per_s']:.0f} | "
              f"{r['overhead']:.3f}x | {r['python_wall_steps_per_s']:.0f} | {vectors} |")


if __name__ == "__main__":
    main()
