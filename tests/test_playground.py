"""The goal envs through MuJoCo Playground's MjxEnv interface (optional dependency ``playground``): the
adapter steps exactly as the env it wraps, Playground's own training wrapper runs it, and Brax's PPO and
SAC train on it under ``asp_jax.apps.brax_compat``'s shims."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

pytest.importorskip("mujoco_playground")

from mujoco_playground import MjxEnv, wrapper  # noqa: E402

from asp_jax.apps import brax_compat  # noqa: E402
from asp_jax.apps.playground import (
    PlaygroundAdapter,  # noqa: E402
    UR3ePlayground,  # noqa: E402
)
from asp_jax.envs.pointmass import PointMass  # noqa: E402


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


def test_config_overrides_reach_the_env():
    env = UR3ePlayground(config_overrides={"reward": "dense", "init": "random"})
    assert (env.env.reward_type, env.env.init) == ("dense", "random")


def _check(env, result, calls, n_calls, metric):
    """Finite params, ``n_calls`` progress reports with a finite ``metric``, a greedy action in [-1, 1]."""
    make_policy, params, _ = result
    assert all(np.all(np.isfinite(x)) for x in jax.tree.leaves(params))
    assert len(calls) == n_calls and calls[-1][0] > 0 and np.isfinite(float(calls[-1][1][metric]))
    a, _ = make_policy(params, deterministic=True)(jnp.zeros(env.observation_size), jax.random.PRNGKey(0))
    assert a.shape == (env.action_size,) and bool(jnp.all(jnp.abs(a) <= 1.0))
    assert "device_put_replicated" not in vars(jax)


def test_brax_ppo_trains_on_the_dense_ur3e():
    """Two PPO epochs (one update each) of 4 envs x 8 steps; Brax's evaluator off (its compile would double
    the test's cost), so progress_fn gets the training metrics of each epoch."""
    env = UR3ePlayground(config_overrides={"reward": "dense"})
    calls = []
    result = brax_compat.train_ppo(
        env, num_timesteps=2 * 4 * 8 * 2, num_envs=4, episode_length=8, unroll_length=8, batch_size=4,
        num_minibatches=2, num_updates_per_batch=1, num_evals=3, run_evals=False,
        progress_fn=lambda step, metrics: calls.append((step, metrics)))
    _check(env, result, calls, 2, "training/policy_loss")
    assert [c[0] for c in calls] == [64, 128]


def test_brax_sac_trains_on_the_sparse_ur3e():
    """Two SAC steps (an actor step of 4 envs, then a gradient step, each), then Brax's evaluation."""
    env = UR3ePlayground()  # sparse: default_config()
    calls = []
    result = brax_compat.train_sac(
        env, num_timesteps=8, num_envs=4, episode_length=8, batch_size=8, min_replay_size=0, num_evals=1,
        num_eval_envs=1, progress_fn=lambda step, metrics: calls.append((step, metrics)))
    _check(env, result, calls, 1, "training/critic_loss")
    assert calls[0][0] == 8 and "eval/episode_reward" in calls[0][1]


def test_brax_ppo_trains_on_the_point_mass():
    """Any goal env through the generic adapter: the point mass has no MuJoCo model (``data`` is None)."""
    env = PlaygroundAdapter(PointMass(dim=2))
    assert env.observation_size == 4 and env.action_size == 2
    calls = []
    result = brax_compat.train_ppo(
        env, num_timesteps=2 * 8 * 8 * 2, num_envs=8, episode_length=16, unroll_length=8, batch_size=8,
        num_minibatches=2, num_updates_per_batch=2, num_evals=3, num_eval_envs=4,
        progress_fn=lambda step, metrics: calls.append((step, metrics)))
    _check(env, result, calls, 3, "eval/episode_reward")
