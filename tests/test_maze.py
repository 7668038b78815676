"""The point-mass U-maze (issue 40 (c)): moves by hand, no tunnelling, goals uniform over the free area,
the fixed stratified evaluation, the Gymnasium twin equal to the JAX env, and a HER run whose metrics.csv
holds success per subspace consistent with the overall success."""

import csv

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax import config as C
from asp_jax import train
from asp_jax.apps import gym as G
from asp_jax.envs import maze_task as T
from asp_jax.envs.maze import PointMaze
from tests._tiny import TINY


def test_moves_by_hand_slide_along_the_wall():
    # in the bend, right of the wall's end at x = 0.5: a full move left would end inside it, so x stays
    np.testing.assert_allclose(T.move(np.float32([0.52, 0.0]), np.float32([-1.0, 0.0])), [0.52, 0.0])
    np.testing.assert_allclose(T.move(np.float32([0.6, 0.0]), np.float32([-1.0, 0.0])), [0.55, 0.0], atol=1e-7)
    # below the wall moving up-right: x moves, y stops on the wall's face (y = -0.25 is outside: strict)
    p = T.move(np.float32([-1.0, -0.3]), np.float32([1.0, 1.0]))
    np.testing.assert_allclose(p, [-0.95, -0.25], atol=1e-7)
    np.testing.assert_allclose(T.move(p, np.float32([1.0, 1.0])), [-0.9, -0.25], atol=1e-7)  # slides along it
    # non-finite actions as the point mass: NaN -> 0, +-inf -> the bound; the box clips
    np.testing.assert_allclose(T.move(np.float32([1.48, 0.0]), np.float32([np.inf, np.nan])), [1.5, 0.0])


def test_random_walks_never_enter_the_wall():
    rng = np.random.default_rng(0)
    pos = np.stack([T.from_unit(u) for u in rng.random((256, 3))])
    for a in rng.uniform(-1.0, 1.0, (400, 256, 2)).astype(np.float32):
        pos = T.move(pos, a)
        assert not T.in_box(pos, T.WALL).any()
    assert np.all(np.abs(pos) <= T.BOUND)
    # and the JAX module takes the same moves
    p = jnp.asarray(pos)
    a = jnp.asarray(rng.uniform(-1.0, 1.0, (256, 2)).astype(np.float32))
    np.testing.assert_array_equal(np.asarray(T.move(p, a)), T.move(pos, np.asarray(a)))


def test_goals_are_uniform_over_the_free_area():
    g = T.from_unit(np.random.default_rng(1).random((40_000, 3)))
    assert not T.in_box(g, T.WALL).any() and np.all(np.abs(g) <= T.BOUND)
    hard_area = np.prod(T.HARD[1] - T.HARD[0])
    assert np.mean(T.is_hard(g)) == pytest.approx(hard_area / T.AREAS.sum(), abs=0.006)  # 1.5625 / 8
    assert np.mean(g[:, 1] < -0.25) == pytest.approx(3.75 / 8, abs=0.008)  # the lower arm's share
    env = PointMaze()
    jg = jax.vmap(env.sample_goal)(jax.random.split(jax.random.PRNGKey(0), 4000))
    assert not np.asarray(T.in_box(jg, T.WALL)).any()


def test_evaluation_goals_are_fixed_and_stratified():
    g = T.evaluation_goals(50)
    assert g.shape == (50, 2) and T.is_hard(g[:10]).all() and not T.is_hard(g[10:]).any()
    np.testing.assert_array_equal(g, T.evaluation_goals(50))
    assert not T.in_box(g, T.WALL + np.float32([[-0.05], [0.05]])).any()
    np.testing.assert_array_equal(np.asarray(PointMaze().evaluation_goals(50)), g)
    success = jnp.asarray([True] * 5 + [False] * 5 + [True] * 40)
    m = PointMaze().eval_metrics(jnp.asarray(g), success)
    assert float(m["success_hard"]) == 0.5 and float(m["success_easy"]) == 1.0


def test_gymnasium_twin_takes_the_jax_envs_steps():
    env, jenv = G.PointMazeEnv(), PointMaze()
    goal = np.float32([-1.0, 1.0])
    obs, _ = env.reset(options={"goal": goal})
    np.testing.assert_array_equal(obs["observation"], T.HOME)
    js = jenv.reset(jax.random.PRNGKey(0), goal=jnp.asarray(goal))
    rng = np.random.default_rng(2)
    for a in rng.uniform(-1.5, 1.5, (300, 2)).astype(np.float32):
        obs, r, term, _, info = env.step(a)
        js = jenv.step(js, jnp.asarray(a))
        np.testing.assert_allclose(obs["observation"], np.asarray(js.obs), atol=1e-6)
        assert r == float(js.reward) and term == bool(js.done) and info["is_success"] == bool(js.info["success"])
    bad = env.step(np.float32([np.nan, 0.0]))
    assert bad[2] and bad[4]["nan"] and bool(jenv.step(js, jnp.float32([jnp.nan, 0.0])).info["nan"])


def test_her_focus_on_the_maze_writes_success_per_subspace(tmp_path):
    """The non-uniform HER teacher (issue 40) trains on the maze: the subspace columns add up to the overall
    success, and its failure average is a share."""
    cfg = C.from_dict(C.apply_overrides(TINY, {"env.name": "maze", "env.init": "random", "curriculum.name": "her_focus",
                                               "curriculum.her_focus.candidates": 4, "train.eval_goals": 10}),
                      source="<maze>")
    train.run(cfg, tmp_path / "maze", progress_fn=None)
    with open(tmp_path / "maze" / "metrics.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4
    for r in rows:  # 2 of the 10 evaluation goals are hard
        hard, easy, total = (float(r[k]) for k in ("eval_success_hard", "eval_success_easy", "eval_success"))
        assert 0.0 <= hard <= 1.0 and 0.0 <= easy <= 1.0
        assert total == pytest.approx((2 * hard + 8 * easy) / 10, abs=1e-6)
        assert 0.0 < float(r["focus_failure"]) <= 1.0
    from asp_jax.apps import plots  # plot --table --metric eval_success_hard: the column is known to readers
    (row,) = plots.summary_table([tmp_path / "maze"], column="eval_success_hard")
    last = [float(r["eval_success_hard"]) for r in rows[2:]]
    assert row["eval_success_hard_mean"] == pytest.approx(np.mean(last))
    written = {p.name for p in plots.plot_runs([tmp_path / "maze"], tmp_path / "plots")}
    assert {"eval_success_hard.png", "eval_success_easy.png", "goal_entropy.png"} <= written
