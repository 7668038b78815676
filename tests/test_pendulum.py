"""Our JAX Pendulum (bench/pendulum.py, the learners' single-task check) against Gymnasium's Pendulum-v1 on
the same states and actions, and bench/single_task.py's smoke run."""

import gymnasium as gym
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax import envs
from tests._bench import load

single_task = load("single_task")  # registers env "pendulum"
from pendulum import MAX_TORQUE, Pendulum  # noqa: E402  (bench/pendulum.py, on sys.path since single_task)


def _gym():
    env = gym.make("Pendulum-v1").unwrapped
    env.reset(seed=0)
    return env


def test_one_step_matches_gymnasium_on_random_states_and_actions():
    rng = np.random.default_rng(0)
    ours, ref = Pendulum(), _gym()
    states = np.stack([rng.uniform(-3 * np.pi, 3 * np.pi, 400), rng.uniform(-9, 9, 400)], -1)
    actions = rng.uniform(-1.3, 1.3, (400, 1))  # includes out-of-range actions (both clip)
    step = jax.jit(jax.vmap(lambda s, a: ours.step(ours.reset(jax.random.PRNGKey(0), init=s), a)))
    out = step(jnp.asarray(states, jnp.float32), jnp.asarray(actions, jnp.float32))
    for i in range(len(states)):
        ref.state = states[i].copy()
        obs, r, term, trunc, _ = ref.step(actions[i] * MAX_TORQUE)
        np.testing.assert_allclose(out.obs[i], obs, atol=2e-5, rtol=1e-5)
        np.testing.assert_allclose(out.reward[i], r, atol=1e-4, rtol=1e-5)
        assert not term and not trunc and not bool(out.done[i])


def test_rollout_matches_gymnasium():
    rng = np.random.default_rng(1)
    ours, ref = Pendulum(), _gym()
    init = np.array([2.5, -0.7])
    actions = rng.uniform(-1, 1, (60, 1)).astype(np.float32)

    @jax.jit
    def roll(a):
        def body(s, a_t):
            s = ours.step(s, a_t)
            return s, (s.obs, s.reward)

        return jax.lax.scan(body, ours.reset(jax.random.PRNGKey(0), init=jnp.asarray(init)), a)[1]

    obs, rew = roll(jnp.asarray(actions))
    ref.state = init.copy()
    for t in range(len(actions)):
        o, r, *_ = ref.step(actions[t] * MAX_TORQUE)
        np.testing.assert_allclose(obs[t], o, atol=1e-3)
        np.testing.assert_allclose(rew[t], r, atol=1e-3, rtol=1e-4)


def test_reset_distribution_registry_and_no_goal():
    env = envs.make("pendulum")
    assert isinstance(env, Pendulum) and (env.obs_dim, env.action_dim) == (3, 1)
    s = jax.vmap(env.reset)(jax.random.split(jax.random.PRNGKey(0), 2000))
    th = np.arctan2(s.obs[:, 1], s.obs[:, 0])
    assert np.abs(th).max() <= np.pi and np.abs(s.obs[:, 2]).max() <= 1.0
    assert np.abs(th).max() > 3.0 and np.abs(s.obs[:, 2]).max() > 0.95  # covers the range
    assert not hasattr(env, "compute_reward") and not isinstance(env, envs.GoalEnv)
    with pytest.raises(ValueError, match="goal"):
        env.reset(jax.random.PRNGKey(0), goal=jnp.zeros(2))


def test_nan_action_ends_episode():
    env = Pendulum()
    s = env.step(env.reset(jax.random.PRNGKey(0)), jnp.array([jnp.nan]))
    assert bool(s.done) and bool(jnp.all(jnp.isfinite(s.obs)))
    with pytest.raises(ValueError, match="trailing shape"):
        env.step(s, jnp.zeros(2))


@pytest.mark.parametrize("agent", ["td3", "ppo"])
def test_single_task_learner_validation_smoke(agent):
    """bench/single_task.py (the learners' Pendulum check against SB3) trains and reports per-seed rows."""
    task = single_task.from_dict({
        "env": {"name": "pendulum"}, "single_task": {"agent": agent, "rollout_steps": 16},
        "td3": {"batch_size": 16, "hidden": 16, "max_steps": 20, "learning_starts": 40},
        "ppo": {"hidden": 16, "max_steps": 20, "num_minibatches": 2, "epochs": 1},
        "train": {"episodes": 4, "num_envs": 2, "seeds": 2, "eval_every": 2, "eval_goals": 2},
    })
    s = single_task.train_single(task)
    rows = s["rows"]
    assert [r["seed"] for r in rows] == [0, 1, 0, 1]
    assert {"episode", "env_steps", "eval_return", "train_return"} <= set(rows[0])
    assert s["seeds"] == 2 and np.isfinite(s["final_eval_return_mean"])
    if agent == "td3":
        # 40 warm-up transitions = the first iteration (2 envs x 20 steps): no updates, no losses yet
        assert np.isnan(rows[0]["td3_critic_loss"]) and np.isfinite(rows[2]["td3_critic_loss"])
        assert rows[-1]["env_steps"] == 4 * 20
    else:
        assert rows[-1]["env_steps"] % (2 * 16) == 0
