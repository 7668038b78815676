"""TD3/DDPG and PPO: probe environments, GAE by hand, masking, determinism, vmap over seeds and lrs."""

import dataclasses
from functools import partial

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax import replay
from asp_jax.agents import ppo, td3
from asp_jax.config import PPOConfig, TD3Config

# ---------------------------------------------------------------------------------------------------
# TD3 / DDPG

TD3_SPEC = td3.TD3Spec(obs_dim=2, action_dim=1, hidden=32, layers=2, batch_size=32, policy_delay=2)
DDPG_SPEC = td3.from_config(TD3Config(algo="ddpg", hidden=32, batch_size=32), obs_dim=2, action_dim=1)
# issue 42's options: a C51 critic (51 atoms on [-1, 2]) with observation normalisation
C51_SPEC = td3.from_config(TD3Config(hidden=32, batch_size=32, num_atoms=51, v_min=-1.0, v_max=2.0, obs_norm=True),
                           obs_dim=2, action_dim=1)
# CrossQ (issue 42): batch renormalisation in the critics, no target networks, the joint forward pass; 100
# updates of plain batch norm, so the probes' later updates renormalise
CROSSQ_SPEC = td3.from_config(TD3Config(hidden=32, batch_size=32, crossq=True, crossq_warmup=100), obs_dim=2,
                              action_dim=1)
PROBE_HYPER = {"actor_lr": 1e-3, "critic_lr": 3e-3, "tau": 0.05, "expl_noise": 0.1}


@partial(jax.jit, static_argnums=(0, 4))
def td3_train_fixed(spec, state, batch, key, n):
    """``n`` TD3 updates, each on ``batch`` with fresh uniform actions (so Q is learnt for all a)."""

    def body(s, k):
        k_a, k_u = jax.random.split(k)
        b = batch.replace(action=jax.random.uniform(k_a, batch.action.shape, minval=-1, maxval=1))
        return td3.update(spec, s, b, k_u)

    return jax.lax.scan(body, state, jax.random.split(key, n))


def _batch(obs, reward, next_obs, terminal, n=32):
    """``n`` transitions repeating the given ones (actions are resampled in training)."""
    obs, next_obs = jnp.asarray(obs, jnp.float32), jnp.asarray(next_obs, jnp.float32)
    k = n // obs.shape[0]
    return td3.Transition(
        obs=jnp.repeat(obs, k, 0), action=jnp.zeros((n, 1)),
        reward=jnp.repeat(jnp.asarray(reward, jnp.float32), k),
        next_obs=jnp.repeat(next_obs, k, 0), terminal=jnp.repeat(jnp.asarray(terminal), k),
    )


def _q(spec, state, obs):
    obs = jnp.asarray(obs, jnp.float32)
    a = jnp.linspace(-1, 1, 5)[:, None]
    return td3.q_values(spec, state, jnp.repeat(obs[None], 5, 0), a)  # [critics, 5]


@pytest.mark.parametrize("spec", [TD3_SPEC, DDPG_SPEC, C51_SPEC, CROSSQ_SPEC],
                         ids=["td3", "ddpg", "c51_obs_norm", "crossq"])
def test_td3_probe_one_step_reward_one(spec):
    batch = _batch([[1.0, 0.0]], [1.0], [[0.0, 0.0]], [True])
    state = td3.init(spec, jax.random.PRNGKey(0), PROBE_HYPER)
    state, _ = td3_train_fixed(spec, state, batch, jax.random.PRNGKey(1), 400)
    q = _q(spec, state, [1.0, 0.0])
    assert q.shape[0] == spec.num_critics
    np.testing.assert_allclose(q, 1.0, atol=0.05)


@pytest.mark.parametrize("spec", [TD3_SPEC, DDPG_SPEC, C51_SPEC, CROSSQ_SPEC],
                         ids=["td3", "ddpg", "c51_obs_norm", "crossq"])
def test_td3_probe_two_step_discount_and_truncation_bootstraps(spec):
    # s0 -> s1 with reward 0 and *not* terminal (bootstrapped, like a time-limit truncation), then
    # s1 -> end with reward 1 (terminal). Q(s1) -> 1, Q(s0) -> gamma.
    gamma = 0.8
    batch = _batch([[1.0, 0.0], [0.0, 1.0]], [0.0, 1.0], [[0.0, 1.0], [0.0, 0.0]], [False, True])
    state = td3.init(spec, jax.random.PRNGKey(0), {**PROBE_HYPER, "gamma": gamma})
    state, _ = td3_train_fixed(spec, state, batch, jax.random.PRNGKey(1), 1500)
    np.testing.assert_allclose(_q(spec, state, [0.0, 1.0]), 1.0, atol=0.05)
    np.testing.assert_allclose(_q(spec, state, [1.0, 0.0]), gamma, atol=0.05)


def test_td3_actor_follows_critic():
    # One step, reward = action: the deterministic policy must go to the top of the range.
    spec = TD3_SPEC
    base = _batch([[1.0, 0.0]], [0.0], [[0.0, 0.0]], [True])

    @jax.jit
    def run(state, key):
        def body(s, k):
            k_a, k_u = jax.random.split(k)
            a = jax.random.uniform(k_a, base.action.shape, minval=-1, maxval=1)
            return td3.update(spec, s, base.replace(action=a, reward=a[:, 0]), k_u)

        return jax.lax.scan(body, state, jax.random.split(key, 600))

    state, _ = run(td3.init(spec, jax.random.PRNGKey(0), PROBE_HYPER), jax.random.PRNGKey(1))
    mu = td3.act(spec, state, jnp.array([[1.0, 0.0]]))
    assert float(mu[0, 0]) > 0.9


def test_target_noise_gaussian_vs_uniform_bug():
    obs = jnp.zeros((4000, 2))
    key = jax.random.PRNGKey(3)
    state = td3.init(TD3_SPEC, key, {"target_noise": 0.2, "target_noise_clip": 0.5})
    mu = TD3_SPEC.actor.apply(state.target_actor_params, obs)
    d_gauss = td3.target_action(TD3_SPEC, state, obs, key) - mu
    bug = td3.TD3Spec(**{**TD3_SPEC.__dict__, "uniform_target_noise": True})
    d_unif = td3.target_action(bug, state, obs, key) - mu
    assert abs(float(d_gauss.mean())) < 0.02 and 0.18 < float(d_gauss.std()) < 0.22
    assert float(d_unif.min()) >= -1e-6 and float(d_unif.max()) <= 0.2 + 1e-6
    assert abs(float(d_unif.mean()) - 0.1) < 0.01
    assert float(jnp.max(jnp.abs(td3.target_action(DDPG_SPEC, state, obs, key) - mu))) == 0.0


def test_from_config_ddpg_and_traced_defaults():
    spec = td3.from_config(TD3Config(algo="ddpg", actor_lr=1e-3, max_grad_norm=1.0), 3, 1)
    assert (spec.num_critics, spec.target_smoothing, spec.policy_delay) == (1, False, 1)
    state = td3.init(spec, jax.random.PRNGKey(0))
    assert float(state.hyper.actor_lr) == pytest.approx(1e-3) and float(state.hyper.max_grad_norm) == 1.0
    hash(spec)  # usable as a static argument


