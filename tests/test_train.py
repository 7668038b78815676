"""The compiled trainer: every curriculum variant runs, seeds vmapped = single runs, no recompiles,
resume continues exactly, mismatched checkpoints are refused."""

import csv
import dataclasses
import json
import shutil
from pathlib import Path
from types import SimpleNamespace

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax import config as C
from asp_jax import train
from asp_jax.curricula.asp import ASPState
from asp_jax.program import Program, SeedState
from tests._tiny import TINY
from tests._xla import cpu_model


def tiny(**overrides) -> C.Config:
    return C.from_dict(C.apply_overrides(TINY, overrides), source="<tiny>")


def read_metrics(run_dir):
    with open(run_dir / "metrics.csv") as f:
        return list(csv.DictReader(f))


VARIANTS = {
    "random": {"curriculum.name": "random"},
    "her": {"curriculum.name": "her", "curriculum.her.k": 4},
    "vds": {"curriculum.name": "vds", "curriculum.vds.candidates": 6},
    "mega": {"curriculum.name": "mega", "curriculum.mega.candidates": 5, "curriculum.mega.kde_samples": 7},
    "asp_time_bc_randinit_randgoal_2alices": {
        "curriculum.name": "asp", "curriculum.asp.alice_reward": "time", "curriculum.asp.behaviour_cloning": True,
        "curriculum.asp.random_init": True, "curriculum.asp.random_goal_every": 2, "curriculum.asp.num_alices": 2,
    },
    "asp_sparse_window_hindsight": {"curriculum.name": "asp", "curriculum.asp.alice_reward": "sparse",
                                    "curriculum.asp.dynamic_window": True, "curriculum.hindsight": True,
                                    "ppo.num_minibatches": 2},
    "asp_time_bounded_steps": {"curriculum.name": "asp", "curriculum.asp.alice_reward": "time_bounded",
                               "td3.train_freq": 1, "td3.train_freq_unit": "step", "env.dim": 2,
                               "curriculum.asp.stop": "head"},
    # the thesis's replay proposals (issue 20): prioritized replay with a recency bias, Alice's demonstrations
    # in their own buffer with the imitation loss and Q-filter; Bob's static update blocks
    "asp_per_recent_demo_qfilter": {
        "curriculum.name": "asp", "curriculum.asp.alice_reward": "sparse", "curriculum.asp.demo_buffer": True,
        "curriculum.asp.demo_batch": 4, "curriculum.asp.demo_buffer_size": 64, "td3.bc_coef": 1.0, "td3.per_alpha": 0.6,
        "td3.per_recent": 0.25, "td3.per_recent_window": 50,
    },
    # several Alices kept apart by Stein variational policy gradient (issue 20), 2 slots each
    "asp_svpg_2alices": {"curriculum.name": "asp", "curriculum.asp.alice_reward": "time",
                         "curriculum.asp.num_alices": 2, "curriculum.asp.alices": "svpg",
                         "curriculum.asp.svpg_temperature": 0.5},
    # the thesis-faithful choices together (issue 18)
    "asp_faithful_window_bc_randgoal": {
        "curriculum.name": "asp", "curriculum.asp.alice_reward": "time", "curriculum.asp.dynamic_window": True,
        "curriculum.asp.behaviour_cloning": True, "curriculum.asp.random_goal_every": 3, "curriculum.hindsight": True,
        "curriculum.asp.alice_updates": "episode", "curriculum.asp.window_per": "seed",
        "curriculum.asp.stop_step": "dropped",
        "curriculum.her.terminal": "stored", "ppo.shared_trunk": True, "ppo.num_minibatches": 2,
    },
}


REFERENCE = Path(__file__).parent / "data" / "teacher_metrics.json"
# variants not compared (issue 38): the demonstration rows' random keys moved with their state (drawn from one
# key of the minibatch's, split in two, where the program drew them from two of its own); the faithful
# variant's metrics moved by float rounding: Alice's PPO loss differs in the 4th digit on both seeds' first
# chunk while seed 1's Bob is bit-equal (the same old code compiled at XLA's level 1 instead of 0 differs as
# much), and on seed 0 that rounding reaches Bob's sparse rewards (critic loss 1.05 against 1.00)
NOT_COMPARED = {"asp_per_recent_demo_qfilter": "random keys moved", "asp_faithful_window_bc_randgoal": "rounding"}


