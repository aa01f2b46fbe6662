"""gaitlab.VectorEnv: n worlds on threads equal n single Envs, autoreset, checks."""

import os
import unittest

import numpy as np

import gaitlab

HUMANOID = os.path.join(gaitlab.SOURCE_DIR, "robots/models/humanoid.toml")


class VectorEqualsSingles(unittest.TestCase):
    def test_equals_n_single_envs_through_an_autoreset(self):
        n, steps = 3, 40
        options = dict(robot=HUMANOID, backend="box2d", seconds=0.25, pose_noise=0.02,
                       state_noise=0.01)
        vec = gaitlab.VectorEnv(n, threads=2, seed=7, **options)
        singles = [gaitlab.Env(seed=7 + i, **options) for i in range(n)]
        rng = np.random.default_rng(0)
        obs, _ = vec.reset()
        np.testing.assert_array_equal(obs, np.array([e.reset()[0] for e in singles]))
        ended = [False] * n
        resets = 0
        for _ in range(steps):
            actions = np.clip(0.5 + 0.1 * rng.standard_normal((n, 26)), 0, 1)
            obs, rewards, term, trunc, _ = vec.step(actions)
            for i, env in enumerate(singles):
                if ended[i]:  # next-step autoreset: the action is ignored
                    o, r, t, u = env.reset()[0], 0.0, False, False
                    resets += 1
                else:
                    o, r, t, u, _ = env.step(actions[i])
                np.testing.assert_array_equal(obs[i], o)
                self.assertEqual((rewards[i], term[i], trunc[i]), (r, t, u))
                ended[i] = t or u
        self.assertGreaterEqual(resets, n)  # 15 steps an episode: every env was reset

    def test_thread_count_does_not_change_the_bits(self):
        runs = []
        for threads in (1, 2):
            vec = gaitlab.VectorEnv(4, threads=threads, robot=HUMANOID, backend="mujoco", seed=1,
                                    pose_noise=0.02)
            vec.reset()
            runs.append(vec.step(np.full((4, 26), 0.5))[0])
        np.testing.assert_array_equal(runs[0], runs[1])


class VectorChecks(unittest.TestCase):
    def test_a_nan_anywhere_moves_no_world(self):
        vec = gaitlab.VectorEnv(2, robot=HUMANOID, backend="box2d")
        first, _ = vec.reset(seed=0)
        actions = np.full((2, 26), 0.5)
        actions[1, 4] = np.inf
        with self.assertRaisesRegex(ValueError, r"^action\[4\] is inf: actions must be finite$"):
            vec.step(actions)
        again = gaitlab.VectorEnv(2, robot=HUMANOID, backend="box2d")
        again.reset(seed=0)
        np.testing.assert_array_equal(vec.step(np.full((2, 26), 0.5))[0],
                                      again.step(np.full((2, 26), 0.5))[0])

    def test_shapes_and_counts(self):
        with self.assertRaisesRegex(ValueError, r"^the actions must be an array of shape \(2, 26\)$"):
            vec = gaitlab.VectorEnv(2, robot=HUMANOID, backend="box2d")
            vec.reset()
            vec.step(np.full(26, 0.5))
        with self.assertRaisesRegex(ValueError, r"^VectorEnv: n must be at least 1, not 0$"):
            gaitlab.VectorEnv(0, threads=1, robot=HUMANOID)
        with self.assertRaisesRegex(ValueError, r"^VectorEnv: threads must be in \[1, n = 2\], not 3$"):
            gaitlab.VectorEnv(2, threads=3, robot=HUMANOID)


if __name__ == "__main__":
    unittest.main()
