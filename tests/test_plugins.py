"""README, "Extending it": an environment and a teacher defined outside the package, registered, trained
together for 2 chunks; the teacher's metric and the env's evaluation column land in metrics.csv. Nothing
in the package knows either.

The environment is a point on a circle (its angle moved by at most 0.1 rad per step, the goal an angle,
reached within 0.1 of chord length); the teacher repeats the goals Bob failed in the previous iteration,
each with the chance of its one option, ``curriculum.repeat_failures.share``.
"""

import csv
from dataclasses import dataclass

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from flax import struct

from asp_jax import config as C
from asp_jax import curricula, envs, train
from asp_jax.apps import configs
from asp_jax.curricula.base import Teacher
from asp_jax.envs.base import State
from tests._tiny import TINY


class Ring:
    obs_dim = goal_dim = 2  # (cos, sin) of the angle
    action_dim = init_dim = 1

    def __init__(self, success_radius: float = 0.1):
        self.radius = success_radius

    def _state(self, angle, goal, bad=jnp.bool_(False)):
        pos = jnp.stack([jnp.cos(angle[0]), jnp.sin(angle[0])])
        success = self.is_success(pos, goal)
        info = {"goal": goal, "achieved": pos, "angle": angle, "success": success, "nan": bad}
        return State(None, pos, self.compute_reward(pos, goal), success.astype(jnp.float32), {}, info)

    def reset(self, key, init=None, goal=None):
        angle = self.home_init() if init is None else jnp.asarray(init, jnp.float32).reshape(1)
        return self._state(angle, self.sample_goal(key) if goal is None else goal)

    def step(self, state, action):
        return self._state(state.info["angle"] + 0.1 * jnp.clip(action, -1.0, 1.0), state.info["goal"])

    def achieved_goal(self, state):
        return state.obs

    def is_success(self, achieved, desired):
        return jnp.linalg.norm(achieved - desired, axis=-1) < self.radius

    def compute_reward(self, achieved, desired):
        return self.is_success(achieved, desired).astype(jnp.float32)

    def sample_goal(self, key):
        a = jax.random.uniform(key, (), minval=-jnp.pi, maxval=jnp.pi)
        return jnp.stack([jnp.cos(a), jnp.sin(a)])

    def sample_init(self, key):
        return jax.random.uniform(key, (1,), minval=-jnp.pi, maxval=jnp.pi)

    def home_init(self):
        return jnp.zeros((1,), jnp.float32)

    def eval_metrics(self, goals, success):  # the task's own evaluation column: the far side of the ring
        far = goals[:, 0] < 0
        return {"success_far": jnp.sum(success & far) / jnp.maximum(jnp.sum(far), 1)}


envs.register("ring", Ring)


@struct.dataclass
class Failed:
    goals: jax.Array  # [B, goal_dim] last iteration's goals
    failed: jax.Array  # [B] Bob missed them


@dataclass(frozen=True)
class RepeatOptions:  # its config section, curriculum.repeat_failures
    share: float = C.option(1.0, lo=0.0, hi=1.0, doc="chance that a goal Bob failed comes back")


@curricula.register
class RepeatFailures(Teacher):
    name, columns, options = "repeat_failures", ("repeated",), RepeatOptions

    def init(self, key):
        return Failed(jnp.zeros((self.num_envs, self.env.goal_dim)), jnp.zeros((self.num_envs,), bool))

    def propose(self, state, bob, buffer, inits, random_goals, reset_keys, key):
        again = state.failed & (jax.random.uniform(key, state.failed.shape) < self.opts.share)
        goals = jnp.where(again[:, None], state.goals, random_goals)
        return goals, again, goals  # goals, chosen by the teacher, record for learn

    def learn(self, state, record, from_teacher, bob_result, buffer, key):
        return Failed(record, ~bob_result.success), buffer, {"repeated": jnp.mean(from_teacher)}


def test_an_environment_and_a_teacher_from_outside_the_package_train_together(tmp_path):
    cfg = C.from_dict(C.apply_overrides(TINY, {"env.name": "ring", "env.success_radius": 0.1,
                                               "curriculum.name": "repeat_failures",
                                               "curriculum.repeat_failures.share": 1.0}), source="<plugins>")
    assert cfg.curriculum.repeat_failures == RepeatOptions(share=1.0)
    train.run(cfg, tmp_path / "toy", progress_fn=None)
    with open(tmp_path / "toy" / "metrics.csv") as f:
        rows = list(csv.DictReader(f))
    assert [(r["seed"], r["episode"]) for r in rows] == [("0", "8"), ("1", "8"), ("0", "16"), ("1", "16")]
    repeated = np.array([float(r["repeated"]) for r in rows])
    assert np.all((repeated >= 0) & (repeated <= 1)) and repeated.max() > 0  # an untrained Bob fails some goals
    first = np.load(tmp_path / "toy" / "curriculum" / "goals_000000000.npz")
    assert not first["from_alice"][:, :4].any()  # the first iteration: no failure to repeat yet
    cur = np.load(tmp_path / "toy" / "curriculum" / "goals_000000008.npz")
    assert cur["goal"].shape == (2, 8, 2) and cur["from_alice"].any()  # then Bob's failures come back
    np.testing.assert_allclose(np.linalg.norm(cur["goal"], axis=-1), 1.0, rtol=1e-5)  # goals on the ring
    assert "alice_window" not in rows[0]  # ASP's columns are ASP's
    assert all(0.0 <= float(r["eval_success_far"]) <= 1.0 for r in rows)  # the env's evaluation column


def test_a_teachers_section_is_validated_listed_and_refused_under_another_teacher():
    ring = C.apply_overrides(TINY, {"env.name": "ring", "curriculum.name": "repeat_failures"})
    with pytest.raises(C.ConfigError, match=r"curriculum\.repeat_failures\.share = 2\.0: must be >= 0\.0 and <= 1\.0"):
        C.from_dict(C.apply_overrides(ring, {"curriculum.repeat_failures.share": 2.0}))
    with pytest.raises(C.ConfigError, match=r"curriculum\.repeat_failures: options of teacher 'repeat_failures', "
                                             r"but curriculum\.name is 'her'"):
        C.from_dict(C.apply_overrides(ring, {"curriculum.name": "her", "curriculum.repeat_failures.share": 0.5}))
    assert "curriculum.repeat_failures.share" in [row[0] for row in configs.field_docs()]
