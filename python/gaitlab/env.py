"""Env and VectorEnv: gaitlab's C++ environment (python/env.h) with Gymnasium's interface."""

import os

import numpy as np

from gaitlab import _core
from gaitlab.spaces import Box

try:
    import gymnasium
    _Base = gymnasium.Env
except ImportError:
    _Base = object

DEFAULT_ROBOT = os.path.join(_core.source_dir, "robots/models/humanoid.toml")


class Env(_Base):
    """One robot in one engine's world, a control step per step() (60 Hz by default).

    Options (keywords, all checked; a bad one raises ValueError with gaitlab's message):
      robot              robot file (TOML), default the shipped humanoid
      backend            "box2d", "ode", "bullet" or "mujoco"
      anchoring          foot anchoring on/off
      terrain_amplitude, terrain_seed   the fractal terrain (0: flat ground)
      engine_options     ["ENGINE.KEY=VALUE", ...] as --engine-option
      seed               the first episode's seed (noise), then splitmix64 of it, ...
      seconds            episode length (truncated after it), default 20
      state_noise, feature_noise, torque_noise, pose_noise, stride   as evolve's [episode]
      features           "seed26", "seed26_terrain" or "bodies" (default: seed26 when the
                         robot has head and feet, bodies otherwise); clock_period as [network]
      action             "outputs": 2 per joint in [0, 1] (stiffness, rest angle), a
                         Controller's outputs; "rest_angles": 1 per joint at fixed `stiffness`
      fall_penalty, end_on_fall   the reward (the Q-learners'): the change of the least x of
                         any body, minus fall_penalty per step with the head low
      render_mode        None or "rgb_array"; render_width, render_height (pixels)
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 60}

    def __init__(self, robot=DEFAULT_ROBOT, backend="mujoco", render_mode=None, **options):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: '{render_mode}' is not one of None, rgb_array")
        self._core = _core.Env(robot=os.fspath(robot), backend=backend, **options)
        self.render_mode = render_mode
        self.backend = backend
        self.metadata = dict(Env.metadata, render_fps=round(1.0 / self._core.control_dt))
        self.observation_space = Box(-np.inf, np.inf, (self._core.observation_size,))
        self.action_space = Box(0.0, 1.0, (self._core.action_size,))
        # The C++ methods themselves, so a step costs no Python frame of its own.
        self.step = self._core.step
        self.render = self._core.render

    def reset(self, *, seed=None, options=None):
        """A fresh world; returns (observation, info). `options` is accepted and unused."""
        return self._core.reset(seed)

    def close(self):
        self._core.close()

    @property
    def feature_names(self):
        return self._core.feature_names

    @property
    def unwrapped(self):
        return self

    def body_states(self):
        """The bodies now: {"bodies": (1, B, 6) x, y, angle, vx, vy, omega, "body_names": ...}."""
        return self._core.body_states()

    def __repr__(self):
        return f"gaitlab.Env({self._core.robot_name}, {self.backend})"


class VectorEnv:
    """n Envs of the same options stepped together on `threads` threads (default min(n, 2)).

    step(actions) takes an (n, action size) array and returns arrays: observations (n, obs
    size), rewards, terminated, truncated, and an info dict. An env whose episode ended is
    reset at the next step (its action then ignored): Gymnasium's next-step autoreset. Env i's
    seeds are those of Env(seed=seed + i): VectorEnv(n) equals n single Envs.
    """

    def __init__(self, n, threads=None, robot=DEFAULT_ROBOT, backend="mujoco", **options):
        threads = min(n, 2) if threads is None else threads
        self._core = _core.VectorEnv(n, threads, robot=os.fspath(robot), backend=backend,
                                     **options)
        self.num_envs = n
        self.single_observation_space = Box(-np.inf, np.inf, (self._core.observation_size,))
        self.single_action_space = Box(0.0, 1.0, (self._core.action_size,))
        self.observation_space = Box(-np.inf, np.inf, (n, self._core.observation_size))
        self.action_space = Box(0.0, 1.0, (n, self._core.action_size))
        self.step = self._core.step

    def reset(self, *, seed=None, options=None):
        return self._core.reset(seed)

    def close(self):
        pass
