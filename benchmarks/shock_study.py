#!/usr/bin/env python3
"""The shock absorber study: foot bounce, contact events and foot slip of the plain humanoid
and of the sprung one (robots/models/humanoid-shocks.toml), anchoring off and on, on every
engine, in bench-physics' drop, stand and gait scenarios. Prints the tables of
benchmarks/RESULTS.md's section "Shock absorbers".

The sprung humanoid runs at its file's 16 substeps (its damper needs them), so the plain one
runs twice: at its own 8 substeps and at 16, the comparison that changes the legs alone.

    benchmarks/shock_study.py build/benchmarks/bench-physics OUT_DIR
    benchmarks/shock_study.py --from OUT_DIR      # the tables again from the saved JSON
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = ["drop", "stand", "gait"]
# (label, bench-physics arguments)
ROBOTS = [
    ("plain, 8 substeps", "plain8", ["--robot", os.path.join(ROOT, "robots/models/humanoid.toml")]),
    ("plain, 16 substeps", "plain16",
     ["--robot", os.path.join(ROOT, "robots/models/humanoid.toml"), "--substeps", "16"]),
    ("sprung, 16 substeps", "shocks",
     ["--robot", os.path.join(ROOT, "robots/models/humanoid-shocks.toml")]),
]
BACKENDS = ["box2d", "ode", "bullet", "mujoco"]


def run(bench, out):
    os.makedirs(out, exist_ok=True)
    for _, key, args in ROBOTS:
        for s in SCENARIOS:
            cmd = [bench, "--backend", "all", "--scenario", s, "--anchoring", "both", "--json"]
            with open(os.path.join(out, f"{key}.{s}.json"), "w") as f:
                subprocess.run(cmd + args, stdout=f, check=True)


def cell(v, scale=1.0, digits=3):
    return "-" if v is None else f"{v * scale:.{digits}g}"


def tables(out):
    for s in SCENARIOS:
        print(f"\n**{s}**\n")
        print("| backend | humanoid | foot bounce m/s, off | on | contact events /s, off | on "
              "| foot slip mm, off | on |")
        print("|---|---|---|---|---|---|---|---|")
        rows = {}
        for label, key, _ in ROBOTS:
            with open(os.path.join(out, f"{key}.{s}.json")) as f:
                for r in json.load(f):
                    rows[(r["backend"], key, r["anchoring"])] = r["metrics"]
        for b in BACKENDS:
            for label, key, _ in ROBOTS:
                off, on = rows[(b, key, False)], rows[(b, key, True)]
                print(f"| {b} | {label} | {cell(off['foot_bounce_mps'])} | "
                      f"{cell(on['foot_bounce_mps'])} | {cell(off['contact_events_per_s'])} | "
                      f"{cell(on['contact_events_per_s'])} | {cell(off['foot_slip_m'], 1e3)} | "
                      f"{cell(on['foot_slip_m'], 1e3)} |")


def main(argv):
    if len(argv) == 3 and argv[1] == "--from":
        tables(argv[2])
    elif len(argv) == 3:
        run(argv[1], argv[2])
        tables(argv[2])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
