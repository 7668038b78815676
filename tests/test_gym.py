"""The Gymnasium GoalEnvs (asp_jax.apps.gym): API checks, agreement with the JAX envs, reset options, bad input.

MJX vs MuJoCo C (same models/ur3e.xml, same initial state and actions, 50 decisions of random actions):
the trajectories agree to float32 precision. Measured max |diff| over 3 x 100 decisions (MJX env, both
physics="fast" and "mjx"): q 2.9e-6 rad, qdot 1.2e-5 rad/s, ee 7.5e-7 m. Tolerances: q 2e-5 rad,
qdot 2e-4 rad/s, ee 5e-6 m, reward 5e-6; the reset observation and the done flags are identical.

This holds although the UR3e's torque limits bind all the time (a ±3° target change asks base/shoulder for
kp * 0.052 rad = 272 / 340 Nm vs 54 Nm): the model clamps torque with the joints' actuatorfrcrange, which
MuJoCo C and MJX integrate alike. With the clamp on the actuators (forcerange) instead, MuJoCo C drops a
clamped actuator's kv from its implicit velocity derivative while MJX keeps it (mjx deriv_smooth_vel
ignores forcerange), and the two diverged by up to 0.027 rad / 0.017 m over 100 decisions (the model
before this change; ``test_actuator_forcerange_would_diverge`` shows the mechanism on one step).
"""

from __future__ import annotations

import warnings

import gymnasium
import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

import asp_jax.apps.gym as G
from asp_jax.envs.ur3e import task

T = 50
FLOAT_TOL = {"q": 2e-5, "qd": 2e-4, "ee": 5e-6}
REWARD_TOL = 5e-6
SLICES = {"q": task.OBS_QPOS, "qd": task.OBS_QVEL, "ee": task.OBS_EE}


def _quiet_check(check, env):
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*Box observation space (minimum|maximum) value.*")
        check(env)


# -- registration and API checks --------------------------------------------------------------------
@pytest.mark.parametrize("env_id", sorted(G.ENV_IDS))
def test_registered_and_time_limited(env_id):
    env = gymnasium.make(env_id)
    assert env.spec.max_episode_steps == G.ENV_IDS[env_id][2]
    obs, info = env.reset(seed=0)
    assert set(obs) == {"observation", "achieved_goal", "desired_goal"} and "is_success" in info
    assert env.observation_space.contains(obs)


@pytest.mark.parametrize("env_id", sorted(G.ENV_IDS))
def test_gymnasium_check_env(env_id):
    from gymnasium.utils.env_checker import check_env

    _quiet_check(lambda e: check_env(e, skip_render_check=True), gymnasium.make(env_id).unwrapped)


@pytest.mark.parametrize("env_id", ["asp_jax/UR3eReach-v0", "asp_jax/UR3eReachDense-v0", "asp_jax/PointMass2D-v0"])
def test_sb3_check_env(env_id):
    pytest.importorskip("stable_baselines3", reason="SB3 is in the 'bench' extra (pip install -e .[bench])")
    from stable_baselines3.common.env_checker import check_env

    # SB3's checker calls env.compute_reward directly; Gymnasium 1.x wrappers do not forward it.
    _quiet_check(check_env, gymnasium.make(env_id).unwrapped)


def test_truncated_by_time_limit_not_terminated():
    env = gymnasium.make("asp_jax/UR3eReach-v0")
    env.reset(seed=0, options={"goal": np.array([0.5, 0.3, 0.05], np.float32)})  # far from home
    for t in range(G.UR3E_MAX_EPISODE_STEPS):
        _, r, term, trunc, info = env.step(np.zeros(5, np.float32))
        assert not term and r == 0.0 and not info["is_success"]
        assert trunc == (t == G.UR3E_MAX_EPISODE_STEPS - 1)


# -- agreement with the MJX env ---------------------------------------------------------------------
def _compiled_mjx_rollout(model_path):
    from asp_jax.envs.ur3e import UR3e

    env = UR3e(reward="dense", model_path=model_path)

    def roll(init, goal, actions):
        s0 = env.reset(jax.random.PRNGKey(0), init=init, goal=goal)

        def body(s, a):
            s = env.step(s, a)
            return s, (s.obs, s.reward, s.done)

        return s0.obs, jax.lax.scan(body, s0, actions)[1]

    return jax.jit(roll).lower(jnp.zeros(5), jnp.zeros(3), jnp.zeros((T, 5))).compile()