def assert_like_reference(name: str, rows: list[dict]) -> None:
    """The variant's metrics equal those committed before teachers became plug-ins (issue 38; written by
    bench/teacher_metrics.py), to rtol 1e-5, where the CPU model is the reference's (float results of
    other CPUs differ in the last bits, and 16 episodes of training amplify them)."""
    ref = json.loads(REFERENCE.read_text())
    if ref["cpu"] != cpu_model() or name in NOT_COMPARED or name not in ref["variants"]:
        return  # (a teacher added since has no values from before)
    want = ref["variants"][name]
    assert len(rows) == len(want)
    for got, exp in zip(rows, want, strict=True):
        for k, v in exp.items():
            if k not in got:  # ASP's columns were in every run's file: NaN, and 0 Alice steps, without Alice
                assert v in ("nan", "0"), f"{name}: column {k} = {v} missing"
                continue
            np.testing.assert_allclose(float(got[k]), float(v), rtol=1e-5, atol=1e-7, err_msg=f"{name}: {k}")


@pytest.mark.parametrize("name", list(VARIANTS))
def test_every_curriculum_variant_runs(tmp_path, name):
    cfg = tiny(**VARIANTS[name])
    summary = train.run(cfg, tmp_path / name, progress_fn=None)
    rows = read_metrics(tmp_path / name)
    assert_like_reference(name, rows)
    assert [(r["seed"], r["episode"]) for r in rows] == [("0", "8"), ("1", "8"), ("0", "16"), ("1", "16")]
    for r in rows:
        assert 0.0 <= float(r["eval_success"]) <= 1.0
        assert 0.0 <= float(r["train_success"]) <= 1.0
        assert int(r["env_steps"]) > 0
    assert summary["episodes"] == 16 and summary["seeds"] == 2
    cur = np.load(tmp_path / name / "curriculum" / "goals_000000008.npz")
    assert cur["goal"].shape == (2, 8, cfg.env.dim) and cur["success"].shape == (2, 8)
    assert list(cur["episode"]) == list(range(8, 16))
    if cfg.curriculum.name == "asp":
        assert all(float(r["alice_ep_len"]) >= 0 for r in rows)
        if cfg.curriculum.asp.random_goal_every:
            # episodes 9..16 (1-based): every k-th gets a random goal (k = 2: the even ones)
            k = cfg.curriculum.asp.random_goal_every
            np.testing.assert_array_equal(cur["from_alice"][0], [(e + 1) % k != 0 for e in range(8, 16)])
        else:
            assert cur["from_alice"].all()
        if cfg.curriculum.asp.dynamic_window:
            w = float(rows[-1]["alice_window"])
            assert 1.0 <= w <= cfg.ppo.max_steps
    elif cfg.curriculum.name in ("vds", "mega"):
        assert cur["from_alice"].all()  # the teacher's goals
    else:
        assert not cur["from_alice"].any()
    # the goal-diversity columns, recomputed in NumPy from the chunk's curriculum file
    grid = Program.build(cfg).goal_grid
    for s, r in zip((0, 1), rows[2:], strict=True):
        g, ok, mine = cur["goal"][s], cur["success"][s], cur["from_alice"][s]
        cell = np.clip(np.floor((g - grid.lo) / (grid.hi - grid.lo) * grid.cells), 0, grid.cells - 1).astype(int)
        flat = np.ravel_multi_index(tuple(cell.T), (grid.cells,) * g.shape[1])
        counts = np.bincount(flat[grid.target[flat]], minlength=grid.target.size)
        p = counts[counts > 0] / counts.sum()
        assert float(r["goal_coverage"]) == pytest.approx((counts > 0).sum() / grid.target.sum())
        assert float(r["goal_entropy"]) == pytest.approx(-(p * np.log(p)).sum(), abs=1e-6)
        if mine.any():
            assert float(r["alice_goal_success"]) == pytest.approx(ok[mine].mean())
        else:
            assert r["alice_goal_success"] == "nan"


@pytest.mark.parametrize("name, relabels", [("random", False), ("her", True), ("asp_sparse_window_hindsight", True),
                                            ("asp_time_bounded_steps", False)])
def test_bob_minibatches_are_relabelled_exactly_with_her_or_hindsight(name, relabels):
    prog = Program.build(tiny(**VARIANTS[name]))
    state = jax.eval_shape(prog.init, np.int32(0))
    batch, _ = jax.eval_shape(prog.sample_minibatch, state.buffer, state.teacher, jax.random.PRNGKey(0))
    assert ("relabelled" in batch) == relabels