def _random_batch(key, n=32):
    k = jax.random.split(key, 5)
    return td3.Transition(
        obs=jax.random.normal(k[0], (n, 2)), action=jax.random.uniform(k[1], (n, 1), minval=-1, maxval=1),
        reward=jax.random.normal(k[2], (n,)), next_obs=jax.random.normal(k[3], (n, 2)),
        terminal=jax.random.uniform(k[4], (n,)) < 0.2,
    )


def test_update_is_critic_then_delayed_actor_step_and_block_equals_updates():
    spec = TD3_SPEC
    state = td3.init(spec, jax.random.PRNGKey(0), PROBE_HYPER)
    b1, b2 = _random_batch(jax.random.PRNGKey(1)), _random_batch(jax.random.PRNGKey(2))
    k1, k2 = jax.random.PRNGKey(3), jax.random.PRNGKey(4)
    # by hand: step 1 trains only the critics; step 2 the critics, then the actor on b2 and the targets
    s1, m1 = jax.jit(partial(td3.update, spec))(state, b1, k1)
    c1, _ = td3.critic_update(spec, state, b1, k1)
    _close(s1, c1)
    assert float(m1["actor_updated"]) == 0.0 and float(m1["actor_loss"]) == 0.0
    s2, m2 = jax.jit(partial(td3.update, spec))(s1, b2, k2)
    c2, _ = td3.critic_update(spec, c1, b2, k2)
    a2, m_a = td3.actor_update(spec, c2, b2)
    _close(s2, a2)
    assert float(m2["actor_updated"]) == 1.0 and float(m2["actor_loss"]) == pytest.approx(float(m_a["actor_loss"]))
    # the actor's loss is -Q_1 alone: the first critic, computed without the second
    a = spec.actor.apply(c2.actor_params, b2.obs)
    np.testing.assert_allclose(td3.q1(spec, c2, b2.obs, a),
                               spec.critic.apply(c2.critic_params, b2.obs, a)[0], rtol=1e-6, atol=1e-6)
    assert float(m_a["actor_loss"]) == pytest.approx(-float(jnp.mean(td3.q1(spec, c2, b2.obs, a))),
                                                      rel=1e-6)
    # a block of policy_delay updates from a multiple of the delay equals the two calls
    blk, m_b = jax.jit(partial(td3.update_block, spec))(state, [b1, b2], [k1, k2])
    _close(blk, s2)
    assert int(blk.step) == 2
    assert float(m_b["critic_loss"]) == pytest.approx(float(m1["critic_loss"] + m2["critic_loss"]), rel=1e-5)
    # and the actor step is on the block's last batch (it can fail: on b1 it differs)
    wrong, _ = td3.actor_update(spec, c2, b1)
    assert not np.allclose(wrong.actor_params["params"]["MLP_0"]["Dense_0"]["kernel"],
                           blk.actor_params["params"]["MLP_0"]["Dense_0"]["kernel"])
    with pytest.raises(ValueError, match="policy_delay = 2"):
        td3.update_block(spec, state, [b1], [k1])


def test_action_l2_adds_the_mean_squared_action_to_the_actor_loss():
    """HER's action penalty: loss = -mean Q_1(s, mu(s)) + l2 mean(mu(s)^2), and its gradient pulls the
    policy's outputs towards 0 (checked against the penalty-free step on the same state and batch)."""
    spec = TD3_SPEC
    b = _random_batch(jax.random.PRNGKey(1))
    plain = td3.init(spec, jax.random.PRNGKey(0), PROBE_HYPER)
    pen = td3.init(spec, jax.random.PRNGKey(0), PROBE_HYPER | {"action_l2": 2.0})
    assert float(pen.hyper.action_l2) == 2.0 and float(plain.hyper.action_l2) == 0.0
    a = spec.actor.apply(plain.actor_params, b.obs)
    q = jnp.mean(td3.q1(spec, plain, b.obs, a))
    _, m0 = td3.actor_update(spec, plain, b)
    s1, m1 = td3.actor_update(spec, pen, b)
    assert float(m0["actor_loss"]) == pytest.approx(-float(q), rel=1e-5)
    assert float(m1["actor_loss"]) == pytest.approx(-float(q) + 2.0 * float(jnp.mean(a ** 2)), rel=1e-5)
    # a large penalty alone (the Q term scaled away by a zero critic) shrinks |mu(s)|
    zero_q = pen.replace(critic_params=jax.tree.map(jnp.zeros_like, pen.critic_params),
                         hyper=pen.hyper.replace(action_l2=jnp.float32(100.0)))
    s2, _ = td3.actor_update(spec, zero_q, b)
    assert float(jnp.mean(spec.actor.apply(s2.actor_params, b.obs) ** 2)) < float(jnp.mean(a ** 2))
    assert td3.from_config(TD3Config(action_l2=0.5), 2, 1).defaults.action_l2 == 0.5


def _td3_buffer(key, n=64):
    k1, k2, k3 = jax.random.split(key, 3)
    ex = td3.Transition(jnp.zeros(2), jnp.zeros(1), jnp.zeros(()), jnp.zeros(2), jnp.zeros((), bool))
    data = td3.Transition(
        obs=jax.random.normal(k1, (n, 2)), action=jax.random.uniform(k2, (n, 1), minval=-1, maxval=1),
        reward=jax.random.normal(k3, (n,)), next_obs=jax.random.normal(k1, (n, 2)) * 0.5,
        terminal=jnp.arange(n) % 5 == 0,
    )
    return replay.add(replay.init(128, ex), data, jnp.ones(n, bool))


def _td3_run(key, hyper):
    k_init, k_buf, k_up = jax.random.split(key, 3)
    state = td3.init(TD3_SPEC, k_init, hyper)
    return td3.update_many(TD3_SPEC, state, _td3_buffer(k_buf), k_up, 7)[0]


def _close(a, b):
    for x, y in zip(jax.tree_util.tree_leaves(a), jax.tree_util.tree_leaves(b), strict=True):
        np.testing.assert_allclose(x, y, rtol=1e-5, atol=1e-6)


def _hypers(defaults, **values):
    """Two learners' hyperparameters ([2] arrays): defaults, overridden by ``values`` (lists of 2)."""
    h = defaults.replace(**{k: jnp.asarray(v, jnp.float32) for k, v in values.items()})
    return jax.tree_util.tree_map(lambda x: jnp.broadcast_to(jnp.asarray(x, jnp.float32), (2,)), h)


_row = lambda tree, i: jax.tree_util.tree_map(lambda x: x[i], tree)
# One compiled single run and one compiled 2-wide vmapped run per learner, shared by the tests below.
td3_single = jax.jit(_td3_run)
td3_batched = jax.jit(jax.vmap(_td3_run))


def test_td3_determinism_and_vmapped_seed_equals_single_run():
    keys = jax.random.split(jax.random.PRNGKey(5), 2)
    hyper = _hypers(TD3_SPEC.defaults)
    batched = td3_batched(keys, hyper)
    _close(td3_single(keys[1], _row(hyper, 1)), td3_single(keys[1], _row(hyper, 1)))
    for i in range(2):
        _close(_row(batched, i), td3_single(keys[i], _row(hyper, i)))
    assert int(batched.step[0]) == 7
    # different seeds give different learners (the test can fail)
    k = batched.actor_params["params"]["MLP_0"]["Dense_0"]["kernel"]
    assert not np.allclose(k[0], k[1])


