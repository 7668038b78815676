"""Point mass (thesis §4.1.2): dynamics, bounds, termination, reward, vmap == loop."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax import envs
from asp_jax.envs.base import GoalEnv


@pytest.fixture(params=[1, 2])
def env(request):
    return envs.make("pointmass", dim=request.param)


def test_protocol_and_dims(env):
    assert isinstance(env, GoalEnv)
    assert env.obs_dim == env.goal_dim == env.action_dim == env.dim


def test_origin_init_and_goal_in_bounds(env):
    key = jax.random.PRNGKey(0)
    s = env.reset(key)
    np.testing.assert_array_equal(np.asarray(s.obs), np.zeros(env.dim))
    goals = jax.vmap(env.sample_goal)(jax.random.split(key, 1000))
    assert goals.shape == (1000, env.dim)
    assert float(goals.min()) >= -1.5 and float(goals.max()) <= 1.5
    # goals cover the space, not a corner of it
    assert float(goals.min()) < -1.3 and float(goals.max()) > 1.3


def test_random_init_in_bounds():
    env = envs.make("pointmass", dim=2, init="random")
    s = jax.vmap(env.reset)(jax.random.split(jax.random.PRNGKey(1), 500))
    assert float(jnp.abs(s.obs).max()) <= 1.5
    assert float(jnp.abs(s.obs).mean()) > 0.5  # not the origin


def test_step_scales_and_clips_actions(env):
    s = env.reset(jax.random.PRNGKey(0), goal=jnp.full((env.dim,), 1.0))
    s1 = env.step(s, jnp.full((env.dim,), 1.0))
    np.testing.assert_allclose(np.asarray(s1.obs), np.full(env.dim, 0.05), rtol=1e-6)
    s2 = env.step(s1, jnp.full((env.dim,), -7.0))  # clipped to -1 -> -0.05
    np.testing.assert_allclose(np.asarray(s2.obs), np.zeros(env.dim), atol=1e-7)


def test_state_bounds(env):
    s = env.reset(jax.random.PRNGKey(0), init=jnp.full((env.dim,), 1.49), goal=jnp.zeros(env.dim))
    for _ in range(3):
        s = env.step(s, jnp.ones(env.dim))
    np.testing.assert_allclose(np.asarray(s.obs), np.full(env.dim, 1.5))


def test_reward_and_termination(env):
    goal = jnp.full((env.dim,), 0.1)
    s = env.reset(jax.random.PRNGKey(0), goal=goal)
    assert float(s.reward) == 0.0 and not bool(s.done)
    s = env.step(s, jnp.ones(env.dim))  # at 0.05 per axis; distance 0.05*sqrt(dim) >= 0.05
    assert float(s.reward) == 0.0 and not bool(s.done)
    s = env.step(s, jnp.ones(env.dim))  # at the goal
    assert float(s.reward) == 1.0 and bool(s.done) and bool(s.info["success"])


def test_compute_reward_vectorised(env):
    achieved = jnp.zeros((4, 3, env.dim))
    desired = jnp.zeros((4, 3, env.dim)).at[0].set(1.0).at[1].set(0.049 / np.sqrt(env.dim))
    r = env.compute_reward(achieved, desired)
    assert r.shape == (4, 3)
    np.testing.assert_array_equal(np.asarray(r[0]), 0.0)
    np.testing.assert_array_equal(np.asarray(r[1:]), 1.0)


def test_nan_action_is_flagged_not_propagated(env):
    s = env.reset(jax.random.PRNGKey(0), goal=jnp.ones(env.dim))
    s = env.step(s, jnp.full((env.dim,), jnp.nan))
    assert bool(s.done) and bool(s.info["nan"])
    assert bool(jnp.all(jnp.isfinite(s.obs)))
    assert float(s.reward) == 0.0


def test_wrong_action_shape_fails_early(env):
    s = env.reset(jax.random.PRNGKey(0))
    with pytest.raises(ValueError, match="trailing shape"):
        env.step(s, jnp.zeros(env.dim + 1))


def test_vmap_equals_python_loop():
    env = envs.make("pointmass", dim=2, init="random")
    keys = jax.random.split(jax.random.PRNGKey(3), 8)
    actions = jax.random.uniform(jax.random.PRNGKey(4), (8, 5, 2), minval=-1.5, maxval=1.5)

    def rollout(key, acts):
        s = env.reset(key)

        def body(s, a):
            s = env.step(s, a)
            return s, (s.obs, s.reward, s.done)

        return jax.lax.scan(body, s, acts)[1]

    batched = jax.jit(jax.vmap(rollout))(keys, actions)
    for i in range(8):
        single = rollout(keys[i], actions[i])
        for b, s in zip(batched, single):
            np.testing.assert_allclose(np.asarray(b[i]), np.asarray(s), rtol=1e-6)


def test_registry_errors():
    with pytest.raises(ValueError, match="unknown env 'nope'"):
        envs.make("nope")
    with pytest.raises(ValueError, match="no option 'radius'"):
        envs.make("pointmass", radius=2)
    with pytest.raises(ValueError, match="dim must be 1 or 2"):
        envs.make("pointmass", dim=3)
    assert "pointmass" in envs.names()