def test_demo_rows_come_last_once_alice_has_demonstrated_and_updates_write_priorities():
    """Bob's minibatch with a demonstration buffer: the teacher's rows of his replay, then demo_batch rows
    of the demo buffer flagged ``demo`` (rows of his replay, unflagged, while it is empty); prioritized
    replay gives the replay's rows importance weights (demo rows 1), and Bob's updates of an iteration
    write new priorities (every row starts at the largest, 1)."""
    prog = Program.build(tiny(**VARIANTS["asp_per_recent_demo_qfilter"]))
    st = jax.jit(prog.init)(np.int32(0))
    rows, idx = jax.jit(prog.sample_minibatch)(st.buffer, st.teacher, jax.random.PRNGKey(0))
    assert rows["obs"].shape[0] == 16 and idx.shape == (12,) and not bool(jnp.any(rows["demo"]))
    step = jax.jit(prog.iteration)
    for _ in range(6):
        st, m = step(st)
    assert int(st.teacher.demo.size) > 0 and int(st.buffer.size) > 0  # Bob's sparse-reward failures give demos
    rows, idx = jax.jit(prog.sample_minibatch)(st.buffer, st.teacher, jax.random.PRNGKey(1))
    np.testing.assert_array_equal(rows["demo"], np.arange(16) >= 12)
    np.testing.assert_array_equal(rows["weight"][12:], 1.0)
    assert float(jnp.max(rows["weight"])) == pytest.approx(1.0)
    demo_obs = np.asarray(st.teacher.demo.data["obs"][: int(st.teacher.demo.size)])
    assert all(any(np.array_equal(o, d) for d in demo_obs) for o in np.asarray(rows["obs"][12:]))
    leaves = np.asarray(st.buffer.priority.nodes[2**st.buffer.priority.tree_depth - 1:])[: int(st.buffer.size)]
    assert int(m["td3_updates"]) > 0 and np.any(leaves != leaves.max())  # updates wrote TD-error priorities
    assert np.isfinite(float(m["td3_bc_loss"])) and 0.0 <= float(m["td3_q_filter_kept"]) <= 1.0


def test_asp_reset_restarts_every_alice_every_k_iterations():
    """Issue 40's periodic reset: Alice's PPO step counter runs 1, then 0 after the 2nd iteration (fresh
    parameters), with ``alice_resets`` 0 then 1; her parameters after the reset differ from before it."""
    prog = Program.build(tiny(**{"curriculum.name": "asp_reset", "curriculum.asp_reset.alice_reward": "time",
                                 "curriculum.asp_reset.reset_every": 2}))
    st = jax.jit(prog.init)(np.int32(0))
    step = jax.jit(prog.iteration)
    st, m1 = step(st)
    before = st.teacher.alices.params
    st, m2 = step(st)
    assert int(st.teacher.alices.step[0]) == 0
    assert (float(m1["alice_resets"]), float(m2["alice_resets"])) == (0.0, 1.0)
    after = jax.tree.leaves(st.teacher.alices.params)
    assert any(bool(jnp.any(a != b)) for a, b in zip(jax.tree.leaves(before), after, strict=True))
    st, _ = step(st)
    assert int(st.teacher.alices.step[0]) == 1


def test_asp_curious_bonus_is_its_forward_models_error_and_the_model_learns():
    """Issue 40's curiosity-driven Alice: the model's loss falls as it trains, and the bonus Alice's reward
    reads is bonus_coef x its error on the executed moves."""
    prog = Program.build(tiny(**{"curriculum.name": "asp_curious", "curriculum.asp_curious.alice_reward": "time",
                                 "curriculum.asp_curious.bonus_coef": 0.5, "curriculum.asp_curious.model_lr": 0.01}))
    st = jax.jit(prog.init)(np.int32(0))
    step = jax.jit(prog.iteration)
    losses = []
    for _ in range(8):
        st, m = step(st)
        losses.append(float(m["curiosity_loss"]))
    assert losses[-1] < 0.8 * losses[0]  # (0.65 x on the AMD EPYC; Alice's moves change between iterations)
    # the hook Alice's reward reads: 0.5 x the model's squared error, by hand, on executed moves only
    teacher, rng = prog.teacher, np.random.default_rng(0)
    d, a = prog.env.obs_dim, prog.env.action_dim
    traj = SimpleNamespace(env_obs=jnp.asarray(rng.normal(size=(2, 3, d)), jnp.float32),
                           env_action=jnp.asarray(rng.uniform(-1, 1, (2, 3, a)), jnp.float32),
                           env_next_obs=jnp.asarray(rng.normal(size=(2, 3, d)), jnp.float32),
                           moved=jnp.asarray([[True, True, False], [True, False, False]]))
    mask = jnp.asarray([[True, False, True], [True, True, True]])
    got = np.asarray(teacher.bonus(st.teacher, traj, mask))
    pred = teacher.model_net.apply(st.teacher.model[0], jnp.concatenate([traj.env_obs, traj.env_action], -1))
    want = 0.5 * np.mean((np.asarray(pred) - np.asarray(traj.env_next_obs - traj.env_obs)) ** 2, -1)
    np.testing.assert_allclose(got, np.where(np.asarray(mask & traj.moved), want, 0.0), rtol=1e-5)
    assert (got[0, 0] > 0) and got[0, 1] == 0.0 and got[1, 1] == 0.0