def test_td3_vmap_over_learning_rates_equals_separate_runs():
    key = jax.random.PRNGKey(2)
    hyper = _hypers(TD3_SPEC.defaults, critic_lr=[1e-4, 3e-3], actor_lr=[1e-4, 3e-3], target_noise=[0.1, 0.3])
    batched = td3_batched(jnp.stack([key, key]), hyper)
    for i in range(2):
        _close(_row(batched, i), td3_single(key, _row(hyper, i)))
    k = batched.critic_params["params"]["VmapMLP_0"]["Dense_0"]["kernel"]
    assert not np.allclose(k[0], k[1])


# ---------------------------------------------------------------------------------------------------
# PPO

def _rollout(**kw):
    n, t = np.shape(kw["mask"])
    base = dict(
        obs=jnp.zeros((n, t, 1)), action=jnp.zeros((n, t, 1)), log_prob=jnp.zeros((n, t)),
        value=jnp.zeros((n, t)), reward=jnp.zeros((n, t)), terminal=jnp.zeros((n, t), bool),
        bootstrap_value=jnp.zeros((n,)),
    )
    base.update({k: jnp.asarray(v) for k, v in kw.items()})
    return ppo.Rollout(**base)


def test_gae_reward_only_at_last_step_by_hand():
    # Alice: 3 valid steps, reward at her last (terminal) step, one padded step with garbage.
    r = _rollout(
        reward=[[0.0, 0.0, 1.0, 5.0]], value=[[0.5, 0.6, 0.7, 3.0]],
        mask=[[True, True, True, False]], terminal=[[False, False, True, True]],
        bootstrap_value=jnp.array([9.0]),
    )
    adv, ret = ppo.gae(r, 0.9, 0.8)
    # delta2 = 1 - 0.7 = 0.3; delta1 = 0.9*0.7 - 0.6 = 0.03; delta0 = 0.9*0.6 - 0.5 = 0.04
    # A2 = 0.3; A1 = 0.03 + 0.72*0.3 = 0.246; A0 = 0.04 + 0.72*0.246 = 0.21712
    np.testing.assert_allclose(adv[0], [0.21712, 0.246, 0.3, 0.0], rtol=1e-5)
    np.testing.assert_allclose(ret[0], [0.71712, 0.846, 1.0, 0.0], rtol=1e-5)


def test_gae_truncation_and_done_mid_row_by_hand():
    # Row 0: two valid steps then padding, truncated (not terminal): bootstrap from bootstrap_value.
    # Row 1: two episodes in one row: done (truncated) after step 0, bootstrap [1, 0]; then step 1-2.
    g, lam = 0.5, 0.5
    r = _rollout(
        reward=[[1.0, 2.0, 0.0], [1.0, 1.0, 1.0]], value=[[1.0, 1.0, 7.0], [2.0, 4.0, 2.0]],
        mask=[[True, True, False], [True, True, True]],
        terminal=jnp.zeros((2, 3), bool), done=[[False, False, False], [True, False, False]],
        bootstrap_value=[[0.0, 3.0, 0.0], [6.0, 0.0, 8.0]],
    )
    adv, _ = ppo.gae(r, g, lam)
    # row 0: d1 = 2 + .5*3 - 1 = 2.5; d0 = 1 + .5*1 - 1 = .5; A0 = .5 + .25*2.5 = 1.125
    np.testing.assert_allclose(adv[0], [1.125, 2.5, 0.0], rtol=1e-6)
    # row 1: d0 = 1 + .5*6 - 2 = 2 (episode ends); d2 = 1 + .5*8 - 2 = 3; d1 = 1 + .5*2 - 4 = -2
    #        A1 = -2 + .25*3 = -1.25
    np.testing.assert_allclose(adv[1], [2.0, -1.25, 3.0], rtol=1e-6)


PPO_SPEC = ppo.PPOSpec(obs_dim=1, action_dim=1, hidden=32, layers=2, epochs=4, num_minibatches=2)
PPO_PROBE = {"lr": 3e-3, "gamma": 0.8, "gae_lambda": 0.9}


def _collect(spec, state, key, obs, reward_fn, mask, terminal):
    """Fills log-probs/values from the current policy for a fixed-layout probe rollout."""
    a, logp, v = ppo.act(spec, state, obs, key)
    return ppo.Rollout(
        obs=obs, action=a, log_prob=logp, value=v, reward=reward_fn(a), mask=mask, terminal=terminal,
        bootstrap_value=jnp.zeros(obs.shape[0]),
    )


@partial(jax.jit, static_argnums=(0, 5, 6))
def ppo_probe_train(spec, state, obs, mask, terminal, reward_fn, n, key):
    def body(s, k):
        k_a, k_u = jax.random.split(k)
        s, m = ppo.update(spec, s, _collect(spec, s, k_a, obs, reward_fn, mask, terminal), k_u)
        return s, m

    return jax.lax.scan(body, state, jax.random.split(key, n))


def _last_step_reward(a):
    n, t = a.shape[:2]
    return jnp.zeros((n, t)).at[:, 1].set(1.0)  # rewarded at the last valid step (t = 1)


def _reward_one(a):
    return jnp.ones(a.shape[:2])


def _reward_is_action(a):
    return a[..., 0]


def test_ppo_probe_one_step_value_to_one():
    n = 8
    obs, mask, term = jnp.ones((n, 1, 1)), jnp.ones((n, 1), bool), jnp.ones((n, 1), bool)
    state = ppo.init(PPO_SPEC, jax.random.PRNGKey(0), PPO_PROBE)
    state, _ = ppo_probe_train(PPO_SPEC, state, obs, mask, term, _reward_one, 100, jax.random.PRNGKey(1))
    np.testing.assert_allclose(ppo.value(PPO_SPEC, state, jnp.ones((1, 1))), 1.0, atol=0.05)


def test_ppo_probe_two_step_reward_only_at_last_step_with_padding():
    # Each row: s0 (obs -1) -> s1 (obs +1), reward 1 only at s1 (terminal), then 2 padded steps.
    n = 8
    obs = jnp.tile(jnp.array([-1.0, 1.0, 50.0, -50.0])[None, :, None], (n, 1, 1))
    mask = jnp.tile(jnp.array([True, True, False, False]), (n, 1))
    term = jnp.tile(jnp.array([False, True, False, False]), (n, 1))
    state = ppo.init(PPO_SPEC, jax.random.PRNGKey(0), PPO_PROBE)
    key = jax.random.PRNGKey(1)
    state, _ = ppo_probe_train(PPO_SPEC, state, obs, mask, term, _last_step_reward, 150, key)
    v = ppo.value(PPO_SPEC, state, jnp.array([[-1.0], [1.0]]))
    np.testing.assert_allclose(v, [0.8, 1.0], atol=0.05)


