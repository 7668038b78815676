"""UR3e model and MJX env (SPEC §1a): kinematics vs the UR3e DH table, task definition, PD tracking,
NaN handling, batching, and Brax's own PPO running on the env unchanged."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

import asp_jax  # noqa: F401  (XLA flags before jax initialises)
from asp_jax.envs import make
from asp_jax.envs.ur3e import ChainState, UR3e, load_mj_model, task
from tests._ik import ik_distance

D1, A2, A3, D4, D5, D6 = 0.15185, 0.24355, 0.2132, 0.13105, 0.08535, 0.0921
# Our joint angles are UR's DH angles minus these offsets (home = arm straight up, base turned to face +y).
DH_OFFSET = np.array([-np.pi / 2, -np.pi / 2, 0.0, -np.pi / 2, 0.0, 0.0])


def _dh_fk(theta: np.ndarray) -> list[np.ndarray]:
    """Standard DH chain of the UR3e; returns the 4x4 frames 1..6 (frame 6 = flange)."""
    table = [(D1, 0, np.pi / 2), (0, -A2, 0), (0, -A3, 0), (D4, 0, np.pi / 2), (D5, 0, -np.pi / 2), (D6, 0, 0)]
    T, frames = np.eye(4), []
    for (d, a, al), t in zip(table, theta):
        ct, st, ca, sa = np.cos(t), np.sin(t), np.cos(al), np.sin(al)
        A = [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]]
        T = T @ np.array(A)
        frames.append(T)
    return frames


@pytest.fixture(scope="module")
def mj():
    return load_mj_model()


@pytest.fixture(scope="module")
def env():
    return UR3e(reward="dense", init="home", goal_sampler="spherical")


@pytest.fixture(scope="module")
def fns(env):
    """Compiled once per module: single reset/step, their vmapped versions and the ``mjx`` physics' vmapped
    step. ``reset`` is always called with (key, init, goal) so each compiles once."""
    return {
        "reset": jax.jit(env.reset),
        "step": jax.jit(env.step),
        "vreset": jax.jit(jax.vmap(env.reset)),
        "vstep": jax.jit(jax.vmap(env.step)),
        "mjx_vstep": jax.jit(jax.vmap(UR3e(reward="dense", physics="mjx").step)),  # compiled on first use
    }


# -- model ----------------------------------------------------------------------------------------
def test_model_structure(mj):
    names = [mj.joint(i).name for i in range(6)]
    assert names == list(task.JOINT_NAMES)
    assert mj.opt.timestep == task.TIMESTEP
    assert mj.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert not np.any(mj.geom_contype) and not np.any(mj.geom_conaffinity)
    assert not np.any(mj.jnt_limited)  # no constraint rows: ranges are enforced on the targets
    assert mj.nmesh == 0 and mj.neq == 0
    np.testing.assert_allclose(mj.jnt_range[:5], np.deg2rad(task.JOINT_RANGES_DEG), atol=1e-6)
    np.testing.assert_allclose(mj.body_mass[1:6], [1.98, 3.4445, 1.437, 0.871, 0.805])
    # UR torque limits clamp the joint force (actuatorfrcrange), not the actuator (forcerange): MuJoCo C and
    # MJX integrate a joint clamp alike but not an actuator clamp (models/ur3e.xml, tests/test_gym.py).
    np.testing.assert_allclose(mj.jnt_actfrcrange[:6], [[-54, 54], [-54, 54], [-28, 28], [-9, 9], [-9, 9], [-9, 9]])
    assert np.all(mj.jnt_actfrclimited) and not np.any(mj.actuator_forcelimited)
    assert not np.any(mj.dof_damping)  # all damping is the servos' kv
    for i in range(6):  # position servos: force = kp (ctrl - q) - kv qdot
        assert mj.actuator_trnid[i, 0] == i and mj.actuator_biasprm[i, 1] == -mj.actuator_gainprm[i, 0]


def test_kinematics_match_dh_table(mj):
    d = mujoco.MjData(mj)
    mujoco.mj_kinematics(mj, d)
    anchor, axis = d.xanchor.copy(), d.xaxis.copy()
    assert anchor[1, 2] == pytest.approx(D1)  # shoulder height
    assert np.allclose(axis[0], [0, 0, 1])  # base axis vertical

    def line_dist(p1, p2, a):  # distance between parallel axes through p1, p2 along a
        v = p2 - p1
        return np.linalg.norm(v - np.dot(v, a) * a)

    for i in (1, 2, 3):
        assert abs(abs(np.dot(axis[i], axis[1])) - 1) < 1e-9  # shoulder, elbow, wrist1 parallel
    assert line_dist(anchor[1], anchor[2], axis[1]) == pytest.approx(A2)
    assert line_dist(anchor[2], anchor[3], axis[1]) == pytest.approx(A3)
    assert abs(np.dot(anchor[3] - anchor[1], axis[1])) == pytest.approx(D4)  # lateral wrist offset
    assert abs(np.dot(axis[4], axis[3])) < 1e-9  # wrist2 perpendicular to wrist1
    assert line_dist(anchor[3], anchor[5], axis[3]) == pytest.approx(D5)  # wrist1 -> wrist3 axis
    flange = d.site("flange").xpos
    assert line_dist(anchor[4], flange, axis[4]) == pytest.approx(D6)  # wrist2 axis -> flange
    # Everywhere, not only at home: the flange follows the UR3e DH chain.
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = np.zeros(mj.nq)
        q[:6] = rng.uniform(-np.pi, np.pi, 6)
        d.qpos[:] = q
        mujoco.mj_kinematics(mj, d)
        frames = _dh_fk(q[:6] + DH_OFFSET)
        np.testing.assert_allclose(d.site("flange").xpos, frames[5][:3, 3], atol=1e-9)
        assert abs(abs(np.dot(d.xaxis[5], frames[4][:3, 2])) - 1) < 1e-9  # wrist3 axis = DH z5
    # Home points straight up; the tool reaches 0.15 m past the flange.
    d.qpos[:] = 0
    mujoco.mj_kinematics(mj, d)
    assert d.site("ee").xpos[2] == pytest.approx(D1 + A2 + A3 + D5)
    assert np.linalg.norm(d.site("ee").xpos - d.site("flange").xpos) == pytest.approx(0.15)


def test_ranges_sweep_the_front(mj):
    """Positive shoulder/elbow tilt the arm to +y; wrist2 = -90 deg points the tool to +y."""
    d = mujoco.MjData(mj)
    cases = (
        ([0, np.pi / 2, 0, 0, 0], lambda d: d.site("ee").xpos[1] > 0.4),  # arm horizontal, forward
        ([0, np.pi / 2, np.pi / 2, 0, 0], lambda d: np.allclose(d.xanchor[3], [-D4, A2, D1 - A3])),  # elbow down
        ([0, 0, 0, 0, -np.pi / 2], lambda d: d.site("ee").xpos[1] > 0.2),  # wrist2 -90: tool forward
        ([np.pi / 2, np.pi / 2, 0, 0, 0], lambda d: d.site("ee").xpos[0] < -0.4),  # base +90: arm to -x
    )
    for q5, check in cases:
        d.qpos[:] = 0
        d.qpos[:5] = q5
        mujoco.mj_kinematics(mj, d)
        assert check(d), (q5, d.site("ee").xpos)


# -- task definition ------------------------------------------------------------------------------
@pytest.mark.parametrize("xp", [np, jnp])
def test_action_scaling_and_targets(xp):
    a = xp.asarray([1.0, -1.0, 0.5, 7.0, -np.inf])
    np.testing.assert_allclose(task.scale_action(a), np.array([1, -1, 0.5, 1, -1]) * np.deg2rad(3), rtol=1e-6)
    assert task.MAX_DELTA == pytest.approx(0.05236, abs=1e-5)
    nan = task.scale_action(xp.asarray([np.nan] * 5))
    assert np.all(np.asarray(nan) == 0)
    rng = np.random.default_rng(1)
    q = rng.uniform(task.JOINT_LOW - 0.1, task.JOINT_HIGH + 0.1, (1000, 5)).astype(np.float32)
    acts = rng.uniform(-5, 5, (1000, 5)).astype(np.float32)
    acts[::7, 2] = np.nan
    t = np.asarray(task.next_target(xp.asarray(q), xp.asarray(acts)))
    assert np.all(t >= task.JOINT_LOW) and np.all(t <= task.JOINT_HIGH)
    inside = (q > task.JOINT_LOW + 0.06) & (q < task.JOINT_HIGH - 0.06)
    assert np.all(np.abs(t - q)[inside] <= task.MAX_DELTA + 1e-6)


@pytest.mark.parametrize("sampler", task.GOAL_SAMPLERS)
def test_goal_samplers_in_quarter_sphere(env, sampler):
    env = UR3e(goal_sampler=sampler)
    g = np.asarray(jax.vmap(env.sample_goal)(jax.random.split(jax.random.PRNGKey(0), 4000)))
    assert np.all(np.asarray(task.in_goal_space(g)))
    r = np.linalg.norm(g, axis=1)
    frac = np.mean(r < 0.4)  # spherical: r uniform -> 0.5; uniform in volume -> (0.4^3-0.1^3)/(0.7^3-0.1^3)
    expected = 0.5 if sampler == "spherical" else (0.4**3 - 0.1**3) / (0.7**3 - 0.1**3)
    assert frac == pytest.approx(expected, abs=0.03)
    assert g[:, 0].min() < -0.4 and g[:, 0].max() > 0.4 and g[:, 2].max() > 0.5  # covers the whole shell
    u = np.random.default_rng(0).random((50, 3)).astype(np.float32)
    np.testing.assert_allclose(task.sample_goal_from_unit(u, sampler),
                               task.sample_goal_from_unit(jnp.asarray(u), sampler), atol=1e-6)


@pytest.mark.parametrize("sampler", task.GOAL_SAMPLERS)
def test_goal_space_reachable(mj, sampler):
    """>= 95% of sampled goals are reachable within the success radius inside the joint ranges (IK)."""
    g = task.sample_goal_from_unit(np.random.default_rng(5).random((150, 3)), sampler)
    dist = np.array([ik_distance(mj, x, seed=i) for i, x in enumerate(g)])
    assert np.mean(dist < task.SUCCESS_RADIUS) >= 0.95
    # the check can fail: a point beyond the arm's reach is reported unreachable
    assert ik_distance(mj, [0.0, 0.95, 0.2]) > 0.1


def test_options_validated():
    for bad in ({"reward": "shaped"}, {"init": "x"}, {"goal_sampler": "cube"}, {"success_radius": 0.0}):
        with pytest.raises(ValueError):
            UR3e(**bad)


# -- env ------------------------------------------------------------------------------------------
def test_registry_and_brax_registration():
    import brax.envs

    e = make("ur3e", reward="sparse", init="random", goal_sampler="uniform", success_radius=0.1)
    assert isinstance(e, UR3e) and e.reward_type == "sparse" and e.success_radius == 0.1
    assert isinstance(brax.envs.get_environment("asp_jax_ur3e"), UR3e)


def test_reset_obs_layout_matches_mujoco_c(env, fns, mj):
    init = jnp.array([0.3, 0.8, 1.2, -0.5, -1.0])
    s = fns["reset"](jax.random.PRNGKey(0), init, env.sample_goal(jax.random.PRNGKey(1)))
    assert s.obs.shape == (16,) and s.info["goal"].shape == (3,)
    np.testing.assert_allclose(s.obs[:5], init, atol=1e-6)
    assert np.all(np.asarray(s.obs[5:13]) == 0)  # wrist3, velocities, gripper (open)
    d = mujoco.MjData(mj)
    d.qpos[:5] = np.asarray(init)
    mujoco.mj_kinematics(mj, d)
    np.testing.assert_allclose(s.obs[13:16], d.site("ee").xpos, atol=1e-5)
    np.testing.assert_allclose(s.info["achieved"], s.obs[13:16])
    assert bool(task.in_goal_space(s.info["goal"]))
    # out-of-range init is clipped into the ranges
    s = fns["reset"](jax.random.PRNGKey(0), jnp.array([3.0, -1.0, 9.0, 0.0, 1.0]), s.info["goal"])
    np.testing.assert_allclose(s.obs[:5], [np.pi / 2, 0, np.deg2rad(150), 0, 0], atol=1e-6)


def test_random_init_in_ranges(env):
    q = np.asarray(jax.vmap(env.sample_init)(jax.random.split(jax.random.PRNGKey(3), 2000)))
    assert np.all(q >= task.JOINT_LOW) and np.all(q <= task.JOINT_HIGH)
    np.testing.assert_allclose(q.mean(0), (task.JOINT_LOW + task.JOINT_HIGH) / 2, atol=0.1)


def test_reward_and_termination(env, fns):
    home_ee = np.array([-(D4 + D6 + 0.15), 0.0, D1 + A2 + A3 + D5], np.float32)
    far = jnp.array([0.0, 0.5, 0.1])
    home = env.home_init()
    s = fns["reset"](jax.random.PRNGKey(0), home, far)
    s = fns["step"](s, jnp.zeros(5))
    dist = float(np.linalg.norm(np.asarray(s.obs[13:16]) - np.asarray(far)))
    assert float(s.reward) == pytest.approx(-dist, rel=1e-5) and not bool(s.done)
    near = jnp.asarray(home_ee + np.array([0.0, 0.0, -0.03], np.float32))
    s = fns["step"](fns["reset"](jax.random.PRNGKey(0), home, near), jnp.zeros(5))
    assert bool(s.done) and bool(s.info["success"]) and not bool(s.info["nan"])
    sparse = UR3e(reward="sparse")
    assert float(sparse.compute_reward(s.info["achieved"], near)) == 1.0
    assert float(sparse.compute_reward(s.info["achieved"], far)) == 0.0
    # vectorised over leading axes (HER relabelling)
    ach, des = jnp.zeros((4, 7, 3)), jnp.ones((4, 7, 3))
    assert env.compute_reward(ach, des).shape == (4, 7)
    np.testing.assert_allclose(env.compute_reward(ach, des), -np.sqrt(3), rtol=1e-6)


def test_targets_stay_in_ranges_and_joints_follow(env, fns):
    B, T = 8, 25
    keys = jax.random.split(jax.random.PRNGKey(1), B)
    s = fns["vreset"](keys, jax.vmap(env.sample_init)(keys), jax.vmap(env.sample_goal)(keys))
    rng = np.random.default_rng(0)
    for _ in range(T):
        a = jnp.asarray(np.sign(rng.normal(size=(B, 5))) * 2.0, jnp.float32)  # saturating actions
        q_prev = np.asarray(s.obs[:, :5])
        s = fns["vstep"](s, a)
        ctrl = np.asarray(s.pipeline_state.ctrl[:, :5])
        assert np.all(ctrl >= task.JOINT_LOW - 1e-6) and np.all(ctrl <= task.JOINT_HIGH + 1e-6)
        assert np.all(np.abs(ctrl - np.clip(q_prev, task.JOINT_LOW, task.JOINT_HIGH)) <= task.MAX_DELTA + 1e-5)
    q = np.asarray(s.obs[:, :5])
    margin = np.deg2rad(1.0)  # tracking overshoot is far below this
    assert np.all(q >= task.JOINT_LOW - margin) and np.all(q <= task.JOINT_HIGH + margin)
    np.testing.assert_allclose(np.asarray(s.obs[:, 5]), 0, atol=np.deg2rad(0.5))  # wrist3 held
    assert np.all(np.abs(np.asarray(s.obs[:, 12])) < 0.02)  # gripper held open


def test_nan_action_and_nan_physics(env, fns):
    s0 = fns["reset"](jax.random.PRNGKey(0), env.home_init(), env.sample_goal(jax.random.PRNGKey(1)))
    s0 = fns["step"](s0, jnp.ones(5))
    s = fns["step"](s0, jnp.array([np.nan, 1.0, 0.0, np.inf, 0.0]))
    assert bool(s.done) and bool(s.info["nan"]) and not bool(s.info["success"])
    assert np.all(np.isfinite(np.asarray(s.obs))) and np.isfinite(float(s.reward))
    with pytest.raises(ValueError):
        env.step(s0, jnp.zeros(4))
    # diverged physics: the previous finite state is kept, the episode ends
    ps = s0.pipeline_state
    bad = s0.replace(pipeline_state=ps.replace(qvel=ps.qvel.at[1].set(jnp.nan)))
    s = fns["step"](bad, jnp.zeros(5))
    assert bool(s.done) and bool(s.info["nan"])
    np.testing.assert_array_equal(np.asarray(s.obs), np.asarray(s0.obs))
    assert all(bool(jnp.all(jnp.isfinite(x))) for x in jax.tree.leaves(s.pipeline_state.qpos))
    # a normal step is not flagged
    assert not bool(s0.info["nan"])


def test_vmap_equals_python_loop(env, fns):
    B = 8  # the batch size of the other vstep tests: one compile of vreset/vstep for the module
    keys = jax.random.split(jax.random.PRNGKey(7), B)
    inits = jax.vmap(env.sample_init)(keys)
    acts = jax.random.uniform(jax.random.PRNGKey(8), (4, B, 5), minval=-1, maxval=1)
    goals = jax.vmap(env.sample_goal)(keys)
    sb = fns["vreset"](keys, inits, goals)
    singles = [fns["reset"](keys[i], inits[i], goals[i]) for i in range(B)]
    for t in range(4):
        sb = fns["vstep"](sb, acts[t])
        singles = [fns["step"](singles[i], acts[t, i]) for i in range(B)]
    for i in range(B):
        np.testing.assert_allclose(sb.obs[i], singles[i].obs, atol=1e-5)
        np.testing.assert_allclose(sb.reward[i], singles[i].reward, atol=1e-5)
        np.testing.assert_allclose(sb.info["goal"][i], singles[i].info["goal"], atol=1e-6)


def test_pd_tracks_3deg_step_within_one_period(mj, env, fns):
    """A 3 deg target step is tracked within one 0.1 s control period, overshoot < 2% of the step."""
    d = mujoco.MjData(mj)
    rng = np.random.default_rng(1)
    poses = [np.zeros(5), np.array([0, np.pi / 2, 0, 0, -np.pi / 2])]
    poses += [rng.uniform(task.JOINT_LOW, task.JOINT_HIGH) for _ in range(8)]
    step = np.deg2rad(3.0)
    limit = mj.jnt_actfrcrange[:5, 1]
    worst_res = worst_over = 0.0
    peak = np.zeros(5)  # largest |torque applied to the stepped joint|
    for q0 in poses:
        for j in range(5):
            for sgn in (1.0, -1.0):
                tgt = q0[j] + sgn * step
                if not task.JOINT_LOW[j] <= tgt <= task.JOINT_HIGH[j]:
                    continue
                mujoco.mj_resetData(mj, d)
                d.qpos[:5] = q0
                d.ctrl[:5] = q0
                d.ctrl[j] = tgt
                err = []
                for _ in range(2 * task.N_FRAMES):
                    mujoco.mj_step(mj, d)
                    err.append(sgn * (tgt - d.qpos[j]) / step)
                    peak[j] = max(peak[j], abs(d.qfrc_actuator[j]))
                worst_res = max(worst_res, abs(err[task.N_FRAMES - 1]))
                worst_over = max(worst_over, -min(err))
    assert worst_res < 0.05, f"residual after one period {worst_res:.3f} of the step"
    assert worst_over < 0.02, f"overshoot {worst_over:.3f} of the step"
    # torque limits respected, and they bind on base/shoulder (kp * 3 deg = 272 / 340 Nm > 54 Nm)
    assert np.all(peak <= limit + 1e-9), peak
    np.testing.assert_allclose(peak[:2], limit[:2])
    # the same through the MJX env (float32): one decision of +1 on the shoulder from home
    s = fns["reset"](jax.random.PRNGKey(0), env.home_init(), env.sample_goal(jax.random.PRNGKey(1)))
    s = fns["step"](s, jnp.array([0.0, 1.0, 0.0, 0.0, 0.0]))
    assert float(s.obs[1]) == pytest.approx(step, rel=0.05)


@pytest.mark.parametrize("physics", ["fast", "chain"])
def test_fast_and_chain_physics_match_mjx(env, fns, physics):
    """``physics="fast"`` (9 substeps by ChainDynamics) and ``"chain"`` (all 10, with the body and site
    positions from its kinematics) vs ``"mjx"`` (all by mjx.step): same batched rollout (8 random inits, 20
    decisions of random actions, every other one saturating, so torque limits bind). Measured max |diff|
    (CPU, float32), fast: qpos 1.4e-6 rad, qvel 1.4e-5 rad/s, ee 5.1e-7 m, reward 2.7e-7; chain: the same
    order. Tolerances: qpos 2e-5 rad, qvel 2e-4 rad/s, ee 5e-6 m, reward 5e-6 (and for chain the positions the
    box's collision check reads, ``xpos`` and ``site_xpos``, 5e-6 m)."""
    B, T = 8, 20
    keys = jax.random.split(jax.random.PRNGKey(11), B)
    acts = jax.random.uniform(jax.random.PRNGKey(12), (T, B, 5), minval=-1.0, maxval=1.0)
    acts = acts.at[::2].set(2.0 * jnp.sign(acts[::2]))
    assert env.physics == "fast"
    if physics == "fast":
        reset, step = fns["vreset"], fns["vstep"]
    else:
        chain = UR3e(reward="dense", physics="chain")
        reset, step = jax.jit(jax.vmap(chain.reset)), jax.jit(jax.vmap(chain.step))
    mjx_step = fns["mjx_vstep"]
    s0 = fns["vreset"](keys, jax.vmap(env.sample_init)(keys), jax.vmap(env.sample_goal)(keys))
    s, s_mjx = reset(keys, jax.vmap(env.sample_init)(keys), jax.vmap(env.sample_goal)(keys)), s0
    max_qvel = 0.0
    for t in range(T + 1):
        for sl, tol in ((task.OBS_QPOS, 2e-5), (task.OBS_QVEL, 2e-4), (task.OBS_EE, 5e-6)):
            np.testing.assert_allclose(s.obs[:, sl], s_mjx.obs[:, sl], rtol=0, atol=tol, err_msg=f"t={t}")
        for name in ("xpos", "site_xpos"):
            np.testing.assert_allclose(getattr(s.pipeline_state, name), getattr(s_mjx.pipeline_state, name),
                                       rtol=0, atol=5e-6, err_msg=f"{name}, t={t}")
        np.testing.assert_allclose(s.reward, s_mjx.reward, rtol=0, atol=5e-6)
        np.testing.assert_array_equal(s.done, s_mjx.done)
        max_qvel = max(max_qvel, float(jnp.max(jnp.abs(s_mjx.obs[:, task.OBS_QVEL]))))
        if t < T:
            s, s_mjx = step(s, acts[t]), mjx_step(s_mjx, acts[t])
    assert max_qvel > 0.3  # the arm really moves
    assert isinstance(s.pipeline_state, ChainState) == (physics == "chain")


def test_fast_substep_computes_each_joint_cosine_once(env):
    """Guards the optimisation in ``chain._through_memory``: XLA's CPU fusion recomputed the joint cosines in
    every fusion of a batched substep (252 ``cosine`` ops in the optimised HLO for 6 hinges; ~2x slower).
    The substep's traced program and its compiled HLO must hold about the same number."""
    ch = env._chain

    def substep(q, v, c):
        out = ch.step(tuple(q), tuple(v), tuple(c))
        return tuple(jnp.stack(x) for x in out)

    B = 64
    args = (jnp.zeros((B, env.sys.nq)), jnp.zeros((B, env.sys.nv)), jnp.zeros((B, env.sys.nu)))
    lowered = jax.jit(jax.vmap(substep)).lower(*args)
    traced = lowered.as_text().count("cosine")
    compiled = lowered.compile().as_text().count("cosine(")
    assert 0 < compiled <= 2 * traced, (traced, compiled)


def test_chain_substep_matches_mjx_step(mj, env):
    """One ``ChainDynamics`` substep vs one ``mjx.step`` from 16 random states of the whole tree (the 6 arm
    hinges, the two finger slides on a shared parent), velocities up to ~3 rad/s and targets up to 0.2 rad
    off, so the joints' torque clamps bind on 70 % of the joint-states. Measured max |diff| (CPU, float32):
    qpos 3.7e-9 rad, qvel 3.0e-6 rad/s (|qvel| after the step up to 3.2 rad/s; MuJoCo C in float64 is
    1.6e-6 rad/s from either). Tolerances: qpos 1e-6 rad (4 float32 ulps at 3 rad), qvel 3e-5 rad/s."""
    from mujoco import mjx

    m = mjx.put_model(mj)
    rng = np.random.default_rng(2)
    B = 16
    q = np.zeros((B, mj.nq), np.float32)
    q[:, :5] = rng.uniform(task.JOINT_LOW, task.JOINT_HIGH, (B, 5))
    q[:, 5] = rng.uniform(-np.pi, np.pi, B)
    q[:, 6:] = rng.uniform(0.0, task.FINGER_STROKE, (B, 2))
    v = rng.uniform(-3.0, 3.0, (B, mj.nv)).astype(np.float32)
    ctrl = (q + rng.uniform(-0.2, 0.2, (B, mj.nu))).astype(np.float32)
    kp = mj.actuator_gainprm[:, 0]
    assert np.mean(np.abs(kp * (ctrl - q)) > mj.jnt_actfrcrange[:, 1]) > 0.5  # clamps bind

    def by_mjx(q, v, c):
        d = mjx.step(m, mjx.make_data(m).replace(qpos=q, qvel=v, ctrl=c))
        return d.qpos, d.qvel

    def by_chain(q, v, c):
        q1, v1 = env._chain.step(tuple(q), tuple(v), tuple(c))
        return jnp.stack(q1), jnp.stack(v1)

    args = tuple(jnp.asarray(x) for x in (q, v, ctrl))
    (qm, vm), (qc, vc) = jax.jit(jax.vmap(by_mjx))(*args), jax.jit(jax.vmap(by_chain))(*args)
    assert float(jnp.max(jnp.abs(vm - v))) > 1.0  # the step really accelerates the joints
    np.testing.assert_allclose(qc, qm, rtol=0, atol=1e-6)
    np.testing.assert_allclose(vc, vm, rtol=0, atol=3e-5)


def _edited(edit):
    """``models/ur3e.xml`` compiled after ``edit(spec)``: one assumption of ChainDynamics broken."""
    spec = mujoco.MjSpec.from_file(str(task.model_path()))
    edit(spec)
    return spec.compile()


def _enable_constraints(spec):
    D = mujoco.mjtDisableBit
    spec.option.disableflags &= ~(D.mjDSBL_CONSTRAINT | D.mjDSBL_CONTACT | D.mjDSBL_LIMIT)


def _contact_geom(spec):
    _enable_constraints(spec)
    spec.geoms[2].contype = spec.geoms[2].conaffinity = 1


def _contact_pair(spec):
    _enable_constraints(spec)
    spec.add_pair(geomname1=spec.geoms[0].name, geomname2=spec.geoms[1].name)


def _joint_limit(spec):
    _enable_constraints(spec)
    spec.joint("elbow_joint").limited = mujoco.mjtLimited.mjLIMITED_TRUE


def _free_body(spec):
    spec.worldbody.add_body(name="box", pos=[1, 0, 0], mass=1, inertia=[0.1] * 3).add_freejoint()


def _welded_body(spec):
    spec.body("wrist3_link").add_body(name="tool", mass=0.1, inertia=[0.01] * 3)


def _second_joint(spec):
    spec.body("wrist3_link").add_joint(name="extra", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])