def test_asp_past_plays_past_alices_and_scores_against_past_bobs():
    """Issue 40's past opponents, every slot past after the first snapshot: iteration 1 is ASP and snapshots
    the updated Alice; in iteration 2 no slot is the current Alice's (left out of her update) and every
    Alice reward is a past Bob's, whose episodes count as the teacher's env steps."""
    prog = Program.build(tiny(**{"curriculum.name": "asp_past", "curriculum.asp_past.alice_reward": "time",
                                 "curriculum.asp_past.snapshot_every": 1, "curriculum.asp_past.pool_size": 2,
                                 "curriculum.asp_past.past_alice_share": 1.0,
                                 "curriculum.asp_past.past_bob_share": 1.0}))
    st = jax.jit(prog.init)(np.int32(0))
    step = jax.jit(prog.iteration)
    st, m1 = step(st)
    assert bool(m1["from_alice"].all()) and float(m1["past_bob_slots"]) == 0.0 and int(st.teacher.snapshots) == 1
    for pool, now in zip(jax.tree.leaves(st.teacher.alice_pool.params), jax.tree.leaves(st.teacher.alices.params),
                         strict=True):
        np.testing.assert_array_equal(pool[0], now[0])
    steps_before = int(st.teacher.env_steps)
    st, m2 = step(st)
    assert not bool(m2["from_alice"].any()) and float(m2["past_bob_slots"]) == 1.0
    assert int(st.teacher.env_steps) > steps_before  # the past Bobs' episodes (Alice's own moves: none counted)
    assert int(st.teacher.snapshots) == 2
    with pytest.raises(C.ConfigError, match="asp_past.num_alices = 2"):
        tiny(**{"curriculum.name": "asp_past", "curriculum.asp_past.num_alices": 2})


def test_the_program_holds_bob_his_replay_and_an_opaque_teacher_state():
    """SeedState names no teacher; ASP's Alices, windows, counters and demonstrations are ASPState's."""
    assert [f.name for f in dataclasses.fields(SeedState)] == [
        "key", "bob", "buffer", "teacher", "iteration", "env_steps", "evaluations", "train_freq"]
    assert jax.eval_shape(Program.build(tiny()).init, np.int32(0)).teacher is None
    state = jax.eval_shape(Program.build(tiny(**VARIANTS["asp_per_recent_demo_qfilter"])).init, np.int32(0))
    assert isinstance(state.teacher, ASPState) and state.teacher.demo is not None
    state = jax.eval_shape(Program.build(tiny(**VARIANTS["asp_svpg_2alices"])).init, np.int32(0))
    assert state.teacher.demo is None and state.teacher.window.shape == (4,)


def _chunk_once(cfg, seeds):
    prog = Program.build(cfg)
    seeds = np.asarray(seeds, np.int32)
    state = train.init_state(prog, None, seeds)
    compiled, _ = train.compile_chunk(prog, state, seeds)
    return compiled(state, seeds)