def _gaps(model_path, trials=2):
    roll = _compiled_mjx_rollout(model_path)
    genv = G.UR3eReachEnv(reward="dense", model_path=model_path)
    rng = np.random.default_rng(1)
    gaps = {k: 0.0 for k in (*SLICES, "reward", "reset")}
    for _ in range(trials):
        init = rng.uniform(task.JOINT_LOW, task.JOINT_HIGH).astype(np.float32)
        goal = np.asarray(task.spherical_goal(rng.random(3)), np.float32)
        actions = rng.uniform(-1, 1, (T, 5)).astype(np.float32)
        obs0, (obs, rew, done) = jax.device_get(roll(init, goal, actions))
        g0, _ = genv.reset(options={"init": init, "goal": goal})
        steps = [genv.step(a) for a in actions]
        gobs = np.stack([s[0]["observation"] for s in steps])
        grew = np.array([s[1] for s in steps])
        assert np.array_equal(np.array([s[2] for s in steps]), done.astype(bool))
        gaps["reset"] = max(gaps["reset"], float(np.abs(g0["observation"] - obs0).max()))
        gaps["reward"] = max(gaps["reward"], float(np.abs(grew - rew).max()))
        for k, sl in SLICES.items():
            gaps[k] = max(gaps[k], float(np.abs(gobs[:, sl] - obs[:, sl]).max()))
    return gaps


@pytest.fixture(scope="module")
def real_gaps():
    return _gaps(None)


def test_mjx_agreement_real_model(real_gaps):
    """The shipped model: same reset, rewards and done flags; trajectories within 1e-4 rad / 1e-5 m."""
    assert real_gaps["reset"] < 1e-6, real_gaps
    assert real_gaps["reward"] < 1e-5, real_gaps
    assert real_gaps["q"] < 1e-4 and real_gaps["qd"] < 1e-3 and real_gaps["ee"] < 1e-5, real_gaps


def test_mjx_agreement_real_model_float_precision(real_gaps):
    """The shipped model, with its torque limits binding, agrees with MuJoCo C to float32 precision."""
    assert real_gaps["reward"] < REWARD_TOL, real_gaps
    for k, tol in FLOAT_TOL.items():
        assert real_gaps[k] < tol, (k, real_gaps)


def test_actuator_forcerange_would_diverge():
    """Why the limits are on the joints: MuJoCo C keeps kv in its implicit step for a joint actuatorfrcrange
    clamp (as MJX does for both), but drops it for an actuator at its forcerange. One physics step from rest
    with a +3 deg base target, both kinds of clamp binding at 54 Nm."""
    def base_qvel(spec_edit):
        spec = mujoco.MjSpec.from_file(str(task.model_path()))
        spec_edit(spec)
        m = spec.compile()
        d = mujoco.MjData(m)
        d.ctrl[0] = task.MAX_DELTA
        mujoco.mj_forward(m, d)
        M = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M)  # armature included
        mujoco.mj_step(m, d)
        assert abs(d.qfrc_actuator[0]) == pytest.approx(54.0)
        return d.qvel.copy(), M, m.opt.timestep, -m.actuator_biasprm[:, 2]

    def to_actuator(spec):
        spec.joints[0].actfrclimited = mujoco.mjtLimited.mjLIMITED_FALSE
        spec.actuators[0].forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        spec.actuators[0].forcerange = [-54.0, 54.0]

    v_joint, M, dt, kv = base_qvel(lambda spec: None)
    v_act, _, _, _ = base_qvel(to_actuator)
    # From rest (no bias, the other servos at their targets): v = dt (M + dt diag(kv'))^-1 (54 e_0), with
    # kv' = every servo's kv for the joint clamp, the base's kv left out for the actuator clamp.
    f = np.zeros(len(v_joint))
    f[0] = 54.0
    kv_act = kv.copy()
    kv_act[0] = 0.0
    np.testing.assert_allclose(v_joint, dt * np.linalg.solve(M + dt * np.diag(kv), f), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(v_act, dt * np.linalg.solve(M + dt * np.diag(kv_act), f), rtol=1e-9, atol=1e-12)
    assert v_act[0] > 1.5 * v_joint[0]  # dt kv = 1.65 vs M_00 ~ 1 kg m^2: a large difference


# -- rewards ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("reward", ["sparse", "dense"])
def test_compute_reward_vectorised_equals_per_item(reward):
    env = G.UR3eReachEnv(reward=reward)
    rng = np.random.default_rng(0)
    desired = np.asarray(task.spherical_goal(rng.random((64, 3))), np.float32)
    achieved = desired + rng.normal(0, 0.04, (64, 3)).astype(np.float32)  # about half within 0.05 m
    batch = env.compute_reward(achieved, desired, [{}] * 64)
    single = np.array([env.compute_reward(a, d, {}) for a, d in zip(achieved, desired)])
    assert batch.shape == (64,) and np.array_equal(batch, single)
    if reward == "sparse":
        assert 0 < batch.sum() < 64 and set(np.unique(batch)) <= {0.0, 1.0}
    else:
        np.testing.assert_allclose(batch, -np.linalg.norm(achieved - desired, axis=-1), rtol=1e-6)
    # Leading axes broadcast as HER needs ([batch, k, 3]).
    assert env.compute_reward(achieved.reshape(8, 8, 3), desired.reshape(8, 8, 3), None).shape == (8, 8)


def test_step_reward_is_compute_reward_and_success_terminates():
    env = G.UR3eReachEnv(reward="sparse")
    obs, _ = env.reset(seed=0)
    goal = obs["achieved_goal"] + np.array([0.0, 0.0, -0.03], np.float32)  # 3 cm away: reached at once
    obs, _ = env.reset(options={"goal": goal})
    obs, r, term, trunc, info = env.step(np.zeros(5, np.float32))
    assert r == 1.0 and term and not trunc and info["is_success"] and not info["nan"]
    assert r == env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)


