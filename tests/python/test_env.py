"""gaitlab.Env: the same bits as the C++ episode loop on every engine, seeds, checks."""

import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import gaitlab

HUMANOID = os.path.join(gaitlab.SOURCE_DIR, "robots/models/humanoid.toml")
WHEEL = os.path.join(gaitlab.SOURCE_DIR, "robots/models/wheel.toml")
ROLLOUT = os.environ.get("GAITLAB_ROLLOUT")
BACKENDS = gaitlab.backend_names()


def random_actions(steps, size, seed):
    # Near the standing outputs (0.5), so that the humanoid moves without falling at once.
    return np.clip(0.5 + 0.15 * np.random.default_rng(seed).standard_normal((steps, size)), 0, 1)


def python_rollout(env, actions, seed):
    obs, _ = env.reset(seed=seed)
    seen, rewards = [obs], []
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        seen.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(seen), np.array(rewards)


def cpp_rollout(robot, backend, features, seed, actions, noise=(0, 0, 0, 0), anchoring=False,
                amplitude=0.0):
    with tempfile.TemporaryDirectory() as d:
        a_path, o_path = os.path.join(d, "a.bin"), os.path.join(d, "o.bin")
        np.ascontiguousarray(actions, dtype=np.float64).tofile(a_path)
        subprocess.run([ROLLOUT, robot, backend, features, str(seed), a_path, o_path,
                        *map(str, noise), "1" if anchoring else "0", repr(amplitude)],
                       check=True)
        return np.fromfile(o_path, dtype=np.float64)


@unittest.skipUnless(ROLLOUT, "GAITLAB_ROLLOUT (the C++ rollout program) is not set")
class SameBitsAsCpp(unittest.TestCase):
    """Python's observations and rewards are the C++ episode loop's, bit for bit."""

    def check(self, backend, noise=(0, 0, 0, 0), anchoring=False, amplitude=0.0, steps=90):
        env = gaitlab.Env(robot=HUMANOID, backend=backend, anchoring=anchoring,
                          terrain_amplitude=amplitude, state_noise=noise[0],
                          feature_noise=noise[1], torque_noise=noise[2], pose_noise=noise[3],
                          end_on_fall=False, seconds=steps / 60)
        actions = random_actions(steps, env.action_space.shape[0], seed=3)
        seen, rewards = python_rollout(env, actions, seed=11)
        self.assertEqual(len(rewards), steps)
        cpp = cpp_rollout(HUMANOID, backend, "seed26", 11, actions, noise, anchoring, amplitude)
        n = env.observation_space.shape[0]
        cpp_seen, cpp_rewards = cpp[: steps * n].reshape(steps, n), cpp[steps * n:]
        # The C++ policy saw observations 0 .. steps-1; the last one Python got is after the end.
        np.testing.assert_array_equal(seen[:steps], cpp_seen)
        np.testing.assert_array_equal(rewards, cpp_rewards)
        self.assertFalse(np.array_equal(seen[0], seen[-1]))  # the robot moved

    def test_every_engine(self):
        for backend in BACKENDS:
            with self.subTest(backend=backend):
                self.check(backend)

    def test_every_engine_with_noise_anchoring_and_terrain(self):
        for backend in BACKENDS:
            with self.subTest(backend=backend):
                self.check(backend, noise=(0.01, 0.01, 0.5, 0.01), anchoring=True, amplitude=0.02)


class Seeds(unittest.TestCase):
    def test_reset_with_a_seed_is_reproducible(self):
        env = gaitlab.Env(robot=HUMANOID, backend="box2d", state_noise=0.01, pose_noise=0.02)
        actions = random_actions(30, env.action_space.shape[0], seed=1)
        a, ra = python_rollout(env, actions, seed=5)
        python_rollout(env, actions, seed=6)
        b, rb = python_rollout(env, actions, seed=5)
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(ra, rb)
        c, _ = python_rollout(env, actions, seed=6)
        self.assertFalse(np.array_equal(a, c))

    def test_seedless_resets_follow_the_constructor_seed(self):
        one = gaitlab.Env(robot=HUMANOID, backend="box2d", pose_noise=0.02, seed=9)
        two = gaitlab.Env(robot=HUMANOID, backend="box2d", pose_noise=0.02, seed=9)
        for _ in range(3):
            (a, ia), (b, ib) = one.reset(), two.reset()
            np.testing.assert_array_equal(a, b)
            self.assertEqual(ia["seed"], ib["seed"])
        self.assertEqual(one.reset(seed=9)[1]["seed"], 9)