def test_vmapped_seed_equals_single_run():
    cfg = tiny(**VARIANTS["asp_time_bc_randinit_randgoal_2alices"])
    both, out_both = _chunk_once(cfg, [3, 4])
    one, out_one = _chunk_once(cfg, [4])
    pick = lambda tree, i: jax.tree.map(lambda x: np.asarray(x[i]), tree)
    # not bitwise: XLA may vectorise a batch of 2 and of 1 differently (1 ulp in one goal coordinate seen
    # with the CPU fusion emitters off)
    np.testing.assert_allclose(pick(out_both["iter"]["goal"], 1), pick(out_one["iter"]["goal"], 0), rtol=1e-6,
                               atol=1e-6)
    for a, b in zip(jax.tree.leaves(pick(both.bob, 1)), jax.tree.leaves(pick(one.bob, 0))):
        np.testing.assert_allclose(a, b, rtol=2e-4, atol=2e-5)
    for a, b in zip(jax.tree.leaves(pick(both.teacher, 1)), jax.tree.leaves(pick(one.teacher, 0))):
        np.testing.assert_allclose(a, b, rtol=2e-4, atol=2e-5)
    # and the seeds differ from each other
    assert not np.allclose(pick(out_both["iter"]["goal"], 0), pick(out_both["iter"]["goal"], 1))


def test_static_update_loop_equals_general_loop():
    """The UR3e configs' loop (a static count of td3.update_block) trains as the general one (traced
    count, td3.update's delayed actor under vmap): same learner, metrics and evaluations."""
    prog = Program.build(tiny(**VARIANTS["her"]))
    assert prog.static_updates == 8  # train_freq 2 x B 4, a multiple of the delay 2
    general = dataclasses.replace(prog, traced_train_freq=True)
    assert general.static_updates is None
    assert Program.build(tiny(**VARIANTS["asp_time_bounded_steps"])).static_updates is None  # step unit
    assert Program.build(tiny(**{"td3.train_freq": 1.25})).static_updates is None  # 5 updates: odd
    seeds = np.asarray([0, 1], np.int32)
    results = []
    for p in (prog, general):
        state = train.init_state(p, None, seeds)
        compiled, _ = train.compile_chunk(p, state, seeds)
        state, _ = compiled(state, seeds)
        state, out = compiled(state, seeds)
        results.append((state, out))
    (s_static, o_static), (s_general, o_general) = results
    for a, b in zip(jax.tree.leaves(s_static.bob), jax.tree.leaves(s_general.bob), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-4, atol=1e-5)
    it_s, it_g = o_static["iter"], o_general["iter"]
    np.testing.assert_array_equal(it_s["td3_updates"], it_g["td3_updates"])
    assert int(np.sum(it_s["td3_updates"])) == 2 * 2 * 8  # 2 seeds x 2 iterations x 8
    for k in ("td3_critic_loss", "td3_actor_loss", "td3_q"):
        np.testing.assert_allclose(it_s[k], it_g[k], rtol=1e-4, atol=1e-5)
    np.testing.assert_allclose(o_static["eval"]["final_distance"], o_general["eval"]["final_distance"], atol=1e-5)


def test_no_recompile_between_chunks(tmp_path, monkeypatch):
    """The chunk is traced once, and after the first chunk nothing compiles: XLA's backend compile event
    (``jax.monitoring``) fires for no program between the first chunk's ``progress_fn`` and the last's."""
    traces, compiles, at_chunk = {"n": 0}, [], {}
    original = Program.chunk

    def counting(self, st, seed):
        traces["n"] += 1
        return original(self, st, seed)

    def on_event(event, _secs, **_):
        if event == "/jax/core/compile/backend_compile_duration":
            compiles.append(event)

    monkeypatch.setattr(Program, "chunk", counting)
    jax.monitoring.register_event_duration_secs_listener(on_event)
    try:
        cfg = tiny(**{"curriculum.name": "random", "train.episodes": 32, "train.checkpoint_every": 0})
        train.run(cfg, tmp_path / "r",
                  progress_fn=lambda info: at_chunk.__setitem__(info["chunk"], len(compiles)))
        before = len(compiles)
        jax.jit(lambda x: x * 1.2345 - 0.5)(jnp.arange(7.0)).block_until_ready()  # the listener sees compiles
        assert len(compiles) > before
    finally:
        jax.monitoring.unregister_event_duration_listener(on_event)
    assert len(read_metrics(tmp_path / "r")) == 8  # 4 chunks x 2 seeds
    assert traces["n"] == 1
    assert at_chunk[4] == at_chunk[1], at_chunk  # nothing compiled after the first chunk


def _strip_wall(rows):
    return [{k: v for k, v in r.items() if k != "wall_time"} for r in rows]


