"""The UR3e with a hard region, the goals near the base (issue 40 (b)): the label in NumPy and JAX, the fixed stratified
evaluation (reachable, the same in the MJX env, the trainer's evaluation, the Gymnasium twin and
``asp-jax eval``), the subspace
columns of an evaluation, and the option refused by name."""

import gymnasium
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import asp_jax  # noqa: F401  (XLA flags before jax initialises)
from asp_jax import config as C
from asp_jax import eval_cmd
from asp_jax import gym as G
from asp_jax.envs.ur3e import UR3e, load_mj_model, task
from asp_jax.evaluate import fixed_goals
from tests._ik import ik_distance


def test_the_label_by_hand_in_numpy_and_jax():
    g = np.float32([[0.0, 0.2, 0.1], [0.1, 0.0, 0.27], [0.0, 0.31, 0.0], [0.15, 0.15, 0.15], [0.2, 0.2, 0.2]])
    want = [True, True, False, True, False]  # |g| < 0.3: 0.22, 0.29, 0.31, 0.26, 0.35
    assert task.is_hard(g).tolist() == want
    assert np.asarray(jax.jit(task.is_hard)(jnp.asarray(g))).tolist() == want


def test_evaluation_goals_are_fixed_stratified_and_reachable():
    g = task.evaluation_goals(50)
    assert g.shape == (50, 3) and g.dtype == np.float32
    assert task.is_hard(g[:10]).all() and not task.is_hard(g[10:]).any()
    np.testing.assert_array_equal(g, task.evaluation_goals(50))
    assert task.in_goal_space(g).all()
    rim = (np.linalg.norm(g[:, :2], axis=-1) >= task.RIM_RHO) & (g[:, 2] < task.RIM_Z)
    assert not rim.any()  # the out-of-reach rim at table height is left out
    mj = load_mj_model()
    dist = np.array([ik_distance(mj, x, seed=i) for i, x in enumerate(g)])
    assert (dist < 0.005).all(), dist.max()  # found within 1 mm on 2026-12-22


def test_mjx_env_evaluates_on_the_fixed_set_with_subspace_columns():
    env = UR3e(init="home", goal_sampler="uniform", hard_region="near_base")
    np.testing.assert_array_equal(np.asarray(env.evaluation_goals(50)), task.evaluation_goals(50))
    success = jnp.asarray([True] * 3 + [False] * 7 + [True] * 40)
    m = env.eval_metrics(env.evaluation_goals(50), success)
    assert float(m["success_hard"]) == pytest.approx(0.3) and float(m["success_easy"]) == 1.0
    plain = UR3e()
    assert plain.evaluation_goals(50) is None and plain.eval_metrics(env.evaluation_goals(50), success) == {}
    # evaluate_bob evaluates on fixed_goals where there are some (tests/test_maze.py runs it on the maze; an
    # MJX rollout compiles for ~2 min on 2 cores, too long for the suite)
    np.testing.assert_array_equal(np.asarray(fixed_goals(env, 10)), task.evaluation_goals(10))
    assert fixed_goals(plain, 10) is None


def test_gymnasium_twin_and_eval_command_use_the_same_goals():
    env = gymnasium.make("asp_jax/UR3eNearBase-v0").unwrapped
    assert isinstance(env, G.UR3eReachEnv) and env.goal_sampler == "uniform"
    np.testing.assert_array_equal(env.evaluation_goals(20), task.evaluation_goals(20))
    hard = task.evaluation_goals(5)[0]
    _, info = env.reset(seed=0, options={"goal": hard})
    assert info == {**info, "hard_goal": True}
    assert "hard_goal" not in G.UR3eReachEnv().reset(seed=0)[1]
    cfg = C.from_dict({"env": {"name": "ur3e", "goal_sampler": "uniform", "hard_region": "near_base"}}, source="<t>")
    assert [label for label, _ in eval_cmd._env_variants(cfg)] == ["fixed"]
    plain = C.from_dict({"env": {"name": "ur3e"}}, source="<t>")
    assert [label for label, _ in eval_cmd._env_variants(plain)] == ["spherical", "uniform"]


def test_a_bad_hard_region_is_refused_by_name():
    with pytest.raises(C.ConfigError, match="hard_region"):
        C.from_dict({"env": {"name": "ur3e", "hard_region": "wall"}}, source="<t>")
    with pytest.raises(ValueError, match="hard_region"):
        UR3e(hard_region="wall")