def test_pointmass_compute_reward_vectorised():
    env = G.PointMassEnv(dim=2)
    rng = np.random.default_rng(0)
    d = rng.uniform(-1.5, 1.5, (50, 2)).astype(np.float32)
    a = d + rng.normal(0, 0.04, (50, 2)).astype(np.float32)
    batch = env.compute_reward(a, d, None)
    assert np.array_equal(batch, np.array([env.compute_reward(x, y, None) for x, y in zip(a, d)]))
    assert 0 < batch.sum() < 50


# -- reset options ----------------------------------------------------------------------------------
def test_reset_options_honoured():
    env = G.UR3eReachEnv()
    init = np.array([0.3, 0.4, 0.9, -0.5, -1.0], np.float32)
    goal = np.array([0.1, 0.4, 0.2], np.float32)
    obs, _ = env.reset(seed=3, options={"init": init, "goal": goal})
    np.testing.assert_allclose(obs["observation"][:5], init, atol=1e-7)
    assert np.array_equal(obs["desired_goal"], goal) and np.all(obs["observation"][task.OBS_QVEL] == 0)
    # Out-of-range init is clipped to Table 4.1, NaN entries go to home.
    obs, _ = env.reset(options={"init": np.array([5.0, -1.0, np.nan, 0.0, 1.0], np.float32)})
    np.testing.assert_allclose(obs["observation"][:5], [task.JOINT_HIGH[0], 0.0, 0.0, 0.0, 0.0], atol=1e-7)
    # "random" init: inside the ranges; the same seed gives the same init and goal.
    a, _ = env.reset(seed=7, options={"init": "random"})
    b, _ = env.reset(seed=7, options={"init": "random"})
    c, _ = env.reset(seed=8, options={"init": "random"})
    assert np.array_equal(a["observation"], b["observation"]) and np.array_equal(a["desired_goal"], b["desired_goal"])
    assert not np.array_equal(a["observation"], c["observation"])
    q = a["observation"][:5]
    assert np.all(q >= task.JOINT_LOW - 1e-6) and np.all(q <= task.JOINT_HIGH + 1e-6) and np.any(q != 0)
    # Goals drawn by the env's sampler lie in the goal space.
    goals = np.stack([env.reset(seed=s)[0]["desired_goal"] for s in range(50)])
    assert np.all(task.in_goal_space(goals, tol=1e-5))
    # Home by default.
    assert np.all(env.reset()[0]["observation"][:6] == 0)


def test_reset_options_rejected():
    env = G.UR3eReachEnv()
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"gaol": [0, 0, 0]})
    with pytest.raises(ValueError, match="shape"):
        env.reset(options={"goal": [0.1, 0.2]})
    with pytest.raises(ValueError, match="init"):
        env.reset(options={"init": "sideways"})


