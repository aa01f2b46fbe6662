"""Gymnasium ids for gaitlab's robots on every engine: gaitlab/Humanoid-box2d-v0,
gaitlab/Wheel-mujoco-v0, ... Registered only when the gymnasium package is importable;
without it this does nothing (gaitlab.Env works alone)."""

import os

from gaitlab import _core

ROBOTS = {"Humanoid": "robots/models/humanoid.toml", "Wheel": "robots/models/wheel.toml"}


def env_ids():
    """Every id registered (or that would be, with gymnasium)."""
    return [f"gaitlab/{name}-{backend}-v0" for name in ROBOTS for backend in _core.backend_names()]


def register_all():
    try:
        import gymnasium
    except ImportError:
        return False
    for name, robot in ROBOTS.items():
        for backend in _core.backend_names():
            env_id = f"gaitlab/{name}-{backend}-v0"
            if env_id in gymnasium.registry:
                continue
            gymnasium.register(id=env_id, entry_point="gaitlab.env:Env",
                               kwargs={"robot": os.path.join(_core.source_dir, robot),
                                       "backend": backend})
    return True