def test_resume_continues_exactly_and_refuses_changed_config(tmp_path):
    cfg = tiny(**VARIANTS["asp_sparse_window_hindsight"], **{"train.episodes": 24})
    train.run(cfg, tmp_path / "full", progress_fn=None)

    # Stop after the first chunk through the host loop's progress callback, then resume.
    seen = []

    def stop_after_one(info):
        seen.append(info)
        return False

    s = train.run(cfg, tmp_path / "cut", progress_fn=stop_after_one)
    assert s["stopped_early"] and s["episodes"] == 8 and len(seen) == 1
    assert seen[0]["episodes"] == 8 and seen[0]["eval_success"].shape == (2,) and len(seen[0]["rows"]) == 2
    assert len(read_metrics(tmp_path / "cut")) == 2
    # a run directory of before issue 38's last part holds the single-task keys in its resolved config
    saved = (tmp_path / "cut" / "config.yaml").read_text()
    (tmp_path / "cut" / "config.yaml").write_text(saved.replace("train:\n", "train:\n  agent: td3\n", 1)
                                                  .replace("ppo:\n", "ppo:\n  rollout_steps: 2048\n", 1))
    train.resume(tmp_path / "cut", progress_fn=None)
    assert _strip_wall(read_metrics(tmp_path / "cut")) == _strip_wall(read_metrics(tmp_path / "full"))
    for f in sorted((tmp_path / "full" / "curriculum").glob("*.npz")):
        a, b = np.load(f), np.load(tmp_path / "cut" / "curriculum" / f.name)
        for k in a.files:
            np.testing.assert_array_equal(a[k], b[k])

    # A finished 8-episode run extended to 24 episodes equals the 24-episode run; it cannot be cut below
    # what its checkpoint holds, and --episodes changes nothing else.
    short = tiny(**VARIANTS["asp_sparse_window_hindsight"], **{"train.episodes": 8})
    train.run(short, tmp_path / "ext", progress_fn=None)
    train.resume(tmp_path / "ext", progress_fn=None, episodes=24)
    assert _strip_wall(read_metrics(tmp_path / "ext")) == _strip_wall(read_metrics(tmp_path / "full"))
    assert C.load(tmp_path / "ext" / "config.yaml") == cfg
    with pytest.raises(train.RunError, match="fewer than the 24 episodes"):
        train.resume(tmp_path / "ext", progress_fn=None, episodes=16)

    # A run directory whose config was edited after the checkpoint is refused.
    cfg_file = tmp_path / "full" / "config.yaml"
    cfg_file.write_text(cfg_file.read_text().replace("actor_lr: 0.0001", "actor_lr: 0.0002"))
    with pytest.raises(train.RunError, match="different config .*td3.actor_lr"):
        train.resume(tmp_path / "full", progress_fn=None)
    with pytest.raises(train.RunError, match="different config .*td3.actor_lr"):
        train.resume(tmp_path / "full", progress_fn=None, episodes=32)


def test_existing_run_dir_is_not_overwritten(tmp_path):
    cfg = tiny(**{"curriculum.name": "random", "train.episodes": 8})
    train.run(cfg, tmp_path / "r", progress_fn=None)
    with pytest.raises(train.RunError, match="already holds a run"):
        train.run(cfg, tmp_path / "r", progress_fn=None)
    # a checkpoint whose meta has no state layout is one of an asp_jax before issue 38 (ASP's state in the
    # program's fields): resuming it is refused in one line, not an orbax traceback
    from asp_jax import checkpoint

    _, state, chunk = train.restore(tmp_path / "r")
    checkpoint.save(tmp_path / "r", chunk + 1, state, {"chunk": chunk, "config": C.to_dict(cfg), "wall_time": 1.0})
    with pytest.raises(train.RunError, match=r"checkpoint 2 holds the training state in layout 1 .* layout 2"):
        train.resume(tmp_path / "r", progress_fn=None, episodes=16)