def _ball_joint(spec):
    spec.joint("wrist3_joint").type = mujoco.mjtJoint.mjJNT_BALL


def _tendon(spec):
    spec.add_tendon(name="t").wrap_joint("base_joint", 1.0)


def _equality(spec):
    spec.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, objtype=mujoco.mjtObj.mjOBJ_JOINT,
                      name1="left_finger_joint", name2="right_finger_joint")


def _sensor(spec):
    spec.add_sensor(type=mujoco.mjtSensor.mjSENS_JOINTPOS, objtype=mujoco.mjtObj.mjOBJ_JOINT, objname="base_joint")


def _set(path, value):
    """An edit that sets ``spec.<path>`` (e.g. ``option.integrator``, ``joint:base_joint.stiffness``)."""
    def edit(spec):
        head, attr = path.rsplit(".", 1)
        kind, _, name = head.partition(":")
        obj = getattr(spec, kind) if not name else getattr(spec, kind)(name)
        setattr(obj, attr, value)
    return edit


def _disable(bit):
    def edit(spec):
        spec.option.disableflags |= bit
    return edit


def _actuator(attr, value):
    def edit(spec):
        setattr(spec.actuators[1], attr, value)
    return edit


REFUSED = {
    "euler integrator": (_set("option.integrator", mujoco.mjtIntegrator.mjINT_EULER), "must be implicitfast"),
    "free joint": (_free_body, "only hinge and slide joints"),
    "ball joint": (_ball_joint, "only hinge and slide joints"),
    "welded body": (_welded_body, "exactly one joint"),
    "two joints on a body": (_second_joint, "exactly one joint"),
    "contacts between geoms": (_contact_geom, "no contacts"),
    "explicit contact pair": (_contact_pair, "no contacts"),
    "joint limit": (_joint_limit, "no joint limits"),
    "tendon": (_tendon, "no tendons"),
    "equality": (_equality, "no equality constraints"),
    "sensor": (_sensor, "no sensors"),
    "spring": (_set("joint:elbow_joint.stiffness", [5.0, 0.0, 0.0]), "no joint springs"),
    "friction loss": (_set("joint:elbow_joint.frictionloss", 0.1), "no friction loss"),
    "actuator dynamics": (_actuator("dyntype", mujoco.mjtDyn.mjDYN_FILTER), "without dynamics"),
    "motor (no bias)": (_actuator("biastype", mujoco.mjtBias.mjBIAS_NONE), "fixed-gain, affine-bias"),
    "actuation disabled": (_disable(mujoco.mjtDisableBit.mjDSBL_ACTUATION), "actuation must be enabled"),
    "gravity not compensated": (_set("body:forearm_link.gravcomp", 0.0), "gravity must be off or fully"),
    "wind": (_set("option.wind", [1.0, 0.0, 0.0]), "no fluid forces"),
}


