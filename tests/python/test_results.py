"""Reading results from Python: controllers (and running them), trajectories, run folders,
configs, bench-physics JSON; each against what the programs themselves write."""

import os
import subprocess
import tempfile
import unittest

import numpy as np

import gaitlab

SRC = gaitlab.SOURCE_DIR
BUILD = os.environ.get("GAITLAB_BUILD_DIR", os.path.join(SRC, "build"))
HUMANOID = os.path.join(SRC, "robots/models/humanoid.toml")
WHEEL = os.path.join(SRC, "robots/models/wheel.toml")
WALKER = os.path.join(SRC, "robots/controllers/humanoid/walker-1.controller.toml")

TINY_CONFIG = """seed = 3
generations = 2
[algorithm]
pool = 8
elite = 2
mutated = 6
sigma = 0.1
[episode]
seconds = 0.5
[network]
hidden = [8]
"""


def program(*path):
    return os.path.join(BUILD, *path)


class Controllers(unittest.TestCase):
    def test_a_shipped_walker_walks_on_every_engine(self):
        walker = gaitlab.Controller(WALKER, robot=HUMANOID)
        self.assertEqual((walker.kind, walker.robot_name, walker.features), ("network", "humanoid", "seed26"))
        self.assertTrue(walker.mirrored)
        self.assertEqual(walker.weights.shape, (4096,))
        for backend in gaitlab.backend_names():
            with self.subTest(backend=backend):
                run = walker.run(backend=backend, seconds=3.0)
                self.assertFalse(run["failed"], run["error"])
                self.assertEqual(run["steps"], 180)
                self.assertEqual(run["bodies"].shape, (181, 14, 6))
                pelvis = run["body_names"].index("pelvis") if "pelvis" in run["body_names"] else 0
                self.assertGreater(run["bodies"][-1, pelvis, 0] - run["bodies"][0, pelvis, 0], 0.5)

    def test_run_equals_simulate_trajectory_bit_for_bit(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "walk.csv")
            subprocess.run([program("apps", "simulate"), "--robot", HUMANOID, "--backend", "ode",
                            "--seconds", "1", "--controller", WALKER, "--trajectory", path],
                           check=True, stdout=subprocess.DEVNULL)
            trajectory = gaitlab.read_trajectory(path)
        run = gaitlab.Controller(WALKER, robot=HUMANOID).run(backend="ode", seconds=1.0)
        self.assertEqual(trajectory["backend"], "ode")
        self.assertEqual(trajectory["robot_name"], "humanoid")
        self.assertEqual(trajectory["body_names"], run["body_names"])
        self.assertEqual(trajectory["bodies"].shape, run["bodies"].shape)
        np.testing.assert_array_equal(trajectory["bodies"], run["bodies"])
        np.testing.assert_array_equal(trajectory["time"], run["time"])

    def test_a_controller_for_another_robot_is_refused(self):
        with self.assertRaisesRegex(ValueError, "^" + WALKER.replace(".", r"\.") + ": made for robot 'humanoid'"):
            gaitlab.Controller(WALKER, robot=WHEEL)

    def test_a_bad_trajectory_names_the_file(self):
        with tempfile.NamedTemporaryFile("w", suffix=".csv") as f:
            f.write("hello\n")
            f.flush()
            with self.assertRaisesRegex(ValueError, "^" + f.name.replace(".", r"\.") + ": "):
                gaitlab.read_trajectory(f.name)


class RunFolders(unittest.TestCase):
    def test_an_evolve_run_folder(self):
        with tempfile.TemporaryDirectory() as d:
            config = os.path.join(d, "tiny.toml")
            with open(config, "w") as f:
                f.write(TINY_CONFIG)
            out = os.path.join(d, "run")
            subprocess.run([program("apps", "evolve"), "--robot", HUMANOID, "--backend", "box2d",
                            "--config", config, "--out", out, "--threads", "1"],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            run = gaitlab.read_run(out)
        self.assertEqual(run["config"]["program"], "evolve")
        self.assertEqual(run["config"]["generations"], 2)
        self.assertEqual(run["config"]["algorithm"]["pool"], 8)
        np.testing.assert_array_equal(run["log"]["generation"], [0, 1])
        self.assertIn("best", run["controllers"])
        self.assertIn("median", run["controllers"])

    def test_a_bad_config_has_the_parser_message(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.toml")
            with open(path, "w") as f:
                f.write("[algorithm]\npool = -3\n")
            with self.assertRaisesRegex(ValueError, "^" + path.replace(".", r"\.") + r":2:"):
                gaitlab.read_config(path)
        with self.assertRaisesRegex(ValueError, "not a run folder"):
            gaitlab.read_run(SRC)

    def test_a_shipped_learn_config(self):
        configs = os.path.join(SRC, "learning/configs")
        name = sorted(n for n in os.listdir(configs) if n.endswith(".toml"))[0]
        self.assertEqual(gaitlab.read_config(os.path.join(configs, name))["program"], "learn")


class Bench(unittest.TestCase):
    def test_bench_physics_json_as_arrays(self):
        text = subprocess.run([program("benchmarks", "bench-physics"), "--backend", "all",
                               "--scenario", "slide", "--anchoring", "off", "--json"],
                              check=True, capture_output=True, text=True).stdout
        bench = gaitlab.read_bench(text)
        self.assertEqual(bench["backend"], gaitlab.backend_names())
        self.assertEqual(bench["scenario"], ["slide"] * 4)
        self.assertEqual(bench["steps"].dtype, np.float64)
        self.assertTrue(np.all(bench["steps_per_s"] > 0))
        self.assertTrue(np.all(np.isnan(bench["foot_slip_m"])))  # no foot in the slide
        self.assertTrue(np.all(np.isfinite(bench["max_penetration_m"])))


if __name__ == "__main__":
    unittest.main()