def test_ppo_policy_moves_towards_reward():
    n = 32
    obs, mask, term = jnp.ones((n, 1, 1)), jnp.ones((n, 1), bool), jnp.ones((n, 1), bool)
    state = ppo.init(PPO_SPEC, jax.random.PRNGKey(0), PPO_PROBE)
    state, _ = ppo_probe_train(PPO_SPEC, state, obs, mask, term, _reward_is_action, 60, jax.random.PRNGKey(1))
    mean, _, _ = ppo.act(PPO_SPEC, state, jnp.ones((1, 1)))
    assert float(mean[0, 0]) > 0.5


def _ppo_random_rollout(key, n=4, t=6):
    ks = jax.random.split(key, 6)
    lengths = jnp.array([6, 3, 1, 4])
    mask = jnp.arange(t)[None] < lengths[:, None]
    return ppo.Rollout(
        obs=jax.random.normal(ks[0], (n, t, 1)), action=jax.random.normal(ks[1], (n, t, 1)),
        log_prob=-1.0 + 0.1 * jax.random.normal(ks[2], (n, t)), value=jax.random.normal(ks[3], (n, t)),
        reward=jax.random.normal(ks[4], (n, t)), mask=mask,
        terminal=jnp.arange(t)[None] == lengths[:, None] - 1,
        bootstrap_value=jax.random.normal(ks[5], (n,)),
    )


def test_ppo_masked_steps_contribute_nothing():
    r = _ppo_random_rollout(jax.random.PRNGKey(0))
    pad = ~r.mask
    junk = lambda x, s: jnp.where(pad.reshape(pad.shape + (1,) * (x.ndim - 2)), s, x)
    r2 = r.replace(obs=junk(r.obs, 1e3), action=junk(r.action, -7.0), log_prob=junk(r.log_prob, jnp.nan),
                   value=junk(r.value, 1e4), reward=junk(r.reward, jnp.nan))
    state = ppo.init(PPO_SPEC, jax.random.PRNGKey(1))
    upd = jax.jit(partial(ppo.update, PPO_SPEC))
    a, ma = upd(state, r, jax.random.PRNGKey(2))
    b, mb = upd(state, r2, jax.random.PRNGKey(2))
    _close(a.params, b.params)
    assert all(np.isfinite(float(v)) for v in mb.values())
    # and the valid steps do matter (the test can fail)
    c, _ = upd(state, r.replace(reward=r.reward + r.mask * 1.0 * jnp.arange(6)), jax.random.PRNGKey(2))
    kernel = lambda st: st.params["params"]["pi"]["Dense_0"]["kernel"]
    assert not np.allclose(kernel(c), kernel(a))


def _ppo_run(key, hyper):
    k_init, k_data, k_up = jax.random.split(key, 3)
    state = ppo.init(PPO_SPEC, k_init, hyper)
    state, _ = ppo.update(PPO_SPEC, state, _ppo_random_rollout(k_data), k_up)
    return state


ppo_single = jax.jit(_ppo_run)
ppo_batched = jax.jit(jax.vmap(_ppo_run))


def test_ppo_determinism_and_vmapped_seed_equals_single_run():
    keys = jax.random.split(jax.random.PRNGKey(7), 2)
    hyper = _hypers(PPO_SPEC.defaults)
    batched = ppo_batched(keys, hyper)
    _close(ppo_single(keys[0], _row(hyper, 0)), ppo_single(keys[0], _row(hyper, 0)))
    for i in range(2):
        _close(_row(batched, i), ppo_single(keys[i], _row(hyper, i)))
    k = batched.params["params"]["pi"]["Dense_0"]["kernel"]
    assert not np.allclose(k[0], k[1])


def test_ppo_vmap_over_hyperparameters_equals_separate_runs():
    key = jax.random.PRNGKey(4)
    hyper = _hypers(PPO_SPEC.defaults, lr=[3e-4, 1e-2], ent_coef=[0.0, 0.05], clip_eps=[0.1, 0.3])
    batched = ppo_batched(jnp.stack([key, key]), hyper)
    for i in range(2):
        _close(_row(batched, i), ppo_single(key, _row(hyper, i)))
    k = batched.params["params"]["pi"]["Dense_0"]["kernel"]
    assert not np.allclose(k[0], k[1])


def test_ppo_from_config_and_minibatch_check():
    spec = ppo.from_config(PPOConfig(num_minibatches=5, hidden=8), obs_dim=1, action_dim=1)
    state = ppo.init(spec, jax.random.PRNGKey(0))
    assert float(state.hyper.lr) == pytest.approx(PPOConfig().lr)
    np.testing.assert_array_equal(state.params["params"]["log_std"], 0.0)  # std 1 at init
    with pytest.raises(ValueError, match="minibatches"):
        ppo.update(spec, state, _ppo_random_rollout(jax.random.PRNGKey(0)), jax.random.PRNGKey(1))


def test_importance_weights_scale_each_rows_squared_td_error_and_td_abs_is_the_larger_twin_error():
    """Prioritized replay's critic step: loss = sum_i mean_rows w (Q_i - y)^2; weights 1 are the plain step."""
    spec = TD3_SPEC
    state = td3.init(spec, jax.random.PRNGKey(0), PROBE_HYPER)
    b, key = _random_batch(jax.random.PRNGKey(1)), jax.random.PRNGKey(2)
    plain, m = td3.critic_update(spec, state, b, key)
    ones, m1 = td3.critic_update(spec, state, b.replace(weight=jnp.ones(32)), key)
    _close(plain, ones)
    w = jnp.linspace(0.1, 1.0, 32)
    _, mw = td3.critic_update(spec, state, b.replace(weight=w), key)
    y = b.reward + state.hyper.gamma * (1 - b.terminal) * jnp.min(
        spec.critic.apply(state.target_critic_params, b.next_obs, td3.target_action(spec, state, b.next_obs, key)), 0)
    q = spec.critic.apply(state.critic_params, b.obs, b.action)
    assert float(mw["critic_loss"]) == pytest.approx(float(jnp.sum(jnp.mean(w * (q - y) ** 2, -1))), rel=1e-5)
    np.testing.assert_allclose(m["td_abs"], jnp.max(jnp.abs(q - y), 0), rtol=1e-5, atol=1e-6)


def test_imitation_loss_on_demo_rows_with_the_q_filter():
    """Nair et al. 2018: actor loss + bc_coef sum_demo [Q_1(s, a) > Q_1(s, mu(s))] ||mu(s) - a||^2 / n_demo,
    computed by hand; non-demo rows and filtered rows add nothing; bc_coef 0 is the plain actor step."""
    state = td3.init(TD3_SPEC, jax.random.PRNGKey(0), PROBE_HYPER)
    b = _random_batch(jax.random.PRNGKey(1)).replace(demo=jnp.arange(32) >= 24)  # the last 8 rows are demos
    for q_filter in (True, False):
        spec = dataclasses.replace(TD3_SPEC, q_filter=q_filter, bc_coef=2.0)
        _, m = td3.actor_update(spec, state, b)
        mu = spec.actor.apply(state.actor_params, b.obs)
        q_pi = td3.q1(spec, state, b.obs, mu)
        keep = b.demo & ((td3.q1(spec, state, b.obs, b.action) > q_pi) if q_filter else True)
        bc = float(jnp.sum(jnp.where(keep, jnp.sum((mu - b.action) ** 2, -1), 0.0))) / 8
        assert float(m["bc_loss"]) == pytest.approx(bc, rel=1e-5)
        assert float(m["q_filter_kept"]) == pytest.approx(float(jnp.sum(keep)) / 8)
        assert float(m["actor_loss"]) == pytest.approx(-float(jnp.mean(q_pi)) + 2.0 * bc, rel=1e-5)
    spec = TD3_SPEC  # bc_coef 0
    filt_kept = float(td3.actor_update(spec, state, b)[1]["q_filter_kept"])
    assert 0 < filt_kept < 1  # the filter drops some demo rows here (so the test can tell it acts)
    _close(td3.actor_update(spec, state, b)[0], td3.actor_update(spec, state, b.replace(demo=None))[0])


