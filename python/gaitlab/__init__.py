"""gaitlab from Python: one planar robot on every physics engine, as a Gymnasium-style environment.

    import gaitlab
    env = gaitlab.Env(robot="robots/models/humanoid.toml", backend="mujoco")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Everything per step runs in C++ (python/env.h) on gaitlab's one episode loop, with the GIL
released; see python/README.md for the observations, actions and rewards.
"""

from gaitlab import _core
from gaitlab._core import backend_names
from gaitlab.spaces import Box
from gaitlab.env import Env, VectorEnv
from gaitlab.results import (Controller, read_bench, read_config, read_log, read_run,
                             read_trajectory)
from gaitlab import registration

SOURCE_DIR = _core.source_dir
registration.register_all()

__all__ = ["Env", "VectorEnv", "Box", "Controller", "backend_names", "read_bench", "read_config",
           "read_log", "read_run", "read_trajectory", "SOURCE_DIR"]
