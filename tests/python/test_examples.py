"""The Python examples and the binding benchmark, in short versions: they run, and say and
write what they should."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import gaitlab

SRC = gaitlab.SOURCE_DIR


def run(script, *args):
    out = subprocess.run([sys.executable, os.path.join(SRC, script), *args], check=True,
                         capture_output=True, text=True)
    return out.stdout


class Examples(unittest.TestCase):
    def test_random_policy_on_every_engine(self):
        out = run("examples/python/random_policy.py", "--seconds", "0.5")
        for backend in gaitlab.backend_names():
            self.assertRegex(out, rf"(?m)^{backend} +[-+]\d")

    def test_cem_makes_the_wheel_roll(self):
        out = run("examples/python/cem_wheel.py", "--generations", "20", "--population", "48",
                  "--elite", "8", "--seconds", "3")
        last = out.strip().splitlines()[-1]
        self.assertRegex(last, r"^the final mean policy moves the wheel \+")
        distance = float(last.split("wheel ")[1].split(" m")[0])
        turn = float(last.split("turning ")[1].split(" rad")[0])
        # More than a turn of rolling (measured: +0.78 m, -14.5 rad): the axle's spring drives
        # the wheel round and round, not only to a rest angle within half a turn of its start.
        self.assertGreater(distance, 0.5)
        self.assertLess(turn, -2.0 * 3.14159)  # it rolled (clockwise is forward), not slid

    def test_replay_walker_writes_the_plot(self):
        with tempfile.TemporaryDirectory() as d:
            png = os.path.join(d, "feet.png")
            out = run("examples/python/replay_walker.py", "--seconds", "2", "--out", png)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        for backend in gaitlab.backend_names():
            self.assertRegex(out, rf"(?m)^{backend}: \+\d")

    def test_binding_benchmark(self):
        rows = json.loads(run("benchmarks/python_env_bench.py", "--backend", "box2d", "--steps",
                              "100", "--repeats", "1", "--json"))
        self.assertEqual(rows[0]["backend"], "box2d")
        for key in ("cpp_steps_per_s", "python_steps_per_s", "overhead",
                    "vector2_threads2_env_steps_per_s"):
            self.assertGreater(rows[0][key], 0)


if __name__ == "__main__":
    unittest.main()