def test_svpg_direction_by_hand_for_two_particles():
    """theta = 0 and 1, policy gradients 1 and 0, temperature 0.5: the median of the squared distances
    [[0, 1], [1, 0]] is 0.5, so h^2 = 0.25 / log 3 and k = 1/9 between the particles; phi_i = 1/2 sum_j
    [k_ji g_j / 0.5 + k_ji (theta_i - theta_j) / h^2]: the drive of each particle's own gradient plus the
    kernel-weighted other's, and a repulsion pushing particle 0 down and particle 1 up."""
    phi = ppo.svpg_direction(jnp.array([[0.0], [1.0]]), jnp.array([[1.0], [0.0]]), jnp.float32(0.5))
    rep = 4 * np.log(3) / 9
    np.testing.assert_allclose(phi[:, 0], [(2 - rep) / 2, (2 / 9 + rep) / 2], rtol=1e-5)


def test_svpg_update_of_one_particle_at_temperature_one_is_ppo():
    spec = ppo.PPOSpec(obs_dim=3, action_dim=2, hidden=8, epochs=2, num_minibatches=2)
    state = ppo.init(spec, jax.random.PRNGKey(0))
    k = jax.random.split(jax.random.PRNGKey(1), 4)
    n, t = 2, 6
    ro = ppo.Rollout(obs=jax.random.normal(k[0], (n, t, 3)), action=jax.random.normal(k[1], (n, t, 2)),
                     log_prob=jnp.full((n, t), -2.0), value=jnp.zeros((n, t)),
                     reward=jax.random.normal(k[2], (n, t)), terminal=jnp.zeros((n, t), bool).at[:, -1].set(True),
                     mask=jnp.ones((n, t), bool), bootstrap_value=jnp.zeros((n,)))
    one, m1 = ppo.update(spec, state, ro, k[3])
    stacked = jax.tree.map(lambda x: x[None], (state, ro))
    svpg, m2 = ppo.update_svpg(spec, stacked[0], stacked[1], k[3], jnp.float32(1.0))
    _close(one, jax.tree.map(lambda x: x[0], svpg))
    assert float(m1["pg_loss"]) == pytest.approx(float(m2["pg_loss"]), rel=1e-6)


def test_critic_layernorm_by_hand_and_off_leaves_the_critic_as_before():
    """Issue 42's ``td3.critic_layernorm``: each hidden layer is Dense -> LayerNorm (eps 1e-6, scale 1 and
    bias 0 at init) -> ReLU, by hand for both critics; off, the critic's parameters are the same leaves as
    without the option (so runs and checkpoints of before are unchanged), and the LN critic still learns
    the one-step probe."""
    spec = td3.from_config(TD3Config(hidden=8, layers=2, batch_size=32, critic_layernorm=True), obs_dim=2,
                           action_dim=1)
    off = td3.from_config(TD3Config(hidden=8, layers=2, batch_size=32), obs_dim=2, action_dim=1)
    plain = td3.TD3Spec(obs_dim=2, action_dim=1, hidden=8, layers=2, batch_size=32)
    key = jax.random.PRNGKey(3)
    p_off, p_plain = off.critic.init(key, jnp.zeros((1, 2)), jnp.zeros((1, 1))), plain.critic.init(
        key, jnp.zeros((1, 2)), jnp.zeros((1, 1)))
    assert jax.tree.all(jax.tree.map(lambda a, b: bool(jnp.array_equal(a, b)), p_off, p_plain))
    params = spec.critic.init(key, jnp.zeros((1, 2)), jnp.zeros((1, 1)))
    x = np.random.default_rng(0).normal(size=(4, 3)).astype(np.float32)
    got = np.asarray(spec.critic.apply(params, jnp.asarray(x[:, :2]), jnp.asarray(x[:, 2:])))
    mlp = params["params"]["VmapMLP_0"]
    for c in range(2):
        h = x
        for i in range(2):
            h = h @ np.asarray(mlp[f"Dense_{i}"]["kernel"][c]) + np.asarray(mlp[f"Dense_{i}"]["bias"][c])
            h = (h - h.mean(-1, keepdims=True)) / np.sqrt(h.var(-1, keepdims=True) + 1e-6)
            h = np.maximum(h, 0.0)
        q = h @ np.asarray(mlp["Dense_2"]["kernel"][c]) + np.asarray(mlp["Dense_2"]["bias"][c])
        np.testing.assert_allclose(got[c], q[:, 0], rtol=1e-5, atol=1e-6)
    state = td3.init(spec, jax.random.PRNGKey(0), PROBE_HYPER)
    state, _ = td3_train_fixed(spec, state, _batch([[1.0, 0.0]], [1.0], [[0.0, 0.0]], [True]),
                               jax.random.PRNGKey(1), 400)
    np.testing.assert_allclose(_q(spec, state, [1.0, 0.0]), 1.0, atol=0.05)


# -- issue 42: a distributional (C51) critic and observation normalisation -----------------------------------


def _project_by_hand(values, probs, v_min, v_max, n):
    """C51's projection as Bellemare et al. write it (floor / ceil, the mass of an atom hit exactly kept)."""
    dz = (v_max - v_min) / (n - 1)
    m = np.zeros(probs.shape[:-1] + (n,))
    for idx in np.ndindex(probs.shape[:-1]):
        for v, p in zip(values[idx], probs[idx]):
            b = (min(max(v, v_min), v_max) - v_min) / dz
            lo, hi = int(np.floor(b)), int(np.ceil(b))
            if lo == hi:
                m[idx + (lo,)] += p
            else:
                m[idx + (lo,)] += p * (hi - b)
                m[idx + (hi,)] += p * (b - lo)
    return m


def test_c51_projection_of_known_distributions_onto_the_support():
    """Atoms 0..4: mass at 0.5 splits half and half, values outside [v_min, v_max] land on the ends; a
    distribution shifted to 0.5 + 0.5 z gives the hand-computed [0.05, 0.4, 0.45, 0.1, 0]."""
    spec = td3.TD3Spec(obs_dim=2, action_dim=1, num_atoms=5, v_min=0.0, v_max=4.0)
    got = td3.project(spec, jnp.array([0.5, 2.0, 5.0, -1.0]), jnp.full(4, 0.25))
    np.testing.assert_allclose(got, [0.375, 0.125, 0.25, 0.0, 0.25], atol=1e-7)
    z = spec.support
    np.testing.assert_allclose(z, [0, 1, 2, 3, 4])
    got = td3.project(spec, 0.5 + 0.5 * z, jnp.array([0.1, 0.2, 0.3, 0.2, 0.2]))
    np.testing.assert_allclose(got, [0.05, 0.4, 0.45, 0.1, 0.0], atol=1e-7)
    rng = np.random.default_rng(0)
    values, probs = rng.uniform(-1, 5, (3, 7)), rng.dirichlet(np.ones(7), 3)
    np.testing.assert_allclose(td3.project(spec, jnp.asarray(values, jnp.float32), jnp.asarray(probs, jnp.float32)),
                               _project_by_hand(values, probs, 0.0, 4.0, 5), atol=1e-6)