@pytest.mark.parametrize("case", list(REFUSED))
def test_chain_dynamics_refuses_models_outside_its_assumptions(case):
    """Each edit of the (accepted) UR3e model breaks one assumption; the refusal is one line naming it."""
    from asp_jax.envs.ur3e import ChainDynamics

    ChainDynamics(load_mj_model())  # the unedited model is accepted
    edit, message = REFUSED[case]
    with pytest.raises(ValueError, match=message) as e:
        ChainDynamics(_edited(edit))
    assert "\n" not in str(e.value) and str(e.value).startswith("ChainDynamics does not cover this model: ")


def test_chain_dynamics_accepts_gravity_off():
    """Gravity off needs no gravcomp: the forearm without gravcomp is then accepted."""
    from asp_jax.envs.ur3e import ChainDynamics

    def edit(spec):
        spec.body("forearm_link").gravcomp = 0.0
        spec.option.gravity = [0.0, 0.0, 0.0]

    ChainDynamics(_edited(edit))
    ChainDynamics(_edited(lambda spec: (_set("body:forearm_link.gravcomp", 0.0)(spec),
                                        _disable(mujoco.mjtDisableBit.mjDSBL_GRAVITY)(spec))))


def _device_put_replicated(x, devices):
    """jax 0.10 removed ``jax.device_put_replicated``, which Brax 0.14.2's trainers still call; this is
    its documented drop-in (stack one copy per device). It patches jax for Brax, not the env."""
    return jax.device_put(jax.tree.map(lambda a: jnp.stack([jnp.asarray(a)] * len(devices)), x), devices[0])