def test_pointmass_reset_options_and_dynamics_match_jax():
    from asp_jax.envs.pointmass import PointMass

    env = G.PointMassEnv(dim=2)
    obs, _ = env.reset(options={"init": np.array([1.45, 0.0], np.float32), "goal": np.array([-1.0, 1.0], np.float32)})
    assert np.array_equal(obs["observation"], np.float32([1.45, 0.0]))
    assert np.array_equal(obs["desired_goal"], np.float32([-1.0, 1.0]))
    jenv = PointMass(dim=2)
    js = jenv.reset(jax.random.PRNGKey(0), init=jnp.array([1.45, 0.0]), goal=jnp.array([-1.0, 1.0]))
    rng = np.random.default_rng(0)
    for a in rng.uniform(-1.5, 1.5, (40, 2)).astype(np.float32):  # includes out-of-range actions
        obs, r, term, _, info = env.step(a)
        js = jenv.step(js, jnp.asarray(a))
        np.testing.assert_allclose(obs["observation"], np.asarray(js.obs), atol=1e-6)
        assert r == float(js.reward) and term == bool(js.done) and info["is_success"] == bool(js.info["success"])
    assert np.all(np.abs(obs["observation"]) <= G.POINTMASS_BOUND)
    obs, _ = env.reset(options={"init": np.zeros(2, np.float32), "goal": np.array([0.04, 0.0], np.float32)})
    _, r, term, _, info = env.step(np.zeros(2, np.float32))
    assert r == 1.0 and term and info["is_success"]


# -- bad input --------------------------------------------------------------------------------------
@pytest.mark.parametrize("make", [G.UR3eReachEnv, lambda: G.PointMassEnv(dim=2)])
def test_nan_action_ends_episode_without_nans(make):
    env = make()
    obs, _ = env.reset(seed=0)
    bad = np.zeros(env.action_space.shape, np.float32)
    bad[0] = np.nan
    obs, r, term, trunc, info = env.step(bad)
    assert term and not trunc and info["nan"] and not info["is_success"] and r == 0.0
    assert all(np.all(np.isfinite(v)) for v in obs.values())
    inf = np.full(env.action_space.shape, np.inf, np.float32)
    obs, r, term, _, info = env.step(inf)
    assert term and info["nan"] and all(np.all(np.isfinite(v)) for v in obs.values())


@pytest.mark.parametrize("make", [G.UR3eReachEnv, lambda: G.PointMassEnv(dim=2)])
def test_wrong_action_shape_raises(make):
    env = make()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must have shape"):
        env.step(np.zeros(7, np.float32))


def test_policy_act_drives_the_gym_arm_as_the_mjx_env():
    """``Policy.act`` (what ``policy.load`` returns; here with a freshly initialised TD3 actor) goes straight
    into ``asp_jax/UR3eReach-v0`` and the arm follows the states the MJX env reaches in graph with the same
    actor, within the MJX-vs-C tolerances above. With ``act`` in radians (before) the gym arm moved 0.052x
    as far."""
    from asp_jax import config as C
    from asp_jax.agents import td3
    from asp_jax.apps import policy
    from asp_jax.envs.ur3e import UR3e

    cfg = C.from_dict({"env": {"name": "ur3e"}, "td3": {"hidden": 32}})
    env = UR3e(reward="sparse")
    spec = td3.from_config(cfg.td3, env.obs_dim + env.goal_dim, env.action_dim)
    bob = td3.init(spec, jax.random.PRNGKey(3))
    act = lambda o: td3.act(spec, bob, o)  # noqa: E731
    pi = policy.Policy(env, act, seed=0, step=None)
    steps, goal = 10, jnp.array([0.5, 0.3, 0.05])  # far from home: no success in 10 steps

    def roll(goal):
        s0 = env.reset(jax.random.PRNGKey(0), init=env.home_init(), goal=goal)

        def body(s, _):
            s = env.step(s, act(jnp.concatenate([s.obs, goal])))
            return s, s.obs

        return jax.lax.scan(body, s0, None, steps)[1]

    in_graph = np.asarray(jax.jit(roll)(goal))  # [steps, 16]
    assert np.abs(in_graph[-1, :5]).max() > np.deg2rad(5)  # the actor moves the arm
    genv = gymnasium.make("asp_jax/UR3eReach-v0")
    obs, _ = genv.reset(seed=0, options={"init": "home", "goal": np.asarray(goal)})
    for t in range(steps):
        obs, _, terminated, _, _ = genv.step(pi.act(obs["observation"], obs["desired_goal"]))
        o = obs["observation"]
        assert not terminated
        assert np.abs(o[task.OBS_QPOS] - in_graph[t, task.OBS_QPOS]).max() < 1e-4, t
        assert np.abs(o[task.OBS_EE] - in_graph[t, task.OBS_EE]).max() < 1e-5, t
