"""UR3e motion planning in MJX (thesis §4.1.3, SPEC §1a): a Brax ``PipelineEnv`` plus the goal protocol.

The task (ranges, action scale, observation layout, goal samplers, rewards) lives in
:mod:`asp_jax.envs.ur3e.task`; this module only drives ``models/ur3e.xml`` through MJX. One decision =
``N_FRAMES`` (10) physics steps of 0.01 s with the PD targets fixed: target = current angle + 3°·a,
clipped to Table 4.1; wrist3 and the fingers keep their reset targets.

Physics (``physics=``): ``"fast"`` (default) runs the first 9 of the 10 substeps with
:class:`~asp_jax.envs.ur3e.chain.ChainDynamics` (MuJoCo's ``implicitfast`` step for this model as scalar
JAX arithmetic, ~5x cheaper than ``mjx.step`` on CPU under ``vmap``) and the 10th with ``mjx.step``, so
``pipeline_state`` is a complete MJX/Brax state exactly as before; ``"mjx"`` runs all 10 with
``mjx.step`` (Brax's ``pipeline_step``); ``"chain"`` (issue 39) runs all 10 with ``ChainDynamics`` and
keeps a ``ChainState`` (qpos, qvel, ctrl, time, and the body and site positions the task reads, from the
chain's kinematics at the last substep's start, where ``mjx.step`` leaves them): no MJX code is in the
program, so the UR3e's rollouts and evaluation compile ~3x faster (bench/README.md, "Compile time").
The three agree to float32 rounding (50 decisions, 64 envs: |Δqpos| ≤ 3e-6 rad, |Δee| ≤ 8e-7 m against
``mjx``; ``bench/bench_env.py --check``; ``tests/test_ur3e.py`` checks a shorter batched rollout).
``ChainDynamics`` refuses models outside its assumptions (one hinge/slide joint per body, servo actuators,
no contacts/limits/tendons, gravity off or fully gravcomp'ed; ``chain.py``).
All match MuJoCo C's ``mj_step`` (``asp_jax.apps.gym``, ``tests/test_gym.py``) because the model clamps
torques with the joints' ``actuatorfrcrange``, which C and MJX treat alike, not with actuator
``forcerange`` (see ``models/ur3e.xml``).

The MJX model is held by the env (``self.sys``) and closed over by ``reset``/``step``, never passed as a
jitted argument: XLA then sees the model as constants. On CPU, keep XLA's fusion emitters off
(``asp_jax._runtime`` does so on ``import asp_jax``): with them MJX under ``vmap`` is ~100x slower
(``bench/bench_env.py``).

NaN handling: a non-finite action is zeroed and clipped (``sanitize_action``) and the state flagged done;
a step whose physics turns non-finite keeps the previous (finite) physics state and observation and is
flagged done, so NaNs never reach ``obs``, ``reward`` or the replay buffer.

With ``hard_region="box"`` (issue 40 (a)) an open box stands on the table: a step whose arm touches one of
its walls, at its end or halfway (``task.links_hit_walls``: capsules around the chain of link origins,
checked in JAX after the physics, so the ``fast`` chain physics, which has no contacts, runs unchanged) ends the
episode as a failure (``info["collision"]``; sparse reward 0). HER's relabelled rewards are functions of
goals only and do not see collisions. The box's inside is the hard region.

With ``hard_region="near_base"`` (issue 40 (b)) the task has a hard subspace, ``task.is_hard``: the trainer and
``asp-jax eval`` then evaluate on its fixed set (``evaluation_goals``, 20 % near the base) and add success
near and away from the base (``eval_success_hard``/``eval_success_easy``); training goals stay the goal sampler's.

``State.done`` is float32 (1.0 = terminated), Brax's convention: its wrappers (EpisodeWrapper,
AutoResetWrapper) and trainers mix it with float arrays and fail on a bool. Use ``info["success"] |
info["nan"]`` (bools) or ``done.astype(bool)`` where a mask is needed.
"""

