"""The UR3e through MuJoCo Playground's MjxEnv interface (optional dependency ``playground``): the adapter
steps exactly as the env it wraps, and Playground's own training wrapper runs it."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

pytest.importorskip("mujoco_playground")

from mujoco_playground import MjxEnv, wrapper  # noqa: E402

from asp_jax.envs.ur3e.playground import UR3ePlayground  # noqa: E402


def test_adapter_steps_as_the_env_it_wraps():
    env = UR3ePlayground()
    assert isinstance(env, MjxEnv) and env.action_size == 5 and env.n_substeps == 10
    assert env.observation_size == env.env.obs_dim + env.env.goal_dim
    key = jax.random.PRNGKey(0)
    s, ours = jax.jit(env.reset)(key), env.env.reset(key)
    actions = jax.random.uniform(jax.random.PRNGKey(1), (5, 5), minval=-1.0, maxval=1.0)
    step, step_ours = jax.jit(env.step), jax.jit(env.env.step)
    for a in actions:
        s, ours = step(s, a), step_ours(ours, a)
        np.testing.assert_array_equal(s.obs, jnp.concatenate([ours.obs, ours.info["goal"]]))
        np.testing.assert_array_equal(s.reward, ours.reward)
    assert float(jnp.abs(s.obs[:5] - env.env.reset(key).obs[:5]).max()) > 1e-3  # the arm moved


def test_playground_training_wrapper_runs_it():
    env = wrapper.wrap_for_brax_training(UR3ePlayground(), episode_length=4, action_repeat=1)
    s = jax.jit(env.reset)(jax.random.split(jax.random.PRNGKey(0), 3))
    s = jax.jit(env.step)(s, jnp.zeros((3, 5)))
    assert s.obs.shape == (3, 19) and s.reward.shape == (3,)