class Api(unittest.TestCase):
    def test_spaces_and_step_tuple(self):
        env = gaitlab.Env(robot=HUMANOID, backend="mujoco")
        self.assertEqual(env.observation_space.shape, (26,))
        self.assertEqual(env.action_space.shape, (26,))
        self.assertEqual(float(env.action_space.low.min()), 0.0)
        self.assertEqual(float(env.action_space.high.max()), 1.0)
        obs, info = env.reset(seed=0)
        self.assertEqual(obs.dtype, np.float64)
        self.assertIn("min_x", info)
        out = env.step(env.action_space.sample())
        self.assertEqual(len(out), 5)
        self.assertIsInstance(out[1], float)
        self.assertEqual(len(env.feature_names), 26)

    def test_truncated_at_the_episode_end_and_step_after_raises(self):
        env = gaitlab.Env(robot=HUMANOID, backend="box2d", seconds=0.5)
        env.reset()
        flags = [env.step(np.full(26, 0.5))[2:4] for _ in range(30)]
        self.assertEqual(flags[-1], (False, True))
        self.assertTrue(all(f == (False, False) for f in flags[:-1]))
        with self.assertRaisesRegex(RuntimeError, r"^step\(\) after the episode ended"):
            env.step(np.full(26, 0.5))

    def test_a_fall_terminates_with_the_penalty(self):
        env = gaitlab.Env(robot=HUMANOID, backend="box2d")
        env.reset()
        for _ in range(600):  # no stiffness: the humanoid collapses
            obs, reward, terminated, truncated, info = env.step(np.zeros(26))
            if terminated:
                break
        self.assertTrue(terminated)
        self.assertTrue(info["head_low"])
        self.assertLess(reward, -0.5)

    def test_a_blow_up_terminates_with_the_engines_message(self):
        # One substep per control step and stiff springs switching: MuJoCo blows up at 0.18 s.
        with tempfile.TemporaryDirectory() as d:
            robot = os.path.join(d, "humanoid-1-substep.toml")
            with open(HUMANOID) as f, open(robot, "w") as out:
                out.write(f.read() + "\n[world]\nsubsteps = 1\n")
            env = gaitlab.Env(robot=robot, backend="mujoco", end_on_fall=False)
        env.reset()
        action = np.ones(26)
        for k in range(300):
            action[1::2] = (k // 5) % 2
            obs, reward, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        self.assertEqual((terminated, truncated, reward), (True, False, 0.0))
        self.assertRegex(info["error"], r"^backend mujoco: body '\w+' moves at .* the simulation "
                                        r"blew up$")
        with self.assertRaisesRegex(RuntimeError, r"^step\(\) after the episode ended"):
            env.step(action)

    def test_rest_angle_actions(self):
        env = gaitlab.Env(robot=HUMANOID, backend="box2d", action="rest_angles", stiffness=0.5)
        self.assertEqual(env.action_space.shape, (13,))
        env.reset()
        self.assertEqual(env.step(np.full(13, 0.5))[0].shape, (26,))

    def test_wheel_reads_its_bodies(self):
        env = gaitlab.Env(robot=WHEEL, backend="ode")
        obs, _ = env.reset()
        self.assertEqual(obs.shape, env.observation_space.shape)
        self.assertEqual(env.action_space.shape, (2,))

    def test_render_is_the_frame_renderer_picture(self):
        env = gaitlab.Env(robot=HUMANOID, backend="bullet", render_mode="rgb_array",
                          render_width=320, render_height=180)
        env.reset()
        img = env.render()
        self.assertEqual((img.shape, img.dtype), ((180, 320, 3), np.uint8))
        sky = np.array([round(0.94 * 255), round(0.95 * 255), round(0.97 * 255)])
        self.assertTrue(np.all(np.abs(img[0, 0].astype(int) - sky) <= 1))  # sky colour top-left
        self.assertGreater(len(np.unique(img.reshape(-1, 3), axis=0)), 10)  # robot and ground

    def test_close(self):
        env = gaitlab.Env(robot=HUMANOID, backend="box2d")
        env.reset()
        env.close()
        with self.assertRaisesRegex(RuntimeError, "^the environment is closed$"):
            env.step(np.full(26, 0.5))


class BadArguments(unittest.TestCase):
    def test_nan_action_raises_before_the_engine(self):
        env = gaitlab.Env(robot=HUMANOID, backend="mujoco")
        obs0, _ = env.reset(seed=0)
        action = np.full(26, 0.5)
        action[3] = np.nan
        with self.assertRaisesRegex(ValueError, r"^action\[3\] is nan: actions must be finite$"):
            env.step(action)
        self.assertEqual(env._core.steps, 0)  # nothing reached the engine
        fresh = gaitlab.Env(robot=HUMANOID, backend="mujoco")
        fresh.reset(seed=0)
        np.testing.assert_array_equal(env.step(np.full(26, 0.5))[0],
                                      fresh.step(np.full(26, 0.5))[0])

    def test_wrong_action_size(self):
        env = gaitlab.Env(robot=HUMANOID, backend="box2d")
        env.reset()
        with self.assertRaisesRegex(
                ValueError, r"^the action has 3 values; robot 'humanoid' takes 26 \(a stiffness "
                            r"and a rest angle per joint\)$"):
            env.step(np.zeros(3))
        with self.assertRaisesRegex(ValueError, "one-dimensional"):
            env.step(np.zeros((2, 13)))

    def test_malformed_robot_file_names_file_and_line(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.toml")
            with open(path, "w") as f:
                f.write('name = "x"\n[[bodies]]\nname = \n')
            with self.assertRaisesRegex(ValueError, "^" + path.replace(".", r"\.") + r":3:"):
                gaitlab.Env(robot=path, backend="box2d")

    def test_missing_robot_file(self):
        with self.assertRaisesRegex(ValueError, r"^/nonexistent\.toml:1:1: file: cannot open "):
            gaitlab.Env(robot="/nonexistent.toml", backend="box2d")

    def test_unknown_backend_lists_the_known_ones(self):
        with self.assertRaisesRegex(
                ValueError, r"^unknown backend 'physx' \(known: box2d, ode, bullet, mujoco\)$"):
            gaitlab.Env(robot=HUMANOID, backend="physx")

    def test_bad_options(self):
        cases = {
            "features": ("walk", r"^features: 'walk' is not one of seed26, seed26_terrain, bodies$"),
            "action": ("torque", r"^action: 'torque' is not one of outputs, rest_angles$"),
            "state_noise": (-1.0, r"^state_noise must be a finite number >= 0, not -1$"),
            "seconds": (0.001, r"^an episode of 0\.001 s is shorter than one control step"),
            "terrain_amplitude": (-0.1, r"^terrain amplitude must be between 0 and 10 m$"),
            "engine_options": (["ode.solver=magic"], r'^engine_options: ode: solver: expected one '
                                                     r'of "worldstep" or "quickstep", got "magic"$'),
        }
        for key, (value, message) in cases.items():
            with self.subTest(key=key):
                with self.assertRaisesRegex(ValueError, message):
                    gaitlab.Env(robot=HUMANOID, backend="box2d", **{key: value})
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'gravity'"):
            gaitlab.Env(robot=HUMANOID, backend="box2d", gravity=1)
        with self.assertRaisesRegex(ValueError, "render_mode"):
            gaitlab.Env(robot=HUMANOID, backend="box2d", render_mode="human")

    def test_seed26_on_the_wheel_names_the_missing_role(self):
        with self.assertRaisesRegex(ValueError, r"^robot 'wheel' \(.*wheel\.toml\): feature set "
                                                r"'seed26' needs a body with role 'head'"):
            gaitlab.Env(robot=WHEEL, backend="box2d", features="seed26")


class Gymnasium(unittest.TestCase):
    def test_without_gymnasium_the_ids_are_named_and_nothing_breaks(self):
        try:
            import gymnasium
        except ImportError:
            gymnasium = None
        ids = gaitlab.registration.env_ids()
        self.assertIn("gaitlab/Humanoid-box2d-v0", ids)
        self.assertIn("gaitlab/Wheel-mujoco-v0", ids)
        self.assertEqual(gaitlab.registration.register_all(), gymnasium is not None)
        if gymnasium is not None:
            env = gymnasium.make("gaitlab/Humanoid-box2d-v0")
            env.reset(seed=0)
            self.assertIsInstance(env.observation_space, gymnasium.spaces.Box)


# A stand-in for gymnasium with the few names gaitlab uses (the real package is not a Debian
# package of this machine): what gaitlab registers and builds when gymnasium is importable.
GYMNASIUM_STUB = """
registry = {}
class Env:
    pass
def register(id, entry_point, kwargs):
    registry[id] = (entry_point, kwargs)
"""
GYMNASIUM_SPACES_STUB = """
class Box:
    def __init__(self, low, high, shape, dtype, seed):
        self.low, self.high, self.shape, self.dtype = low, high, shape, dtype
"""
WITH_STUB = """
import importlib, gymnasium, gaitlab
ids = sorted(gymnasium.registry)
assert ids == sorted(gaitlab.registration.env_ids()), ids
entry, kwargs = gymnasium.registry["gaitlab/Humanoid-ode-v0"]
module, name = entry.split(":")
env = getattr(importlib.import_module(module), name)(**kwargs)
assert isinstance(env, gymnasium.Env)
assert isinstance(env.action_space, gymnasium.spaces.Box)
assert env.action_space.shape == (26,) and kwargs["backend"] == "ode"
print(len(ids), env.reset(seed=0)[0].shape)
"""


class GymnasiumStandIn(unittest.TestCase):
    def test_registration_and_spaces_when_gymnasium_is_importable(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "gymnasium"))
            with open(os.path.join(d, "gymnasium", "__init__.py"), "w") as f:
                f.write(GYMNASIUM_STUB)
            with open(os.path.join(d, "gymnasium", "spaces.py"), "w") as f:
                f.write(GYMNASIUM_SPACES_STUB)
            env = dict(os.environ, PYTHONPATH=d + os.pathsep + os.environ.get("PYTHONPATH", ""))
            out = subprocess.run([sys.executable, "-c", WITH_STUB], env=env, check=True,
                                 capture_output=True, text=True).stdout
        self.assertEqual(out.strip(), f"{2 * len(BACKENDS)} (26,)")


if __name__ == "__main__":
    unittest.main()
