#!/usr/bin/env python3
"""A shipped walker replayed on every engine, and its feet's height plotted per engine.

robots/controllers/humanoid/walker-1.controller.toml runs for --seconds on each engine
(gaitlab.Controller.run: the episode loop in C++); the plot shows the right and left foot's
height above the ground, one panel per engine, into --out (a PNG, matplotlib's Agg backend).

  PYTHONPATH=build/python python3 examples/python/replay_walker.py [--out feet.png]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import gaitlab  # noqa: E402

SRC = gaitlab.SOURCE_DIR
HUMANOID = os.path.join(SRC, "robots/models/humanoid.toml")
WALKER = os.path.join(SRC, "robots/controllers/humanoid/walker-1.controller.toml")
FEET = ("foot_r", "foot_l")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--controller", default=WALKER)
    parser.add_argument("--robot", default=HUMANOID)
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--anchoring", action="store_true")
    parser.add_argument("--out", default="walker-feet.png")
    args = parser.parse_args()
    walker = gaitlab.Controller(args.controller, robot=args.robot)
    backends = gaitlab.backend_names()
    fig, axes = plt.subplots(len(backends), 1, sharex=True, figsize=(9, 2.2 * len(backends)))
    for ax, backend in zip(axes, backends):
        run = walker.run(backend=backend, seconds=args.seconds, anchoring=args.anchoring)
        names = run["body_names"]
        for foot in FEET:
            ax.plot(run["time"], run["bodies"][:, names.index(foot), 1], label=foot, lw=0.8)
        moved = run["bodies"][-1, :, 0].min() - run["bodies"][0, :, 0].min()
        note = f" ({run['error']})" if run["failed"] else ""
        ax.set_title(f"{backend}: {moved:.1f} m in {run['time'][-1]:.1f} s{note}", fontsize=9)
        ax.set_ylabel("foot origin y (m)")
        print(f"{backend}: {moved:+.2f} m, {run['steps']} steps{note}")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