def test_a_checkpoint_written_before_a_state_field_resumes_where_its_option_is_off(tmp_path):
    """Fields added to Bob's state since a checkpoint was written (``critic_stats`` of td3.crossq, ``obs_stats``
    of td3.obs_norm) are None in a run without their option: a checkpoint whose tree lacks them (as an asp_jax
    before them wrote it) resumes to the same metrics; one that lacks an array is still refused."""
    from asp_jax import rundir
    from asp_jax.program import STATE_LAYOUT

    cfg = tiny(**{"curriculum.name": "random", "train.seeds": 1})
    train.run(cfg, tmp_path / "full", progress_fn=None)
    train.run(cfg, tmp_path / "cut", progress_fn=lambda info: False)
    _, state, chunk = train.restore(tmp_path / "cut")
    assert state.bob.critic_stats is None and state.bob.obs_stats is None
    for name, drop in (("old", ("critic_stats", "obs_stats")), ("broken", ("critic_stats", "step"))):
        bob = {f.name: getattr(state.bob, f.name) for f in dataclasses.fields(state.bob) if f.name not in drop}
        shutil.copytree(tmp_path / "cut", tmp_path / name)
        shutil.rmtree(tmp_path / name / "checkpoints" / str(chunk))
        rundir.save_checkpoint(tmp_path / name, chunk, state.replace(bob=bob), cfg, 1.0, STATE_LAYOUT)
    train.resume(tmp_path / "old", progress_fn=None)
    assert _strip_wall(read_metrics(tmp_path / "old")) == _strip_wall(read_metrics(tmp_path / "full"))
    with pytest.raises(train.RunError, match="does not match this program's state"):
        train.resume(tmp_path / "broken", progress_fn=None)


def test_seed_ids_train_a_subset_equal_to_the_seeds_trained_together_and_plots_combine_them(tmp_path):
    """Issue 18: a 3-seed config split into --seed-ids 0,2 and 1 gives each seed's metrics as the 3-seed run
    (to float tolerance: other programs), and plots read the two directories as one 3-seed run."""
    from asp_jax import rundir
    from asp_jax.apps import plots

    cfg = tiny(**VARIANTS["her"], **{"train.seeds": 3, "train.seed": 7})
    train.run(cfg, tmp_path / "all", progress_fn=None)
    for name, ids in (("a", [0, 2]), ("b", [1])):
        s = train.run(cfg.replace(**{"train.seed_ids": ids}), tmp_path / name, progress_fn=None)
        assert s["seeds"] == len(ids)
        assert rundir.read_config(tmp_path / name).train.seed_ids == tuple(ids)
    full = rundir.read_rows(tmp_path / "all")
    parts = rundir.read_rows(tmp_path / "a") + rundir.read_rows(tmp_path / "b")
    assert sorted({r["seed"] for r in rundir.read_rows(tmp_path / "a")}) == [7, 9]
    key = lambda r: (r["seed"], r["episode"])
    full, parts = sorted(full, key=key), sorted(parts, key=key)
    assert [key(r) for r in full] == [key(r) for r in parts]
    for col in ("env_steps", "eval_success", "td3_critic_loss", "td3_q", "bob_ep_len"):
        np.testing.assert_allclose([r[col] for r in parts], [r[col] for r in full], rtol=2e-3, atol=1e-4,
                                   err_msg=col)
    (merged,) = plots.load_runs([tmp_path / "a", tmp_path / "b"])
    (whole,) = plots.load_runs([tmp_path / "all"])
    assert merged.seeds.tolist() == [7, 8, 9] and merged.parts == [tmp_path / "a", tmp_path / "b"]
    np.testing.assert_allclose(merged.table["eval_success"], whole.table["eval_success"], atol=1e-4)
    with pytest.raises(ValueError, match="repeat seeds"):
        plots.load_runs([tmp_path / "a", tmp_path / "a"])
    # asp-jax eval DIR_A DIR_B: one table over the three seeds, each part as evaluated alone
    from asp_jax.apps import eval_cmd
    from asp_jax.errors import UserError

    both = eval_cmd.evaluate_runs([tmp_path / "a", tmp_path / "b"], goals=2)
    alone = eval_cmd.evaluate_run(tmp_path / "b", goals=2)
    assert sorted(both["last_evaluation_reproduced"]) == [7, 8, 9]
    np.testing.assert_equal([r for r in both["rows"] if r["seed"] == 8], alone["rows"])  # NaN: no success
    assert {m["seeds"] for m in both["summary"]} == {3}
    with pytest.raises(UserError, match="repeat seeds"):
        eval_cmd.evaluate_runs([tmp_path / "a", tmp_path / "a"], goals=2)
    (tmp_path / "c").mkdir()
    text = (tmp_path / "b" / "config.yaml").read_text()
    (tmp_path / "c" / "config.yaml").write_text(text.replace("actor_lr: 0.0001", "actor_lr: 0.0002"))
    with pytest.raises(UserError, match="one config"):
        eval_cmd.evaluate_runs([tmp_path / "a", tmp_path / "c"], goals=2)
    with pytest.raises(C.ConfigError, match="distinct seed indices below train.seeds"):
        cfg.replace(**{"train.seed_ids": [3]})


