"""Bob's evaluation (asp_jax/evaluate.py): the action-change measure of shaky motion, on hand-computed cases."""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax.envs.pointmass import PointMass
from asp_jax.evaluate import eval_key, evaluate_bob


def _eval(policy, horizon=12, n_goals=3):
    env = PointMass(dim=1)
    return evaluate_bob(env, policy, eval_key(0, 0), n_goals, horizon)


def test_constant_policy_has_no_action_change():
    out = _eval(lambda o: jnp.full((1,), 0.3))
    assert float(out["action_change"]) == 0.0


def test_alternating_policy_changes_by_two_each_step():
    # From the origin: +1 (to +0.05), then -1 (back to 0), ... ; every consecutive pair differs by 2 in policy
    # units. Goals far from [0, 0.05] are never reached, so every episode runs all 12 steps.
    env = PointMass(dim=1)
    policy = lambda o: jnp.where(o[:1] <= 0.0, 1.0, -1.0)
    out = evaluate_bob(env, policy, eval_key(0, 0), 8, 12)
    far = np.abs(np.asarray(out["goals"])[:, 0] - 0.025) > 0.1
    assert far.all(), "these goals must be away from the two positions the policy visits"
    assert float(out["success"]) == 0.0
    assert float(out["action_change"]) == pytest.approx(2.0)


def test_action_change_excludes_steps_after_the_goal_is_reached():
    # Moves towards the goal at full speed (a constant action until success); within the success radius it
    # would reverse. The steps after success are not part of the episode, so the change stays 0.
    def policy(o):
        towards = jnp.where(o[1:] > o[:1], 1.0, -1.0)
        return jnp.where(jnp.abs(o[1:] - o[:1]) < 0.05, -towards, towards)

    out = _eval(policy, horizon=60, n_goals=6)
    assert float(out["success"]) == 1.0
    assert float(out["action_change"]) == 0.0
