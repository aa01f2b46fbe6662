"""Box: an observation or action space as shape and bounds.

When the gymnasium package is importable, Env's spaces are real gymnasium.spaces.Box objects;
without it, this class, with the same fields and methods a learner reads (shape, dtype, low,
high, sample, contains, seed).
"""

import numpy as np

try:
    import gymnasium  # noqa: F401
    from gymnasium.spaces import Box as _GymBox
except ImportError:
    _GymBox = None


class _Box:
    """Values of `shape` between `low` and `high` (arrays, or scalars broadcast)."""

    def __init__(self, low, high, shape, dtype=np.float64, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """Uniform in the bounds where they are finite, normal where they are not."""
        finite = np.isfinite(self.low) & np.isfinite(self.high)
        out = self.np_random.normal(size=self.shape)
        u = self.np_random.uniform(size=self.shape)
        out[finite] = self.low[finite] + u[finite] * (self.high[finite] - self.low[finite])
        return out.astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def Box(low, high, shape, dtype=np.float64, seed=None):
    """gymnasium.spaces.Box when gymnasium is importable, gaitlab's own Box otherwise."""
    if _GymBox is not None:
        return _GymBox(low=low, high=high, shape=shape, dtype=dtype, seed=seed)
    return _Box(low, high, shape, dtype, seed)