def test_c51_critic_update_by_hand():
    """One C51 critic step on a fixed minibatch: the target is the target critic (at the noiseless target
    action) with the lower expected value, moved to r + gamma (1 - d) z and projected (by hand, floor /
    ceil); the loss is the sum over the two critics of the mean cross-entropy; TD errors and Q are on the
    expected values."""
    spec = td3.from_config(TD3Config(hidden=8, layers=1, batch_size=4, num_atoms=5, v_min=0.0, v_max=4.0),
                           obs_dim=2, action_dim=1)
    state = td3.init(spec, jax.random.PRNGKey(0), {"target_noise": 0.0, "gamma": 0.5})
    # target critics unlike the current ones, so the test tells them apart
    state = state.replace(target_critic_params=spec.critic.init(jax.random.PRNGKey(9), jnp.zeros((1, 2)),
                                                                jnp.zeros((1, 1))))
    rng = np.random.default_rng(1)
    b = td3.Transition(obs=jnp.asarray(rng.normal(size=(4, 2)), jnp.float32),
                       action=jnp.asarray(rng.uniform(-1, 1, (4, 1)), jnp.float32),
                       reward=jnp.array([0.5, 1.0, 3.0, -1.0]),
                       next_obs=jnp.asarray(rng.normal(size=(4, 2)), jnp.float32),
                       terminal=jnp.array([False, False, False, True]))
    new, m = td3.critic_update(spec, state, b, jax.random.PRNGKey(2))

    def softmax(x):
        e = np.exp(x - x.max(-1, keepdims=True))
        return e / e.sum(-1, keepdims=True)

    z = np.arange(5.0)
    next_a = np.asarray(spec.actor.apply(state.target_actor_params, b.next_obs))
    p_next = softmax(np.asarray(spec.critic.apply(state.target_critic_params, b.next_obs, jnp.asarray(next_a)),
                                np.float64))  # [2, 4, 5]
    lower = np.argmin(p_next @ z, axis=0)
    p = p_next[lower, np.arange(4)]
    tz = np.asarray(b.reward)[:, None] + 0.5 * (1.0 - np.asarray(b.terminal, np.float64))[:, None] * z
    target = _project_by_hand(tz, p, 0.0, 4.0, 5)
    logits = np.asarray(spec.critic.apply(state.critic_params, b.obs, b.action), np.float64)
    log_p = logits - logits.max(-1, keepdims=True)
    log_p = log_p - np.log(np.exp(log_p).sum(-1, keepdims=True))
    loss = sum(np.mean(-np.sum(target * log_p[c], -1)) for c in range(2))
    q = softmax(logits) @ z
    assert float(m["critic_loss"]) == pytest.approx(loss, rel=1e-5)
    assert float(m["q_mean"]) == pytest.approx(np.mean(q[0]), rel=1e-5)
    np.testing.assert_allclose(m["td_abs"], np.max(np.abs(q - target @ z), axis=0), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(td3.q_values(spec, state, b.obs, b.action), q, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(td3.q1(spec, state, b.obs, b.action), q[0], rtol=1e-5, atol=1e-6)
    assert int(new.step) == 1


def test_obs_norm_statistics_by_hand_and_what_the_networks_see():
    """``td3.obs_norm``: the statistics start at mean 0, var 1, count 0; merged batch by batch they equal the
    mean and (population) variance of all rows; a critic step merges its minibatch; the actor sees
    clip((o - mean) / max(std, 0.01), -5, 5) (a component with std below 0.01 is divided by 0.01). Off, the
    state holds no statistics (runs and checkpoints of before are unchanged)."""
    spec = td3.from_config(TD3Config(hidden=8, layers=1, batch_size=8, obs_norm=True), obs_dim=3, action_dim=1)
    state = td3.init(spec, jax.random.PRNGKey(0))
    np.testing.assert_array_equal(state.obs_stats.mean, 0.0)
    np.testing.assert_array_equal(state.obs_stats.var, 1.0)
    rng = np.random.default_rng(0)
    scale, shift = np.array([1.0, 10.0, 0.001]), np.array([0.0, 5.0, 2.0])
    x1, x2 = (rng.normal(size=(8, 3)) * scale + shift for _ in range(2))
    x3 = rng.normal(size=(3, 3)) * scale + shift
    s = state.obs_stats
    for x in (x1, x2, x3):
        s = td3.merge_stats(s, jnp.asarray(x, jnp.float32))
    allx = np.concatenate([x1, x2, x3])
    assert float(s.count) == 19
    np.testing.assert_allclose(s.mean, allx.mean(0), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(s.var, allx.var(0), rtol=1e-4, atol=1e-9)
    b = td3.Transition(obs=jnp.asarray(x1, jnp.float32), action=jnp.zeros((8, 1)), reward=jnp.zeros(8),
                       next_obs=jnp.asarray(x2, jnp.float32), terminal=jnp.zeros(8, bool))
    new, _ = td3.critic_update(spec, state, b, jax.random.PRNGKey(1))
    np.testing.assert_allclose(new.obs_stats.mean, x1.mean(0), rtol=1e-5, atol=1e-6)
    o = np.array([[0.5, 100.0, 2.0005]])
    seen = np.clip((o - x1.mean(0)) / np.maximum(np.sqrt(x1.var(0)), 0.01), -5, 5)
    assert seen[0, 1] == 5.0 and 0.01 > np.sqrt(x1.var(0))[2]
    np.testing.assert_allclose(td3.act(spec, new, jnp.asarray(o, jnp.float32)),
                               spec.actor.apply(new.actor_params, jnp.asarray(seen, jnp.float32)), rtol=1e-5)
    off = td3.init(td3.from_config(TD3Config(hidden=8, layers=1, batch_size=8), obs_dim=3, action_dim=1),
                   jax.random.PRNGKey(0))
    assert off.obs_stats is None and len(jax.tree.leaves(off)) == len(jax.tree.leaves(state)) - 3


# -- issue 42: CrossQ (batch renormalisation, no target networks, the joint forward pass) ------------------


def _brn_by_hand(x, scale, bias, mean, var, steps, train, warmup, momentum, eps=1e-3, r_max=3.0, d_max=5.0):
    """Ioffe's batch renormalisation in NumPy: (output, new running mean, new running var)."""
    sigma = np.sqrt(var + eps)
    if not train:
        return (x - mean) / sigma * scale + bias, mean, var
    mu_b, var_b = x.mean(0), x.var(0)
    sigma_b = np.sqrt(var_b + eps)
    r, d = 1.0, 0.0
    if steps >= warmup:
        r, d = np.clip(sigma_b / sigma, 1 / r_max, r_max), np.clip((mu_b - mean) / sigma, -d_max, d_max)
    y = ((x - mu_b) / sigma_b * r + d) * scale + bias
    return y, momentum * mean + (1 - momentum) * mu_b, momentum * var + (1 - momentum) * var_b


def test_batchrenorm_by_hand_warmup_clipping_running_statistics_and_evaluation():
    """``networks.BatchRenorm``: during warm-up plain batch norm (r = 1, d = 0) whatever the running statistics;
    after it the r/d-corrected batch norm, with r clipped at r_max = 3 (feature 0: running std far below the
    batch's) and d at -d_max = -5 (feature 1: running mean far above), and unclipped (feature 2) equal to the
    running statistics' normalisation; r and d carry no gradient; each training call moves the running mean
    and var by 1 - momentum towards the batch's and counts itself; evaluation uses the running statistics."""
    from asp_jax.agents.networks import BatchRenorm

    rng = np.random.default_rng(0)
    x = rng.normal(size=(6, 3)).astype(np.float32)
    scale, bias = np.array([2.0, 0.5, 1.5], np.float32), np.array([0.1, -0.2, 0.3], np.float32)
    mean, var = np.array([0.0, 10.0, 0.2], np.float32), np.array([0.01, 1.0, 2.0], np.float32)
    params = {"scale": jnp.asarray(scale), "bias": jnp.asarray(bias)}

    def stats(steps):
        return {"mean": jnp.asarray(mean), "var": jnp.asarray(var), "steps": jnp.int32(steps)}

    layer = BatchRenorm(train=True, momentum=0.9, warmup=2)
    init = layer.init(jax.random.PRNGKey(0), jnp.asarray(x))
    np.testing.assert_array_equal(init["params"]["scale"], 1.0)
    np.testing.assert_array_equal(init["params"]["bias"], 0.0)
    assert (float(init["batch_stats"]["var"][0]), int(init["batch_stats"]["steps"])) == (1.0, 0)
    for steps in (1, 2):  # the last warm-up call, then the first renormalised one
        y, new = layer.apply({"params": params, "batch_stats": stats(steps)}, jnp.asarray(x), mutable=["batch_stats"])
        want, m, v = _brn_by_hand(x.astype(np.float64), scale, bias, mean, var, steps, True, 2, 0.9)
        np.testing.assert_allclose(y, want, rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(new["batch_stats"]["mean"], m, rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(new["batch_stats"]["var"], v, rtol=1e-5, atol=1e-6)
        assert int(new["batch_stats"]["steps"]) == steps + 1
    plain = (x - x.mean(0)) / np.sqrt(x.var(0) + 1e-3) * scale + bias
    np.testing.assert_allclose(layer.apply({"params": params, "batch_stats": stats(1)}, jnp.asarray(x),
                                           mutable=["batch_stats"])[0], plain, rtol=1e-5, atol=1e-5)
    sigma, sigma_b = np.sqrt(var + 1e-3), np.sqrt(x.var(0) + 1e-3)
    assert sigma_b[0] / sigma[0] > 3 and (x.mean(0)[1] - mean[1]) / sigma[1] < -5  # the clips bind
    assert 1 / 3 < sigma_b[2] / sigma[2] < 3 and abs(x.mean(0)[2] - mean[2]) / sigma[2] < 5  # and here not
    running = (x - mean) / sigma * scale + bias
    assert not np.allclose(y[:, :2], running[:, :2], atol=1e-3)
    np.testing.assert_allclose(y[:, 2], running[:, 2], rtol=1e-5, atol=1e-5)
    # gradients: those of batch norm with r and d held constant (feature 2, where r and d depend on x)
    c = jnp.asarray(rng.normal(size=(6, 3)), jnp.float32)
    r2, d2 = sigma_b[2] / sigma[2], (x.mean(0)[2] - mean[2]) / sigma[2]

    def by_hand(x):
        mu, s = jnp.mean(x, 0), jnp.sqrt(jnp.var(x, 0) + 1e-3)
        return jnp.sum(((x[:, 2] - mu[2]) / s[2] * r2 + d2) * c[:, 2])

    def module(x):
        y, _ = layer.apply({"params": {"scale": jnp.ones(3), "bias": jnp.zeros(3)}, "batch_stats": stats(2)}, x,
                           mutable=["batch_stats"])
        return jnp.sum(y[:, 2] * c[:, 2])

    g = jax.grad(module)(jnp.asarray(x))
    np.testing.assert_allclose(g, jax.grad(by_hand)(jnp.asarray(x)), rtol=1e-4, atol=1e-5)
    assert float(jnp.max(jnp.abs(g[:, 2]))) > 0.1
    # evaluation: the running statistics, nothing updated (no mutable collection needed)
    ev = BatchRenorm(train=False).apply({"params": params, "batch_stats": stats(2)}, jnp.asarray(x))
    np.testing.assert_allclose(ev, running, rtol=1e-5, atol=1e-5)


def _crossq_critics_by_hand(params, stats, x, train, warmup, momentum):
    """Each critic of a CrossQ spec in NumPy: BatchRenorm, then per hidden layer Dense, ReLU, BatchRenorm,
    then the output Dense: Q [num_critics, rows] and each BatchRenorm's new (mean, var) [num_critics, f]."""
    p = jax.tree.map(lambda a: np.asarray(a, np.float64), params["params"]["VmapMLP_0"])
    s = jax.tree.map(np.asarray, stats["VmapMLP_0"])
    hidden = sum(k.startswith("Dense_") for k in p) - 1
    qs, new = [], {i: ([], []) for i in range(hidden + 1)}
    for c in range(p["Dense_0"]["kernel"].shape[0]):
        h = np.asarray(x, np.float64)
        for i in range(hidden + 1):
            bn, st = p[f"BatchRenorm_{i}"], s[f"BatchRenorm_{i}"]
            h, mean, var = _brn_by_hand(h, bn["scale"][c], bn["bias"][c], st["mean"][c], st["var"][c],
                                        int(st["steps"][c]), train, warmup, momentum)
            new[i][0].append(mean)
            new[i][1].append(var)
            h = h @ p[f"Dense_{i}"]["kernel"][c] + p[f"Dense_{i}"]["bias"][c]
            h = np.maximum(h, 0.0) if i < hidden else h
        qs.append(h[:, 0])
    return np.stack(qs), {i: (np.stack(m), np.stack(v)) for i, (m, v) in new.items()}


def test_crossq_critic_update_by_hand():
    """One CrossQ critic step (with obs_norm, 3-step rows and importance weights), by hand: the critics in
    training mode on the joint batch [(s, a); (s', a')], a' the *current* actor's action at s' (the target
    networks, made unlike the current ones, are unused), the target R + g min_i Q_i(s', a') from the same
    forward pass; the loss is the weighted MSE, its gradient does not flow through the target (the Adam step
    equals the one on the gradient with y held constant, not the one through y); the new running statistics
    are the joint batch's. Then Q (q_values, q1, the actor's loss) is the critics in evaluation mode on them,
    and the actor step leaves the targets as they were. Off, the state holds no statistics."""
    from asp_jax.agents import common

    spec = td3.from_config(TD3Config(hidden=8, layers=1, batch_size=4, crossq=True, crossq_warmup=3,
                                     crossq_momentum=0.9, obs_norm=True), obs_dim=2, action_dim=1)
    rng = np.random.default_rng(1)

    def rows(n=4):
        return td3.Transition(
            obs=jnp.asarray(rng.normal(size=(n, 2)), jnp.float32),
            action=jnp.asarray(rng.uniform(-1, 1, (n, 1)), jnp.float32), reward=jnp.zeros(n),
            next_obs=jnp.asarray(rng.normal(size=(n, 2)), jnp.float32), terminal=jnp.array([False, False, False, True]),
            weight=jnp.array([0.5, 1.0, 1.5, 2.0]), n_rewards=jnp.asarray(rng.normal(size=(n, 3)), jnp.float32),
            n_alive=jnp.array([[1, 1, 1], [1, 1, 0], [1, 0, 0], [1, 1, 0]], bool))

    state = td3.init(spec, jax.random.PRNGKey(0), {"target_noise": 0.0, "gamma": 0.5, "critic_lr": 0.01})
    state, _ = td3.critic_update(spec, state, rows(), jax.random.PRNGKey(3))  # Adam's moments are not zero
    other = td3.init(spec, jax.random.PRNGKey(9))
    state = state.replace(target_actor_params=other.actor_params, target_critic_params=other.critic_params)
    # running statistics unlike the batch's, past the warm-up: the renormalisation acts
    state = state.replace(critic_stats=jax.tree.map(
        lambda a: jnp.full_like(a, 5) if a.dtype == jnp.int32 else a + jnp.asarray(rng.uniform(0.2, 0.8, a.shape),
                                                                                   jnp.float32), state.critic_stats))
    b = rows()
    new, m = td3.critic_update(spec, state, b, jax.random.PRNGKey(2))

    stats_ = td3.merge_stats(state.obs_stats, b.obs)
    mu, sd = np.asarray(stats_.mean), np.maximum(np.sqrt(np.asarray(stats_.var)), 0.01)
    nrm = lambda o: np.clip((np.asarray(o) - mu) / sd, -5, 5)
    next_a = np.asarray(spec.actor.apply(state.actor_params, jnp.asarray(nrm(b.next_obs), jnp.float32)))
    joint = np.concatenate([np.concatenate([nrm(b.obs), np.asarray(b.action)], 1),
                            np.concatenate([nrm(b.next_obs), next_a], 1)])  # [8, 3]
    out, new_stats = _crossq_critics_by_hand(state.critic_params, state.critic_stats, joint, True, 3, 0.9)
    q, q_next = out[:, :4], out[:, 4:]
    alive = np.asarray(b.n_alive, np.float64)
    ret = np.sum(0.5 ** np.arange(3) * alive * np.asarray(b.n_rewards), -1)
    boot = 0.5 ** alive.sum(-1) * (1 - np.asarray(b.terminal, np.float64))
    y = ret + boot * q_next.min(0)
    w = np.asarray(b.weight)
    assert float(m["critic_loss"]) == pytest.approx(sum(np.mean(w * (q[c] - y) ** 2) for c in range(2)), rel=1e-4)
    assert float(m["q_mean"]) == pytest.approx(np.mean(q[0]), rel=1e-4, abs=1e-6)
    np.testing.assert_allclose(m["td_abs"], np.max(np.abs(q - y), 0), rtol=1e-4, atol=1e-5)
    for i, (mean, var) in new_stats.items():
        got = new.critic_stats["VmapMLP_0"][f"BatchRenorm_{i}"]
        np.testing.assert_allclose(got["mean"], mean, rtol=1e-4, atol=1e-5)
        np.testing.assert_allclose(got["var"], var, rtol=1e-4, atol=1e-5)
        np.testing.assert_array_equal(got["steps"], 6)
    # the gradient: of the loss with y held constant (an independent apply of the joint batch), not through y
    x = jnp.asarray(joint, jnp.float32)
    ret_, boot_ = jnp.asarray(ret, jnp.float32), jnp.asarray(boot, jnp.float32)

    def loss(cp, through_y):
        o, _ = spec.critic_net(train=True).apply({**cp, "batch_stats": state.critic_stats}, x[:, :2], x[:, 2:],
                                                 mutable=["batch_stats"])
        yy = ret_ + boot_ * jnp.min(o[:, 4:], 0)
        yy = yy if through_y else jax.lax.stop_gradient(yy)
        return jnp.sum(jnp.mean(b.weight * (o[:, :4] - yy) ** 2, -1))

    h = state.hyper
    held, through = (common.apply_adam(td3._ADAM, state.critic_params, jax.grad(loss)(state.critic_params, t),
                                       state.critic_opt, h.critic_lr, h.max_grad_norm)[0] for t in (False, True))
    _close(new.critic_params, held)
    assert not all(np.allclose(a, c, atol=1e-6) for a, c in zip(jax.tree.leaves(through), jax.tree.leaves(held)))
    _close(new.target_critic_params, state.target_critic_params)
    # every other Q: evaluation mode, on the new running statistics
    o2 = np.concatenate([nrm(b.obs), np.asarray(b.action)], 1)
    q_eval, _ = _crossq_critics_by_hand(new.critic_params, new.critic_stats, o2, False, 3, 0.9)
    np.testing.assert_allclose(td3.q_values(spec, new, b.obs, b.action), q_eval, rtol=1e-4, atol=1e-5)
    np.testing.assert_allclose(td3.q1(spec, new, b.obs, b.action), q_eval[0], rtol=1e-4, atol=1e-5)
    a2, m_a = td3.actor_update(spec, new, b)
    mu_s = np.asarray(spec.actor.apply(new.actor_params, jnp.asarray(nrm(b.obs), jnp.float32)))
    q_pi, _ = _crossq_critics_by_hand(new.critic_params, new.critic_stats, np.concatenate([nrm(b.obs), mu_s], 1),
                                      False, 3, 0.9)
    assert float(m_a["actor_loss"]) == pytest.approx(-np.mean(q_pi[0]), rel=1e-4)
    for f in ("target_actor_params", "target_critic_params", "critic_stats", "critic_params"):
        _close(getattr(a2, f), getattr(new, f))
    assert not np.allclose(a2.actor_params["params"]["MLP_0"]["Dense_0"]["kernel"],
                           new.actor_params["params"]["MLP_0"]["Dense_0"]["kernel"])
    # a' is the current actor's, smoothed as TD3's (clipped noise): as a target policy equal to the current one
    noisy = state.replace(hyper=h.replace(target_noise=jnp.float32(0.3)))
    plain = dataclasses.replace(spec, crossq=False)
    np.testing.assert_allclose(td3.target_action(spec, noisy, b.next_obs, jax.random.PRNGKey(4)),
                               td3.target_action(plain, noisy.replace(target_actor_params=state.actor_params),
                                                 b.next_obs, jax.random.PRNGKey(4)), rtol=1e-6)
    # off: no statistics in the state, no BatchRenorm in the critics
    off = td3.init(dataclasses.replace(spec, crossq=False), jax.random.PRNGKey(0))
    assert off.critic_stats is None and "BatchRenorm_0" not in off.critic_params["params"]["VmapMLP_0"]
    with pytest.raises(ValueError, match="num_atoms must be 0"):
        dataclasses.replace(spec, num_atoms=11)
