"""Curriculum pieces against hand computations: Alice's rewards (§6.3), dynamic windowing (eq. 6.2),
STOP (eq. 6.5), Alice's episode, behavioural cloning relabelling, HER relabelling."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax import envs, replay
from asp_jax import hindsight as her
from asp_jax.curricula import asp
from asp_jax.rollout import bob_example


def test_alice_rewards_by_hand():
    t_a = jnp.array([10, 30, 0])
    t_b = jnp.array([25, 20, 100])
    succ = jnp.array([True, True, False])
    np.testing.assert_allclose(asp.alice_reward("time", t_a, t_b, succ), [0.15, -0.10, 1.0], atol=1e-6)
    np.testing.assert_allclose(asp.alice_reward("time_bounded", t_a, t_b, succ), [0.15, 0.0, 1.0], atol=1e-6)
    np.testing.assert_allclose(asp.alice_reward("sparse", t_a, t_b, succ), [0.0, 0.0, 1.0])
    with pytest.raises(ValueError):
        asp.alice_reward("dense", t_a, t_b, succ)


def test_dynamic_window_by_hand():
    w = jnp.array([1, 1, 5, 100])
    s = jnp.array([False, True, False, True])
    np.testing.assert_array_equal(asp.update_window(w, s, 100), [1, 2, 4, 100])


def test_stop_signal():
    a = jnp.array([[0.1, 0.1], [0.5, 0.0], [0.3, 0.3]])
    # norms / dim: 0.0707, 0.25, 0.212
    np.testing.assert_array_equal(asp.is_stop(a, 0.2), [True, False, False])


def test_last_step_rewards():
    mask = jnp.array([[1, 1, 1, 0], [0, 0, 0, 0], [1, 0, 0, 0]], bool)
    r, term = asp.last_step_rewards(mask, jnp.array([0.5, 2.0, -1.0]))
    np.testing.assert_allclose(r, [[0, 0, 0.5, 0], [0, 0, 0, 0], [-1.0, 0, 0, 0]])
    np.testing.assert_array_equal(term, [[0, 0, 1, 0], [0, 0, 0, 0], [1, 0, 0, 0]])


def test_alice_episode_stop_and_window():
    env = envs.make("pointmass", dim=1)
    s0 = env.reset(jax.random.PRNGKey(0), goal=jnp.zeros(1))
    # Actions by step: move +1 (0.05) twice, then a small action = STOP (|a|/1 < 0.2).
    seq = jnp.array([[1.0], [1.0], [0.1], [1.0], [1.0]])

    def act(obs_in, key):
        # the step index is recovered from the position: x = 0.05 * moves so far
        t = jnp.round(obs_in[0] / 0.05).astype(jnp.int32)
        return seq[jnp.minimum(t, 4)], jnp.zeros(()), jnp.zeros(())

    traj, t_a, g = asp.alice_episode(env, act, s0, 5, jnp.int32(5), True, 0.2, jax.random.PRNGKey(1))
    assert int(t_a) == 2
    np.testing.assert_allclose(g, [0.1], atol=1e-6)
    np.testing.assert_array_equal(traj.mask, [1, 1, 1, 0, 0])  # STOP is a decision...
    np.testing.assert_array_equal(traj.moved, [1, 1, 0, 0, 0])  # ...that is not executed
    np.testing.assert_allclose(traj.obs[1], [0.05, 0.0])  # s || s0

    # The window limits her to one decision; without STOP she moves until the window ends.
    traj, t_a, g = asp.alice_episode(env, act, s0, 5, jnp.int32(1), True, 0.2, jax.random.PRNGKey(1))
    assert int(t_a) == 1 and np.asarray(traj.mask).sum() == 1
    traj, t_a, g = asp.alice_episode(env, act, s0, 5, jnp.int32(4), False, 0.2, jax.random.PRNGKey(1))
    assert int(t_a) == 4  # the small action is a move of 0.005 when STOP is off (twice: x stays < 0.125)
    np.testing.assert_allclose(g, [0.05 + 0.05 + 0.005 + 0.005], atol=1e-6)


def test_bc_relabel_stops_at_first_success():
    env = envs.make("pointmass", dim=1)
    T = 6
    pos = jnp.array([0.0, 0.05, 0.10, 0.15, 0.20, 0.20, 0.20])  # 4 moves, then still
    moved = jnp.array([1, 1, 1, 1, 0, 0], bool)
    traj = asp.AliceTrajectory(
        obs=jnp.zeros((T, 2)), action=jnp.ones((T, 1)), log_prob=jnp.zeros(T), value=jnp.zeros(T),
        mask=moved, moved=moved, env_obs=pos[:-1, None], env_action=jnp.ones((T, 1)),
        env_next_obs=pos[1:, None], achieved_next=pos[1:, None],
    )
    goal = jnp.array([0.16])  # first within 0.05 after the 3rd move (0.15); the 4th (0.20) too
    bc = asp.relabel_for_bc(env, traj, goal)
    np.testing.assert_array_equal(bc["mask"], [1, 1, 1, 0, 0, 0])
    np.testing.assert_array_equal(bc["reward"][:3], [0, 0, 1])
    np.testing.assert_array_equal(bc["terminal"][:3], [0, 0, 1])
    np.testing.assert_array_equal(bc["ep_len"], 3)
    np.testing.assert_allclose(bc["goal"], 0.16)
    np.testing.assert_allclose(bc["next_obs"][:3, 0], [0.05, 0.10, 0.15])


def _filled_buffer(env, episodes):
    """A buffer holding the given episodes (lists of achieved goals) the way the trainer stores them."""
    ex = bob_example(env)
    buf = replay.init(64, ex, check=False)
    T = max(len(e) for e in episodes)
    rows = {k: jnp.zeros((len(episodes), T) + v.shape, v.dtype) for k, v in ex.items()}
    mask = np.zeros((len(episodes), T), bool)
    ach = np.zeros((len(episodes), T, env.goal_dim), np.float32)
    for i, e in enumerate(episodes):
        mask[i, : len(e)] = True
        ach[i, : len(e), 0] = e
    rows["achieved_next"] = jnp.asarray(ach)
    rows["goal"] = jnp.full((len(episodes), T, env.goal_dim), 9.0)  # never reached
    rows["ep_t"] = jnp.broadcast_to(jnp.arange(T, dtype=jnp.int32), (len(episodes), T))
    rows["ep_len"] = jnp.asarray(mask.sum(1, keepdims=True).repeat(T, 1), jnp.int32)
    return replay.add_trajectories(buf, rows, jnp.asarray(mask))


@pytest.mark.parametrize("strategy", ["future", "final", "episode"])
def test_her_relabel_rewards_equal_compute_reward(strategy):
    env = envs.make("pointmass", dim=1)
    episodes = [[0.1, 0.2, 0.3, 0.4], [1.0, 1.1], [-0.5, -0.6, -0.7]]
    buf = _filled_buffer(env, episodes)
    batch = jax.jit(lambda k: her.sample(env, buf, k, 512, 4, strategy))(jax.random.PRNGKey(0))
    np.testing.assert_array_equal(batch["reward"], env.compute_reward(batch["achieved_next"], batch["goal"]))
    np.testing.assert_array_equal(batch["terminal"], env.is_success(batch["achieved_next"], batch["goal"]))
    frac = float(jnp.mean(batch["relabelled"]))
    assert 0.7 < frac < 0.9  # k / (k + 1) = 0.8
    # relabelled goals come from the same episode, and from the future for 'future' / 'final'
    ach = np.asarray(batch["achieved_next"][:, 0])
    g = np.asarray(batch["goal"][:, 0])
    rel = np.asarray(batch["relabelled"])
    for a, goal in zip(ach[rel], g[rel]):
        ep = next(e for e in episodes if np.isclose(e, a).any())
        assert np.isclose(ep, goal).any()
        t_a, t_g = int(np.argmin(np.abs(np.array(ep) - a))), int(np.argmin(np.abs(np.array(ep) - goal)))
        if strategy == "future":
            assert t_g >= t_a
        if strategy == "final":
            assert t_g == len(ep) - 1
    # unrelabelled samples keep the unreachable goal and reward 0
    np.testing.assert_allclose(g[~rel], 9.0)
    assert float(np.asarray(batch["reward"])[~rel].max()) == 0.0


# -- the thesis-faithful choices of the vectorised loop (issue 18) ------------------------------------


def test_seed_window_moves_once_per_episode_in_slot_order():
    # 5 -> +1 (success) -> -1 (fail) -> skipped (random goal) -> +1: 6; capped at 6 and floored at 1
    success, use = jnp.array([True, False, False, True]), jnp.array([True, True, False, True])
    w = asp.update_seed_window(jnp.int32(5), success, use, max_window=100)
    assert int(w) == 6
    assert int(asp.update_seed_window(jnp.int32(5), jnp.ones(4, bool), jnp.ones(4, bool), max_window=6)) == 6
    assert int(asp.update_seed_window(jnp.int32(2), jnp.zeros(4, bool), jnp.ones(4, bool), max_window=6)) == 1


def test_ppo_update_per_episode_equals_updates_one_slot_at_a_time():
    from asp_jax.agents import ppo

    spec = ppo.PPOSpec(obs_dim=3, action_dim=2, hidden=8, epochs=2)
    alice = ppo.init(spec, jax.random.PRNGKey(0))
    k = jax.random.split(jax.random.PRNGKey(1), 4)
    B, T = 3, 4
    mask = jnp.array([[1, 1, 1, 0], [1, 1, 0, 0], [1, 1, 1, 1]], bool)
    batch = ppo.Rollout(
        obs=jax.random.normal(k[0], (B, T, 3)), action=jax.random.normal(k[1], (B, T, 2)),
        log_prob=jnp.full((B, T), -2.0), value=jnp.zeros((B, T)), reward=jnp.where(mask, 0.1, 0.0),
        terminal=jnp.zeros((B, T), bool), mask=mask, bootstrap_value=jnp.zeros((B, T)),
    )
    use = jnp.array([True, False, True])
    got, m = asp.update_per_episode(spec, alice, batch, use, k[2])
    # by hand: slot 0, then slot 2 (slot 1 is a random goal's), each with its key of the split
    keys = jax.random.split(k[2], B)
    want = alice
    for b in (0, 2):
        want, _ = ppo.update(spec, want, jax.tree.map(lambda v, b=b: v[b:b + 1], batch), keys[b])
    for x, y in zip(jax.tree.leaves(got), jax.tree.leaves(want)):
        np.testing.assert_allclose(x, y, rtol=1e-5, atol=1e-6)
    one, _ = ppo.update(spec, alice, batch, k[2])  # the vectorised update differs
    assert not np.allclose(jax.tree.leaves(one.params)[0], jax.tree.leaves(got.params)[0])
    assert np.isfinite(float(m["pg_loss"]))


def test_her_terminal_stored_keeps_the_stored_done():
    env = envs.make("pointmass", dim=1)
    tr = {"achieved_next": jnp.array([[0.3], [0.9]]), "goal": jnp.array([[0.0], [0.0]]),
          "terminal": jnp.array([False, True]), "reward": jnp.zeros(2)}
    goal = jnp.array([[0.3], [0.0]])  # row 0 reaches its new goal
    ok = her.relabel_batch(env, tr, goal, "success")
    kept = her.relabel_batch(env, tr, goal, "stored")
    assert ok["terminal"].tolist() == [True, False] and kept["terminal"].tolist() == [False, True]
    np.testing.assert_array_equal(ok["reward"], kept["reward"])  # the reward is recomputed either way
    assert float(kept["reward"][0]) == 1.0


def test_shared_trunk_alice_has_one_trunk_and_both_heads_train_it():
    from asp_jax.agents import ppo

    spec = ppo.PPOSpec(obs_dim=3, action_dim=2, hidden=8, shared_trunk=True)
    params = ppo.init(spec, jax.random.PRNGKey(0)).params["params"]
    assert sorted(params) == ["log_std", "pi_head", "trunk_0", "trunk_1", "vf_head"]
    obs = jnp.ones((1, 3))
    g_pi = jax.grad(lambda p: spec.net.apply(p, obs)[0].sum())({"params": params})["params"]
    g_vf = jax.grad(lambda p: spec.net.apply(p, obs)[2].sum())({"params": params})["params"]
    assert float(jnp.abs(g_pi["trunk_0"]["kernel"]).sum()) > 0 and float(jnp.abs(g_vf["trunk_0"]["kernel"]).sum()) > 0
    sep = ppo.init(ppo.PPOSpec(obs_dim=3, action_dim=2, hidden=8), jax.random.PRNGKey(0)).params["params"]
    assert sorted(sep) == ["log_std", "pi", "vf"]


def test_vds_draws_in_proportion_to_disagreement():
    from asp_jax.curricula import vds

    keys = jax.random.split(jax.random.PRNGKey(0), 4000)
    picks = np.asarray(jax.vmap(lambda k: vds.choose(k, jnp.asarray([0.0, 0.0, 3.0, 1.0])))(keys))
    assert set(np.unique(picks)) == {2, 3}  # candidates without disagreement are never drawn
    assert np.mean(picks == 2) == pytest.approx(0.75, abs=0.03)
    uniform = np.asarray(jax.vmap(lambda k: vds.choose(k, jnp.zeros(4)))(keys))
    assert np.bincount(uniform, minlength=4) / len(keys) == pytest.approx(np.full(4, 0.25), abs=0.03)


def test_vds_disagreement_is_the_std_of_the_twin_critics_at_bobs_action():
    from asp_jax.agents import td3
    from asp_jax.curricula import vds

    spec = td3.TD3Spec(obs_dim=3, action_dim=2, hidden=8, layers=2, batch_size=4)
    bob = td3.init(spec, jax.random.PRNGKey(1))
    obs, goals = jnp.asarray([0.1, -0.2]), jax.random.uniform(jax.random.PRNGKey(2), (5, 1))
    got = np.asarray(vds.disagreement(spec, bob, obs, goals))
    for g, d in zip(np.asarray(goals), got, strict=True):  # one goal at a time, by hand
        x = np.concatenate([np.asarray(obs), g])[None]
        a = np.clip(np.asarray(spec.actor.apply(bob.actor_params, x)), -1, 1)
        q1, q2 = np.asarray(spec.critic.apply(bob.critic_params, x, a))[:, 0]
        assert d == pytest.approx(abs(q1 - q2) / 2, rel=1e-5, abs=1e-7)
    assert got.std() > 0  # the initial critics disagree differently per goal


def test_mega_log_density_by_hand():
    from asp_jax.curricula import mega

    sample = jnp.asarray([[0.0], [1.0]])
    got = np.asarray(mega.log_density(jnp.asarray([[0.0], [0.5]]), sample, 0.5))
    # at 0: exp(0) + exp(-0.5 * 1 / 0.25); at 0.5: 2 exp(-0.5 * 0.25 / 0.25)
    np.testing.assert_allclose(got, [np.log(1 + np.exp(-2.0)), np.log(2 * np.exp(-0.5))], rtol=1e-6)


def test_mega_proposes_the_rarest_achieved_goal_and_random_goals_before_any_data():
    from types import SimpleNamespace

    from asp_jax.curricula import mega

    cur = SimpleNamespace(options=mega.MEGAConfig(candidates=64, kde_samples=64, bandwidth=0.1))
    teacher = mega.MEGA(SimpleNamespace(curriculum=cur, train=SimpleNamespace(num_envs=3)), None, None)
    example = {"achieved_next": jnp.zeros(1)}
    empty = replay.init(16, example, check=False)
    # nine achieved goals near 0, one alone at 1: every slot proposes the lone one
    rows = {"achieved_next": jnp.asarray([[0.0], [0.01], [-0.01], [0.02], [0.0], [0.03], [-0.02], [0.01], [0.0],
                                          [1.0]])}
    full = replay.add(empty, rows, jnp.ones(10, bool))
    fallback = jnp.asarray([[0.5], [0.6], [0.7]])
    for buf, want in ((full, [[1.0]] * 3), (empty, fallback)):
        goals, mine, _ = teacher.propose(None, None, buf, None, fallback, None, jax.random.PRNGKey(0))
        np.testing.assert_allclose(np.asarray(goals), want)
        assert np.asarray(mine).all()


def test_mega_target_only_skips_rare_goals_outside_the_target_cells():
    from types import SimpleNamespace

    from asp_jax import diversity
    from asp_jax.curricula import mega

    # cells of width 0.1 from -0.05; the target cells are the first six (goals below 0.55)
    grid = diversity.GoalGrid(lo=np.asarray([-0.05], np.float32), hi=np.asarray([0.95], np.float32), cells=10,
                              target=np.arange(10) < 6)
    near0 = [[0.0], [0.01], [-0.01], [0.02], [0.0], [0.03], [-0.02], [0.01], [0.0]]
    empty = replay.init(16, {"achieved_next": jnp.zeros(1)}, check=False)
    fallback = jnp.asarray([[0.5], [0.6], [0.7]])
    mid = [[0.39], [0.4], [0.41]]  # rarer than near0, denser than the lone 1.0
    for only, rows, want in ((False, near0 + mid + [[1.0]], [[1.0]] * 3),  # the rarest: outside the box
                             (True, near0 + mid + [[1.0]], [[0.4]] * 3),  # the rarest in a target cell
                             (True, [[0.7], [1.0]], fallback)):  # none in a target cell: the random goals
        cur = SimpleNamespace(options=mega.MEGAConfig(candidates=64, kde_samples=64, bandwidth=0.1, target_only=only))
        teacher = mega.MEGA(SimpleNamespace(curriculum=cur, train=SimpleNamespace(num_envs=3)), None, None)
        teacher.goal_grid = grid  # (a cached property: set it, as a test grid)
        buf = replay.add(empty, {"achieved_next": jnp.asarray(rows)}, jnp.ones(len(rows), bool))
        goals, _, _ = teacher.propose(None, None, buf, None, fallback, None, jax.random.PRNGKey(0))
        np.testing.assert_allclose(np.asarray(goals), want, atol=0.011, err_msg=str(only))


def test_alice_stop_head_is_a_separate_output():
    """With the STOP head the last action dimension decides STOP (above 2.0) and the env gets the rest: a
    small move does not stop her, a large STOP output does, whatever the move."""
    env = envs.make("pointmass", dim=1)
    s0 = env.reset(jax.random.PRNGKey(0), goal=jnp.zeros(1))
    seq = jnp.array([[0.1, 0.0], [1.0, 1.9], [1.0, 2.5], [1.0, 0.0]])  # [move, STOP output]

    def act(obs_in, key):
        t = jnp.round(obs_in[0] / 0.005).astype(jnp.int32)  # 0, 1 (after 0.005), 11 (after +0.05)
        return seq[jnp.where(t == 0, 0, jnp.where(t == 1, 1, 2))], jnp.zeros(()), jnp.zeros(())

    traj, t_a, g = asp.alice_episode(env, act, s0, 4, jnp.int32(4), True, 0.2, jax.random.PRNGKey(1), stop_head=2.0)
    np.testing.assert_array_equal(traj.moved, [1, 1, 0, 0])  # the norm rule would have stopped at step 0
    np.testing.assert_array_equal(traj.mask, [1, 1, 1, 0])
    np.testing.assert_allclose(g, [0.055], atol=1e-6)
    assert traj.action.shape == (4, 2) and traj.env_action.shape == (4, 1)  # PPO sees the STOP output too


def _mlp_np(params: dict, x: np.ndarray, critic: int | None = None) -> np.ndarray:
    """A ReLU MLP forward pass in NumPy from flax params (Dense_0 .. Dense_L, the last linear)."""
    names = sorted(params, key=lambda n: int(n.split("_")[-1]))
    for i, n in enumerate(names):
        k, b = (np.asarray(params[n][p]) for p in ("kernel", "bias"))
        if critic is not None:
            k, b = k[critic], b[critic]
        x = x @ k + b
        if i < len(names) - 1:
            x = np.maximum(x, 0.0)
    return x


def test_her_minibatch_and_td3_critic_step_match_a_hand_computation():
    """One 3-step point-mass episode in Bob's replay, every row relabelled to its final achieved goal (HER
    ``final``, ``her_terminal: success``); rewards, terminals and the TD3 critic loss of that minibatch
    recomputed in NumPy: y = r + gamma (1 - d) min_i Q'_i(s', mu'(s')) (target noise 0), loss = sum_i mean
    (Q_i(s, a) - y)^2, with the networks evaluated by hand from their parameters."""
    from asp_jax.agents import td3
    from asp_jax.program import to_td3_batch

    env = envs.make("pointmass", dim=2)
    pos = np.array([[0.0, 0.0], [0.3, 0.1], [0.5, 0.2], [0.52, 0.21]], np.float32)  # s0 .. s3
    goal = np.array([1.0, -1.0], np.float32)  # never reached: every stored reward is 0
    T = 3
    traj = {"obs": pos[:T], "action": np.full((T, 2), 0.5, np.float32), "reward": np.zeros(T, np.float32),
            "next_obs": pos[1:], "terminal": np.zeros(T, bool), "goal": np.broadcast_to(goal, (T, 2)),
            "achieved_next": pos[1:], "ep_t": np.arange(T, dtype=np.int32), "ep_len": np.full(T, T, np.int32)}
    buf = replay.add_trajectories(replay.init(8, bob_example(env)), jax.tree.map(lambda a: jnp.asarray(a)[None], traj),
                                  jnp.ones((1, T), bool))
    idx = jnp.array([0, 1, 2], jnp.int32)
    rows = her.relabelled(env, buf, idx, jax.random.PRNGKey(3), k=10**9, strategy="final", terminal="success")
    assert bool(jnp.all(rows["relabelled"]))
    final = pos[3]  # the achieved goal of the episode's last step
    np.testing.assert_array_equal(rows["goal"], np.broadcast_to(final, (3, 2)))
    dist = np.linalg.norm(pos[1:] - final, axis=-1)  # 0.2236, 0.0224, 0 against the 0.05 radius
    reward = (dist < 0.05).astype(np.float32)
    np.testing.assert_array_equal(reward, [0.0, 1.0, 1.0])
    np.testing.assert_array_equal(rows["reward"], reward)
    np.testing.assert_array_equal(rows["terminal"], reward > 0)

    gamma = 0.9
    spec = td3.TD3Spec(obs_dim=4, action_dim=2, hidden=8, layers=2, batch_size=3)
    st = td3.init(spec, jax.random.PRNGKey(0), {"gamma": gamma, "target_noise": 0.0})
    st = st.replace(target_critic_params=jax.tree.map(lambda p: 0.5 * p, st.critic_params))  # targets differ
    _, m = td3.critic_update(spec, st, to_td3_batch(rows), jax.random.PRNGKey(1))

    s, s2 = np.concatenate([pos[:3], np.broadcast_to(final, (3, 2))], -1), np.concatenate(
        [pos[1:], np.broadcast_to(final, (3, 2))], -1)
    actor = st.target_actor_params["params"]["MLP_0"]
    a2 = np.tanh(_mlp_np(actor, s2))
    critic_p = st.critic_params["params"]["VmapMLP_0"]
    target_p = st.target_critic_params["params"]["VmapMLP_0"]
    q_next = np.min([_mlp_np(target_p, np.concatenate([s2, a2], -1), c)[:, 0] for c in range(2)], axis=0)
    y = reward + gamma * (1.0 - reward) * q_next  # rows 1 and 2 reach the goal: no bootstrap
    q = [_mlp_np(critic_p, np.concatenate([s, traj["action"]], -1), c)[:, 0] for c in range(2)]
    loss = sum(np.mean((qi - y) ** 2) for qi in q)
    np.testing.assert_allclose(float(m["critic_loss"]), loss, rtol=1e-5)
    np.testing.assert_allclose(float(m["q_mean"]), np.mean(q[0]), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(m["td_abs"], np.max(np.abs(np.stack(q) - y), axis=0), rtol=1e-5, atol=1e-6)


def test_her_focus_failure_average_and_weighting_by_hand():
    from types import SimpleNamespace

    from asp_jax import diversity
    from asp_jax.curricula import her_focus

    # cells 0 and 2 got goals: cell 0 two (one failed), cell 2 one (failed); decay 0.5
    failure = her_focus.update_failure(jnp.asarray([1.0, 1.0, 0.4]), jnp.asarray([0, 0, 2, 1]),
                                       jnp.asarray([True, True, True, False]), jnp.asarray([True, False, True, True]),
                                       0.5)
    np.testing.assert_allclose(np.asarray(failure), [0.5 * 1.0 + 0.5 * 0.5, 1.0, 0.5 * 0.4 + 0.5 * 1.0])
    # 1-D goals in [0, 1) on 2 cells; Bob never fails in cell 0 and always in cell 1: with floor 0.01 the
    # picks land in cell 1 in proportion 1.01 : 0.01 per candidate pair
    grid = diversity.GoalGrid(lo=np.float32([0.0]), hi=np.float32([1.0]), cells=2, target=np.ones(2, bool))
    env = SimpleNamespace(sample_goal=lambda k: jax.random.uniform(k, (1,)))
    cfg = SimpleNamespace(curriculum=SimpleNamespace(options=her_focus.FocusConfig(candidates=2, floor=0.01)),
                          train=SimpleNamespace(num_envs=4000))
    teacher = her_focus.HERFocus(cfg, env, None)
    teacher.goal_grid = grid
    state = her_focus.FocusState(failure=jnp.asarray([0.0, 1.0]))
    goals, mine, _ = teacher.propose(state, None, None, None, None, None, jax.random.PRNGKey(0))
    # P(cell 1) = P(both candidates in 1) + P(one each) x 1.01 / 1.02 = 0.25 + 0.5 x 0.990 = 0.745
    assert np.mean(np.asarray(goals)[:, 0] >= 0.5) == pytest.approx(0.25 + 0.5 * 1.01 / 1.02, abs=0.025)
    assert np.asarray(mine).all()


# -- n-step returns under HER relabelling (td3.n_step, issue 42) ---------------------------------------


def test_n_step_rows_by_hand_stop_at_a_success_and_at_the_episode_end():
    """A 3-step episode (achieved 0.1, 0.2, 0.3) then a 2-step one in the buffer; n = 3, goal 0.2 for the
    first row: step 1 reaches it (reward 1, success ends it), so steps 0-1 count, s' = step 1's next state."""
    env = envs.make("pointmass", dim=1)
    buf = _filled_buffer(env, [[0.1, 0.2, 0.3], [1.0, 1.1]])
    buf = buf.replace(data=buf.data | {"next_obs": buf.data["achieved_next"] * 10})  # tells the rows apart
    idx = jnp.array([0, 1, 2, 3])
    rows = replay.gather(buf, idx)
    rows = rows | {"goal": jnp.array([[0.2], [9.0], [9.0], [1.1]])}
    out = her.with_n_step(env, buf, idx, rows, 3, recompute=True)
    np.testing.assert_array_equal(out["n_rewards"][0], [0, 1, 0])
    np.testing.assert_array_equal(out["n_alive"], [[1, 1, 0], [1, 1, 0], [1, 0, 0], [1, 1, 0]])
    np.testing.assert_array_equal(out["terminal"], [True, False, False, True])
    np.testing.assert_allclose(out["next_obs"][:, 0], [2.0, 3.0, 3.0, 11.0])
    np.testing.assert_array_equal(out["n_rewards"][3, :2], [0, 1])  # 1.1 is reached at its second step
    # without relabelling the stored rewards and terminations count (the stored goal 9.0: never reached)
    stored = her.with_n_step(env, buf, idx, replay.gather(buf, idx), 3, recompute=False)
    np.testing.assert_array_equal(stored["n_alive"], [[1, 1, 1], [1, 1, 0], [1, 0, 0], [1, 1, 0]])
    np.testing.assert_array_equal(stored["terminal"], [False] * 4)
    np.testing.assert_allclose(stored["next_obs"][:, 0], [3.0, 3.0, 3.0, 11.0])


def test_n_step_td_target_by_hand_and_one_step_equals_the_plain_target():
    from asp_jax.agents import td3

    spec = td3.TD3Spec(obs_dim=2, action_dim=1, hidden=8, layers=2, batch_size=2)
    state = td3.init(spec, jax.random.PRNGKey(0), {"gamma": 0.9})
    key = jax.random.PRNGKey(1)
    obs, nxt = jnp.array([[0.1, 0.2], [0.3, 0.4]]), jnp.array([[0.5, 0.6], [0.7, 0.8]])
    base = dict(obs=obs, action=jnp.zeros((2, 1)), next_obs=nxt)
    q = jnp.min(spec.critic.apply(state.target_critic_params, nxt, td3.target_action(spec, state, nxt, key)), 0)
    # row 0: rewards 0, 1 then a success (no bootstrap); row 1: three steps, reward 1 at the last, bootstrap 0.9^3
    b = td3.Transition(**base, reward=jnp.zeros(2), terminal=jnp.array([True, False]),
                       n_rewards=jnp.array([[0.0, 1.0, 5.0], [0.0, 0.0, 1.0]]),
                       n_alive=jnp.array([[True, True, False], [True, True, True]]))
    y = td3.td_target(spec, state, b, key)
    np.testing.assert_allclose(y, [0.9 * 1.0, 0.81 * 1.0 + 0.729 * float(q[1])], rtol=1e-6)
    one = td3.Transition(**base, reward=jnp.array([0.5, 1.0]), terminal=jnp.array([False, True]))
    as_n = td3.Transition(**base, reward=one.reward, terminal=one.terminal, n_rewards=one.reward[:, None],
                          n_alive=jnp.ones((2, 1), bool))
    np.testing.assert_allclose(td3.td_target(spec, state, as_n, key), td3.td_target(spec, state, one, key), rtol=1e-6)
    np.testing.assert_allclose(td3.td_target(spec, state, one, key), [0.5 + 0.9 * float(q[0]), 1.0], rtol=1e-6)
