"""The UR3e with a hard region (issue 40). Near the base ((b)): the label in NumPy and JAX, the fixed
stratified evaluation (reachable, the same in the MJX env, the trainer's evaluation, the Gymnasium twin and
``asp-jax eval``), the subspace columns of an evaluation, and the option refused by name. The box ((a)): its
walls and inside by hand, the capsule check by hand in NumPy and JAX, its evaluation goals reachable without
touching a wall, and a wall ending the episode as a failure in MJX and in MuJoCo C."""

import gymnasium
import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

import asp_jax  # noqa: F401  (XLA flags before jax initialises)
from asp_jax import config as C
from asp_jax.apps import eval_cmd
from asp_jax.apps import gym as G
from asp_jax.envs.ur3e import UR3e, load_mj_model, task
from asp_jax.evaluate import fixed_goals
from tests._ik import ik_distance, ik_solve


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


# -- the box (issue 40 (a)) ------------------------------------------------------------------------------
FREE_INSIDE = np.radians([-20.0, 29.8, 77.7, -7.5, -87.6], dtype=np.float32)  # end effector in the box, no wall
THROUGH_WALL = np.radians([-68.9, 22.3, 121.0, -17.6, -22.2], dtype=np.float32)  # the gripper in a wall


def _chain(mj, d, q):
    d.qpos[:] = 0
    d.qpos[:5] = q
    mujoco.mj_kinematics(mj, d)
    b = [mj.body(n).id for n in task.CHAIN_BODIES]
    s = [mj.site(n).id for n in task.CHAIN_SITES]
    return np.concatenate([d.xpos[b], d.site_xpos[s]]).astype(np.float32)


def test_box_walls_and_inside_by_hand():
    w = task.box_walls()
    assert w.shape == (4, 2, 3) and np.allclose(np.sort(w[:, 1] - w[:, 0], axis=1)[:, 0], task.BOX_WALL)
    assert np.allclose(w[:, 1, 2], task.BOX_HEIGHT) and np.allclose(w[:, 0, 2], 0.0)
    cx, cy = task.BOX_CENTER
    g = np.float32([[cx, cy, 0.05], [cx, cy, 0.11], [cx + 0.095, cy, 0.05], [cx + 0.08, cy - 0.08, 0.01]])
    assert task.in_box(g).tolist() == [True, False, False, True]
    assert task.is_hard(g, "box").tolist() == [True, False, False, True]


def test_links_hit_walls_by_hand_in_numpy_and_jax():
    cx, cy = task.BOX_CENTER
    chains = np.float32([
        [[cx, cy, 0.40], [cx, cy, 0.05]],  # straight down the middle: 0.09 m from every wall
        [[cx, cy + 0.30, 0.05], [cx, cy, 0.05]],  # through the wall at y = cy + 0.09
        [[cx + 0.06, cy, 0.40], [cx + 0.06, cy, 0.05]],  # 0.03 m from the wall at x = cx + 0.09: the capsule touches
        [[cx, cy + 0.30, 0.16], [cx, cy, 0.16]],  # over the wall's top (0.10) with 0.06 m to spare
    ])
    want = [False, True, True, False]
    assert task.links_hit_walls(chains).tolist() == want
    assert np.asarray(jax.jit(task.links_hit_walls)(jnp.asarray(chains))).tolist() == want
    # a step across a wall with both ends clear of it (0.045 m > the radius) is caught halfway
    before = np.float32([[cx, cy + 0.145, 0.20], [cx, cy + 0.145, 0.05]])  # a link upright outside the box
    after = np.float32([[cx, cy + 0.045, 0.20], [cx, cy + 0.045, 0.05]])  # and inside it
    assert not task.links_hit_walls(np.stack([before, after])).any()
    assert task.links_hit_walls(task.swept_chain(before, after)).tolist() == [True, False]


def test_box_evaluation_goals_are_reachable_without_touching_a_wall():
    g = task.evaluation_goals(50, "box")
    assert task.in_box(g[:10], task.BOX_CORE).all() and not task.in_box(g[10:]).any()
    np.testing.assert_array_equal(g, task.evaluation_goals(50, "box"))
    mj = load_mj_model()
    d = mujoco.MjData(mj)
    for i, x in enumerate(g[:10]):  # inside: from a configuration reaching into the box
        dist, q = ik_solve(mj, x, restarts=1, iters=200, q0=FREE_INSIDE)
        assert dist < 0.005 and not task.links_hit_walls(_chain(mj, d, q)), (i, x, dist)


@pytest.mark.parametrize("physics", ["fast", "chain"])
def test_a_wall_ends_the_episode_in_mjx_and_in_the_gymnasium_twin(physics):
    """From a configuration with the gripper in a wall, one step (no move) collides in both simulators (and
    with either physics that has the chain's positions: MJX's, or the chain's own kinematics): the episode
    ends as a failure. Without the box, or reaching into it, nothing collides."""
    goal = task.evaluation_goals(5, "box")[0]
    mj = load_mj_model()
    assert task.links_hit_walls(_chain(mj, mujoco.MjData(mj), THROUGH_WALL))
    box, plain = UR3e(hard_region="box", physics=physics), UR3e(physics=physics)
    reset, step = jax.jit(box.reset), jax.jit(box.step)  # one compile each: eager MJX takes minutes
    key, zero = jax.random.PRNGKey(0), jnp.zeros(5)
    s0 = reset(key, jnp.asarray(THROUGH_WALL), jnp.asarray(goal))
    ps = s0.pipeline_state
    assert bool(box.collides(ps, ps)) and not bool(plain.collides(ps, ps))
    s1 = step(s0, zero)
    assert bool(s1.info["collision"]) and float(s1.done) == 1.0
    assert not bool(s1.info["success"]) and float(s1.reward) == 0.0
    s1 = step(reset(key, jnp.asarray(FREE_INSIDE), jnp.asarray(goal)), zero)
    assert not bool(s1.info["collision"]) and float(s1.done) == float(s1.info["success"])
    if physics == "chain":
        return
    gym_env = gymnasium.make("asp_jax/UR3eBox-v0").unwrapped
    gym_env.reset(seed=0, options={"init": THROUGH_WALL, "goal": goal})
    _, reward, terminated, _, info = gym_env.step(np.zeros(5, np.float32))
    assert info["collision"] and terminated and reward == 0.0 and not info["is_success"]
    gym_env.reset(seed=0, options={"init": FREE_INSIDE, "goal": goal})
    assert not gym_env.step(np.zeros(5, np.float32))[4]["collision"]


def test_the_box_is_drawn_in_the_model_for_videos():
    m = mujoco.MjModel.from_xml_string(task.model_xml_with_box())
    base = load_mj_model()
    assert m.ngeom == base.ngeom + 4 and m.nq == base.nq  # four walls, the same arm
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    for lo, hi in task.box_walls():  # the world body's geoms come first: look each wall up by its centre
        gap = np.linalg.norm(d.geom_xpos - (lo + hi) / 2, axis=1)
        assert gap.min() < 1e-4 and np.allclose(m.geom_size[gap.argmin()], (hi - lo) / 2, atol=1e-4)
