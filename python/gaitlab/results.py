"""Reading gaitlab's results from Python: controller files (run them), run folders (config and
log), trajectory files, bench-physics JSON. Where gaitlab has a C++ reader (controllers,
trajectories, configs) it is the one used, with its checks and messages; logs are CSV and
bench-physics' output is JSON, read with Python's own readers."""

import csv
import json
import os
import tomllib

import numpy as np

from gaitlab import _core


class Controller:
    """A controller file (evolved network, Q-network or Q-tree policy) for the robot it was made
    for, checked as simulate checks it (wrong robot: ValueError naming both hashes)."""

    def __init__(self, path, robot):
        self._core = _core.Controller(os.fspath(path), os.fspath(robot))
        self.path = os.fspath(path)
        self.robot = os.fspath(robot)

    kind = property(lambda self: self._core.kind)
    robot_name = property(lambda self: self._core.robot_name)
    layers = property(lambda self: self._core.layers)
    weights = property(lambda self: self._core.weights)
    mirrored = property(lambda self: self._core.mirrored)
    features = property(lambda self: self._core.features)

    def run(self, backend="mujoco", seconds=10.0, **options):
        """One episode on `backend` (the options of Env: anchoring, terrain_amplitude, noise,
        seed, ...). Returns {"time": (T+1,), "bodies": (T+1, B, 6) x, y, angle, vx, vy, omega,
        "body_names", "steps", "failed", "error"}; row 0 is the state after the reset."""
        return self._core.run(backend=backend, seconds=seconds, **options)


def read_trajectory(path):
    """A trajectory file (simulate --trajectory), read by render's reader: the header's fields,
    "time" (T,) and "bodies" (T, B, 6)."""
    return _core.read_trajectory(os.fspath(path))


def read_config(path):
    """An evolve or learn config as a dict, checked first by that program's own parser (a bad
    value raises ValueError with its message: file, line, column). "program" says which."""
    program = _core.check_config(os.fspath(path))
    with open(path, "rb") as f:
        config = tomllib.load(f)
    config["program"] = program
    return config


def read_log(path):
    """A run folder's CSV log: a dict of numpy arrays, one per column (text columns as str)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty log (no header)")
    header, body = rows[0], [r for r in rows[1:] if len(r) == len(rows[0])]
    columns = {}
    for i, name in enumerate(header):
        values = [r[i] for r in body]
        try:
            columns[name] = np.array([float(v) for v in values])
        except ValueError:
            columns[name] = np.array(values)
    return columns


def read_run(folder):
    """An evolve or learn run folder: {"config": dict, "log": dict of arrays, "controllers":
    {name: path}, "robot": path of the run's robot copy or None}."""
    folder = os.fspath(folder)
    config_path = os.path.join(folder, "config.toml")
    if not os.path.isfile(config_path):
        raise ValueError(f"{folder}: not a run folder (no config.toml)")
    run = {"config": read_config(config_path), "log": read_log(os.path.join(folder, "log.csv"))}
    run["controllers"] = {name[: -len(".controller.toml")]: os.path.join(folder, name)
                          for name in sorted(os.listdir(folder))
                          if name.endswith(".controller.toml")}
    robot = os.path.join(folder, "robot.toml")
    run["robot"] = robot if os.path.isfile(robot) else None
    return run


def read_bench(source):
    """bench-physics --json output (a path, or the text): {"rows": the list of objects,
    "backend", "scenario", "anchoring" (lists), and each metric and timing as a numpy array
    (NaN where a metric does not apply)}."""
    text = source
    if not source.lstrip().startswith("["):
        with open(source) as f:
            text = f.read()
    rows = json.loads(text)
    out = {"rows": rows}
    for key in ("backend", "scenario", "anchoring"):
        out[key] = [r.get(key) for r in rows]
    numeric = {k for r in rows for k, v in r.items() if isinstance(v, (int, float))
               and not isinstance(v, bool)}
    for key in sorted(numeric):
        out[key] = np.array([float(r.get(key, np.nan)) for r in rows])
    metrics = sorted({k for r in rows for k in r.get("metrics", {})})
    for key in metrics:
        out[key] = np.array([np.nan if r["metrics"].get(key) is None else float(r["metrics"][key])
                             for r in rows])
    return out