def test_brax_ppo_runs_unchanged(monkeypatch):
    """Brax's own PPO trainer (with its training wrappers) runs a few steps on the env. With MJX physics: the
    wrappers see the same ``State`` with either physics, and Brax's programs compile in ~60 % of the time
    with the fast chain (102 s vs 163 s for this test, 2 cores at load ~6, empty cache)."""
    from brax.training.agents.ppo import train as ppo

    monkeypatch.setattr(jax, "device_put_replicated", _device_put_replicated, raising=False)
    env = UR3e(reward="dense", init="random", physics="mjx")
    make_policy, params, metrics = ppo.train(
        environment=env, num_timesteps=32, episode_length=5, num_envs=4, batch_size=4, num_minibatches=1,
        unroll_length=2, num_updates_per_batch=1, num_evals=1, run_evals=False, num_eval_envs=1, seed=0,
        network_factory=lambda obs, act, **kw: ppo_networks(obs, act, **kw),
    )
    # num_evals=1, run_evals=False: Brax returns the training metrics (num_evals=0 returned none, so a
    # lookup with a default could not fail); same single training epoch either way.
    assert np.isfinite(float(metrics["training/policy_loss"]))
    policy = make_policy(params, deterministic=True)
    a, _ = policy(jnp.zeros(16), jax.random.PRNGKey(0))
    assert a.shape == (5,)


def ppo_networks(obs_size, action_size, **kw):
    from brax.training.agents.ppo import networks

    return networks.make_ppo_networks(obs_size, action_size, policy_hidden_layer_sizes=(8,),
                                      value_hidden_layer_sizes=(8,), **kw)