from __future__ import annotations

import warnings

import jax
import jax.numpy as jnp
import mujoco
from brax.envs import register_environment
from brax.envs.base import PipelineEnv
from brax.io import mjcf
from flax import struct

from asp_jax.envs.base import SUBSPACE_COLUMNS, GoalSizes, State, sanitize_action, subspace_success
from asp_jax.envs.ur3e import task
from asp_jax.envs.ur3e.chain import ChainDynamics

PHYSICS = ("fast", "mjx", "chain")


@struct.dataclass
class ChainState:
    """The pipeline state of ``physics="chain"``: the fields of MJX's ``Data`` that the task reads, no others."""

    qpos: jax.Array  # [nq]
    qvel: jax.Array  # [nv]
    ctrl: jax.Array  # [nu]
    time: jax.Array  # []
    xpos: jax.Array  # [nbody, 3] body frame origins, at the last substep's start (as mjx.step leaves them)
    site_xpos: jax.Array  # [nsite, 3]


def load_mj_model(path=None) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(path or task.model_path()))


class UR3e(GoalSizes, PipelineEnv):
    obs_dim = task.OBS_DIM
    goal_dim = task.GOAL_DIM
    action_dim = task.ACTION_DIM
    init_dim = task.INIT_DIM
    eval_columns = SUBSPACE_COLUMNS  # with hard_region="near_base" (metrics.csv: eval_<name>)

    def __init__(
        self,
        reward: str = "sparse",
        init: str = "home",
        goal_sampler: str = "spherical",
        success_radius: float = task.SUCCESS_RADIUS,
        model_path: str | None = None,
        physics: str = "fast",
        hard_region: str = "none",
    ):
        task.validate_options(reward, init, goal_sampler, success_radius, hard_region)
        if physics not in PHYSICS:
            raise ValueError(f"ur3e physics must be one of {PHYSICS}, got {physics!r}")
        self.physics = physics
        self.reward_type, self.init, self.goal_sampler = reward, init, goal_sampler
        self.success_radius = float(success_radius)
        self.hard_region = hard_region
        mj = load_mj_model(model_path)
        if abs(mj.opt.timestep - task.TIMESTEP) > 1e-12:
            raise ValueError(f"ur3e model timestep {mj.opt.timestep} != {task.TIMESTEP}")
        self._qadr = [int(mj.jnt_qposadr[mj.joint(n).id]) for n in task.JOINT_NAMES]
        self._vadr = [int(mj.jnt_dofadr[mj.joint(n).id]) for n in task.JOINT_NAMES]
        self._fadr = [int(mj.jnt_qposadr[mj.joint(n).id]) for n in task.FINGER_JOINTS]
        if self._qadr != list(range(6)) or self._vadr != list(range(6)) or mj.nu != mj.nq:
            raise ValueError("ur3e model: the 6 arm joints must come first and each joint have one actuator")
        self._ee = mj.site(task.EE_SITE).id
        self._chain_bodies = jnp.array([mj.body(n).id for n in task.CHAIN_BODIES])
        self._chain_sites = jnp.array([mj.site(n).id for n in task.CHAIN_SITES])
        self.mj_model = mj
        self._chain = ChainDynamics(mj) if physics != "mjx" else None
        with warnings.catch_warnings():  # brax's "Brax System ... not actively being maintained": we use MJX
            warnings.filterwarnings("ignore", message="Brax System", category=UserWarning)
            sys_ = mjcf.load_model(mj)
        super().__init__(sys=sys_, backend="mjx", n_frames=task.N_FRAMES)

    # -- Brax Env interface (observation_size / action_size: GoalSizes) -------------------------
    def reset(self, key: jax.Array, init: jax.Array | None = None, goal: jax.Array | None = None) -> State:
        k_init, k_goal = jax.random.split(key)
        if init is None:
            init = self.sample_init(k_init) if self.init == "random" else self.home_init()
        if goal is None:
            goal = self.sample_goal(k_goal)
        init = jnp.asarray(init, jnp.float32)
        if init.shape != (self.init_dim,):
            raise ValueError(f"ur3e init must have shape ({self.init_dim},), got {init.shape}")
        goal = jnp.asarray(goal, jnp.float32)
        if goal.shape != (self.goal_dim,):
            raise ValueError(f"ur3e goal must have shape ({self.goal_dim},), got {goal.shape}")
        # Non-finite init entries go to home; the rest is clipped to the ranges.
        init = task.clip_init(jnp.where(jnp.isfinite(init), init, 0.0))
        q = jnp.zeros(self.sys.nq, jnp.float32).at[:5].set(init)
        if self.physics == "chain":
            xpos, site_xpos = self._chain.positions(tuple(q[i] for i in range(self.sys.nq)))
            ps = ChainState(q, jnp.zeros(self.sys.nv, jnp.float32), q, jnp.float32(0.0), xpos, site_xpos)
        else:
            ps = self.pipeline_init(q, jnp.zeros(self.sys.nv, jnp.float32), ctrl=q)
        obs = self._obs(ps)
        return self._state(ps, obs, goal, jnp.bool_(False), {}, {}, jnp.bool_(False))

    def scale_action(self, action: jax.Array) -> jax.Array:
        """Policy units [-1, 1] -> joint-target deltas in radians (+-3 deg)."""
        return task.scale_action(action)

    def step(self, state: State, action: jax.Array) -> State:
        action, bad = sanitize_action(jnp.asarray(action, jnp.float32), self.action_dim)
        ps0 = state.pipeline_state
        ctrl = ps0.ctrl.at[:5].set(task.next_target(ps0.qpos[:5], action))
        ps = self._physics_step(ps0, ctrl)
        diverged = ~(jnp.all(jnp.isfinite(ps.qpos)) & jnp.all(jnp.isfinite(ps.qvel)))
        obs = self._obs(ps)
        diverged |= ~jnp.all(jnp.isfinite(obs))
        # Keep the last finite physics state: nothing non-finite leaves this function.
        ps = jax.tree.map(lambda new, old: jnp.where(diverged, old, new), ps, ps0)
        obs = jnp.where(diverged, state.obs, obs)
        return self._state(ps, obs, state.info["goal"], bad | diverged, state.info, state.metrics,
                           self.collides(ps0, ps))

    def _physics_step(self, ps, ctrl: jax.Array):
        """``N_FRAMES`` physics steps with ``ctrl`` held. ``physics="mjx"``: Brax's ``pipeline_step``
        (``mjx.step`` each substep). ``"fast"``: the first ``N_FRAMES - 1`` substeps by
        :class:`ChainDynamics` on (qpos, qvel) only, the last one by ``mjx.step`` through Brax's pipeline,
        so the returned pipeline state (every MJX field, Brax's ``x``/``xd``) is built exactly as before.
        ``"chain"``: all by :class:`ChainDynamics`, and the positions the task reads (``xpos``, ``site_xpos``)
        by its kinematics at the last substep's start, where ``mjx.step`` computes them (a ``ChainState``)."""
        if self._chain is None:
            return self.pipeline_step(ps, ctrl)
        c = tuple(ctrl[i] for i in range(self.sys.nu))
        qv = (tuple(ps.qpos[i] for i in range(self.sys.nq)), tuple(ps.qvel[i] for i in range(self.sys.nv)))
        if self.physics == "chain":  # every substep; the carry also keeps q before the last one, for positions
            n = self._n_frames
            q, v, q_last = jax.lax.scan(lambda s, _: ((*self._chain.step(s[0], s[1], c), s[0]), None),
                                        (*qv, qv[0]), None, n)[0]
            return ChainState(jnp.stack(q), jnp.stack(v), ctrl, ps.time + n * self.sys.opt.timestep,
                              *self._chain.positions(q_last))
        n = self._n_frames - 1
        q, v = jax.lax.scan(lambda s, _: (self._chain.step(*s, c), None), qv, None, n)[0]
        ps = ps.replace(qpos=jnp.stack(q), qvel=jnp.stack(v), time=ps.time + n * self.sys.opt.timestep)
        return self._pipeline.step(self.sys, ps, ctrl, self._debug)

    def _obs(self, ps) -> jax.Array:
        gripper = task.gripper_closure(ps.qpos[jnp.array(self._fadr)])
        return task.make_obs(ps.qpos[:6], ps.qvel[:6], gripper, ps.site_xpos[self._ee])

    def collides(self, ps0, ps) -> jax.Array:
        """With ``hard_region="box"``: a link's capsule touches a wall of the box at the end of the step
        ``ps0 -> ps`` or halfway (``task.links_hit_walls`` on the chain's body origins and sites, and on their
        midpoints); always False otherwise."""
        if self.hard_region != "box":
            return jnp.bool_(False)
        chain = lambda s: jnp.concatenate([s.xpos[self._chain_bodies], s.site_xpos[self._chain_sites]])
        return jnp.any(task.links_hit_walls(task.swept_chain(chain(ps0), chain(ps))))

    def _state(self, ps, obs: jax.Array, goal: jax.Array, nan: jax.Array, info: dict, metrics: dict,
               collision: jax.Array) -> State:
        """``info``/``metrics`` of the previous state are carried over (Brax's wrappers keep theirs there).
        A collision (the box task's) ends the episode as a failure: no success, the reward of a miss."""
        achieved = task.achieved_from_obs(obs)
        success = self.is_success(achieved, goal) & ~nan & ~collision
        reward = self.compute_reward(achieved, goal)
        if self.reward_type == "sparse":
            reward = jnp.where(collision, jnp.zeros(()), reward)
        reward = jnp.where(nan, jnp.zeros(()), reward)
        # float32 done, as Brax's wrappers and trainers need (bool flags are in info).
        done = (success | nan | collision).astype(jnp.float32)
        info = {**info, "goal": goal, "achieved": achieved, "success": success, "nan": nan, "collision": collision}
        return State(pipeline_state=ps, obs=obs, reward=reward, done=done, metrics=dict(metrics), info=info)

    # -- goal-env protocol ----------------------------------------------------------------------
    def achieved_goal(self, state: State) -> jax.Array:
        return task.achieved_from_obs(state.obs)

    def is_success(self, achieved: jax.Array, desired: jax.Array) -> jax.Array:
        return task.is_success(achieved, desired, self.success_radius)

    def compute_reward(self, achieved: jax.Array, desired: jax.Array) -> jax.Array:
        return task.compute_reward(achieved, desired, self.reward_type, self.success_radius)

    def sample_goal(self, key: jax.Array) -> jax.Array:
        return task.sample_goal_from_unit(jax.random.uniform(key, (3,)), self.goal_sampler)

    def sample_init(self, key: jax.Array) -> jax.Array:
        return task.init_from_unit(jax.random.uniform(key, (5,)))

    def home_init(self) -> jax.Array:
        return jnp.asarray(task.HOME)

    # -- a hard subspace (issue 40 (b)): with hard_region="near_base", a fixed evaluation set and its columns --
    def evaluation_goals(self, n: int) -> jax.Array | None:
        """The near-base task's fixed goals (``task.evaluation_goals``); None (random target goals) without one."""
        return None if self.hard_region == "none" else jnp.asarray(task.evaluation_goals(n, self.hard_region))

    def eval_metrics(self, goals: jax.Array, success: jax.Array) -> dict:
        return {} if self.hard_region == "none" else subspace_success(task.is_hard(goals, self.hard_region),
                                                                         success)


register_environment("asp_jax_ur3e", UR3e)

__all__ = ["PHYSICS", "ChainState", "UR3e", "load_mj_model"]