def test_compilation_is_announced_before_the_first_chunk(tmp_path, capsys):
    """Without a terminal the progress output says that it compiles, then how long it took, then the bar."""
    train.run(tiny(**{"curriculum.name": "random"}), tmp_path / "r")
    out = capsys.readouterr().out.splitlines()
    assert out[0] == train.COMPILING + " ..."
    assert out[1].startswith("compiled in ") and out[1].endswith(" s") and float(out[1].split()[2]) > 0
    assert "16/16 episodes" in out[2]


@pytest.mark.parametrize("teacher", ["her", "random"])
def test_n_step_returns_train_with_and_without_relabelling(tmp_path, teacher):
    """td3.n_step = 3 (issue 42) runs end to end under HER and plain random goals; the losses are finite."""
    cfg = tiny(**{"curriculum.name": teacher, "td3.n_step": 3, "train.seeds": 1})
    train.run(cfg, tmp_path / teacher, progress_fn=None)
    rows = read_metrics(tmp_path / teacher)
    assert len(rows) == 2 and all(np.isfinite(float(r["td3_critic_loss"])) for r in rows)


ISSUE_42_OPTIONS = {
    "c51_layernorm_obs_norm": {"td3.num_atoms": 11, "td3.v_min": -5.0, "td3.v_max": 0.0, "td3.critic_layernorm": True,
                               "td3.obs_norm": True},
    # CrossQ with n-step returns and the normaliser; its renormalisation starts within the first chunk
    "crossq_n_step_obs_norm": {"td3.crossq": True, "td3.crossq_warmup": 4, "td3.n_step": 3, "td3.obs_norm": True},
}


@pytest.mark.parametrize("opts", ISSUE_42_OPTIONS.values(), ids=ISSUE_42_OPTIONS.keys())
def test_bob_options_of_issue_42_train_and_resume_exactly(tmp_path, opts):
    """A C51 critic with LayerNorm and observation normalisation, and CrossQ with n-step returns (issue 42),
    train under HER, and a run cut after its first chunk resumes to the same metrics: the normaliser's and
    the batch renormalisation's statistics are saved and restored."""
    cfg = tiny(**{"curriculum.name": "her", "train.seeds": 1}, **opts)
    train.run(cfg, tmp_path / "full", progress_fn=None)
    s = train.run(cfg, tmp_path / "cut", progress_fn=lambda info: False)
    assert s["stopped_early"]
    train.resume(tmp_path / "cut", progress_fn=None)
    rows = read_metrics(tmp_path / "full")
    assert len(rows) == 2 and all(np.isfinite(float(r["td3_critic_loss"])) for r in rows)
    assert _strip_wall(read_metrics(tmp_path / "cut")) == _strip_wall(rows)
    if cfg.td3.crossq:  # the batch renormalisation's statistics are in the checkpoint, past their warm-up
        steps = train.restore(tmp_path / "cut")[1].bob.critic_stats["VmapMLP_0"]["BatchRenorm_0"]["steps"]
        assert int(np.min(steps)) > cfg.td3.crossq_warmup


def test_the_ur3e_trains_with_the_chain_physics(tmp_path):
    """``env.physics: chain`` (the UR3e program without MJX, issue 39) trains under HER for two chunks, with
    finite losses and an evaluation success in [0, 1]."""
    cfg = C.from_dict({"name": "ur3e_chain", "env": {"name": "ur3e", "init": "random", "physics": "chain"},
                       "td3": {"hidden": 16, "max_steps": 10, "batch_size": 16, "buffer_size": 500, "train_freq": 2,
                               "train_freq_unit": "episode"},
                       "curriculum": {"name": "her"},
                       "train": {"episodes": 8, "num_envs": 2, "eval_every": 4, "eval_goals": 2, "seeds": 1}})
    train.run(cfg, tmp_path / "r", progress_fn=None)
    rows = read_metrics(tmp_path / "r")
    assert [int(r["episode"]) for r in rows] == [4, 8]
    assert all(np.isfinite(float(r["td3_critic_loss"])) and 0.0 <= float(r["eval_success"]) <= 1.0 for r in rows)
