"""UR3e motion planning in MJX (thesis §4.1.3, SPEC §1a): a Brax ``PipelineEnv`` plus the goal protocol.

The task (ranges, action scale, observation layout, goal samplers, rewards) lives in
:mod:`asp_jax.envs.ur3e_task`; this module only drives ``models/ur3e.xml`` through MJX. One decision =
``N_FRAMES`` (10) physics steps of 0.01 s with the PD targets fixed: target = current angle + 3°·a,
clipped to Table 4.1; wrist3 and the fingers keep their reset targets.

Physics (``physics=``): ``"fast"`` (default) runs the first 9 of the 10 substeps with
:class:`ChainDynamics` (MuJoCo's ``implicitfast`` step for this model as scalar JAX arithmetic, ~5x cheaper
than ``mjx.step`` on CPU under ``vmap``) and the 10th with ``mjx.step``, so ``pipeline_state`` is a complete
MJX/Brax state exactly as before; ``"mjx"`` runs all 10 with ``mjx.step`` (Brax's ``pipeline_step``). The two
agree to float32 rounding (50 decisions, 64 envs: |Δqpos| ≤ 2e-6 rad, |Δee| ≤ 7e-7 m;
``bench/bench_env.py --check``; ``tests/test_ur3e.py`` checks a shorter batched rollout). ``ChainDynamics``
refuses models outside its assumptions (one hinge/slide joint per body, servo actuators, no
contacts/constraints/tendons, gravity off or fully gravcomp'ed). Both also match MuJoCo C's ``mj_step``
(``asp_jax.gym``, ``tests/test_gym.py``) because the model clamps torques with the joints'
``actuatorfrcrange``, which C and MJX treat alike, not with actuator ``forcerange`` (see
``models/ur3e.xml``).

The MJX model is held by the env (``self.sys``) and closed over by ``reset``/``step``, never passed as a
jitted argument: XLA then sees the model as constants. On CPU, keep XLA's fusion emitters off
(``asp_jax._runtime`` does so on ``import asp_jax``): with them MJX under ``vmap`` is ~100x slower
(``bench/bench_env.py``).

NaN handling: a non-finite action is zeroed and clipped (``sanitize_action``) and the state flagged done;
a step whose physics turns non-finite keeps the previous (finite) physics state and observation and is
flagged done, so NaNs never reach ``obs``, ``reward`` or the replay buffer.

``State.done`` is float32 (1.0 = terminated), Brax's convention: its wrappers (EpisodeWrapper,
AutoResetWrapper) and trainers mix it with float arrays and fail on a bool. Use ``info["success"] |
info["nan"]`` (bools) or ``done.astype(bool)`` where a mask is needed.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from brax.envs import register_environment
from brax.envs.base import PipelineEnv
from brax.io import mjcf

from asp_jax.envs import ur3e_task as task
from asp_jax.envs.base import State, sanitize_action

PHYSICS = ("fast", "mjx")


def load_mj_model(path=None) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(path or task.model_path()))


# -- fast physics: MuJoCo's smooth dynamics for this model, written as scalar arithmetic ----------------
# Under ``vmap`` every scalar becomes a [B] vector, so XLA fuses each substep into a few elementwise loops
# over the batch (structure of arrays). MJX's generic code works on [B, 3]/[B, 4] blocks with many
# slices, gathers and concatenations per body-tree level, which XLA's CPU backend runs ~5x slower.
# Constants are Python floats and folded at trace time (0 * x and 1 * x vanish).


# -- scalar algebra with Python-float constant folding ------------------------------------------
def _is_c(x):
    return isinstance(x, float)


def _add(a, b):
    if _is_c(a) and a == 0.0:
        return b
    if _is_c(b) and b == 0.0:
        return a
    return a + b


def _mul(a, b):
    if (_is_c(a) and a == 0.0) or (_is_c(b) and b == 0.0):
        return 0.0
    if _is_c(a) and a == 1.0:
        return b
    if _is_c(b) and b == 1.0:
        return a
    if _is_c(a) and a == -1.0:
        return -b
    if _is_c(b) and b == -1.0:
        return -a
    return a * b


def _sum(xs):
    out = 0.0
    for x in xs:
        out = _add(out, x)
    return out


def _dot(a, b):
    return _sum(_mul(x, y) for x, y in zip(a, b))


def _sub(a, b):
    return _add(a, _mul(-1.0, b))


def _mv(R, v):  # 3x3 @ 3
    return tuple(_dot(R[i], v) for i in range(3))


def _mm(A, B):
    return tuple(tuple(_sum(_mul(A[i][k], B[k][j]) for k in range(3)) for j in range(3)) for i in range(3))


def _vadd(a, b):
    return tuple(_add(x, y) for x, y in zip(a, b))


def _vsub(a, b):
    return tuple(_sub(x, y) for x, y in zip(a, b))


def _vscale(a, s):
    return tuple(_mul(x, s) for x in a)


def _cross(a, b):
    return (_sub(_mul(a[1], b[2]), _mul(a[2], b[1])), _sub(_mul(a[2], b[0]), _mul(a[0], b[2])),
            _sub(_mul(a[0], b[1]), _mul(a[1], b[0])))


def _through_memory(xs):
    """The scalars ``xs``, unchanged, but computed once and read back from memory by their consumers.

    XLA's CPU loop fusion duplicates cheap producers into every fusion that reads them: without this, the
    6 joint cosines and sines were recomputed in each of ~42 fusions of a substep (252 ``cosine`` ops in
    the optimised HLO for 18 in the traced program). ``lax.optimization_barrier`` does not stop it (the
    CPU pipeline expands barriers before fusion); a small ``dot`` with the identity is not fused into
    elementwise loops, so it materialises its input. Exact (x * 1 + 0 terms); ~1.5-2.3x faster substeps
    for B >= 32, about even at B = 16-20 (bench/README.md)."""
    x = jnp.stack(xs)
    y = jnp.eye(x.shape[0], dtype=x.dtype) @ x
    return tuple(y[i] for i in range(len(xs)))


def _const_vec(x):
    return tuple(float(v) for v in x)


def _const_mat(x):
    return tuple(tuple(float(v) for v in row) for row in np.asarray(x).reshape(3, 3))


def _quat_mat(q):
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(q, float))
    return m.reshape(3, 3)


def _axis_rot(axis, c, s):
    """Rotation about a constant unit axis by the angle with cosine c and sine s (Rodrigues)."""
    x, y, z = axis
    t = _sub(1.0, c) if not _is_c(c) else 1.0 - c
    return (
        (_add(c, _mul(t, x * x)), _sub(_mul(t, x * y), _mul(s, z)), _add(_mul(t, x * z), _mul(s, y))),
        (_add(_mul(t, x * y), _mul(s, z)), _add(c, _mul(t, y * y)), _sub(_mul(t, y * z), _mul(s, x))),
        (_sub(_mul(t, x * z), _mul(s, y)), _add(_mul(t, y * z), _mul(s, x)), _add(c, _mul(t, z * z))),
    )


class ChainDynamics:
    """One ``implicitfast`` physics step of a MuJoCo model that is a tree of single hinge/slide joints driven
    by joint position/velocity servos (``models/ur3e.xml``), computed as MJX computes it: forward
    kinematics, composite mass matrix (plus armature) and bias forces (Newton-Euler on each body with
    ``J̇ q̇`` from a ``jvp``), servo forces (ctrl clamped to ctrlrange, force to forcerange, the summed
    joint force ``qfrc_actuator`` to the joint's actuatorfrcrange), then
    ``(M + dt·(damping + kv)) qacc = qfrc - bias`` by an unrolled Cholesky, ``qvel += dt·qacc``,
    ``qpos += dt·qvel``. Gravity must be off or fully compensated (gravcomp = 1 on every body: MuJoCo's
    gravity and gravcomp forces then cancel exactly, so both are left out). ``__init__`` refuses any model
    outside these assumptions. Matches ``mjx.step`` to float32 rounding (``bench/bench_env.py --check``).
    Like MJX, it keeps kv in the implicit term even while a clamp binds; MuJoCo C agrees for a joint
    actuatorfrcrange clamp but drops kv for an actuator at its forcerange (so ``models/ur3e.xml`` uses the
    former).

    ``step(q, v, ctrl)`` takes and returns tuples of scalars (one per dof / actuator)."""

    def __init__(self, mj: mujoco.MjModel):
        self._check(mj)
        self.nv = mj.nv
        self.dt = float(mj.opt.timestep)
        self.parent = [int(p) for p in mj.body_parentid]
        self.nbody = mj.nbody
        self.jtype = [None] + [int(mj.jnt_type[mj.body_jntadr[b]]) for b in range(1, mj.nbody)]
        self.dof = [None] + [int(mj.body_dofadr[b]) for b in range(1, mj.nbody)]
        self.bpos = [_const_vec(p) for p in mj.body_pos]
        self.bmat = [_const_mat(_quat_mat(q)) for q in mj.body_quat]
        self.jpos = [None] + [_const_vec(mj.jnt_pos[mj.body_jntadr[b]]) for b in range(1, mj.nbody)]
        self.jaxis = [None] + [_const_vec(mj.jnt_axis[mj.body_jntadr[b]]) for b in range(1, mj.nbody)]
        self.ipos = [_const_vec(p) for p in mj.body_ipos]
        self.imat = [_const_mat(_quat_mat(q)) for q in mj.body_iquat]
        self.mass = [float(x) for x in mj.body_mass]
        self.inertia = [_const_vec(x) for x in mj.body_inertia]
        self.qpos0 = [float(x) for x in mj.qpos0]
        # ancestors (dofs acting on each body)
        self.chain = []
        for b in range(mj.nbody):
            c, p = [], b
            while p > 0:
                c.append(p)
                p = self.parent[p]
            self.chain.append(c[::-1])
        # actuators: joint transmission, fixed gain, affine bias
        nv = mj.nv
        self.nq, self.nu = mj.nq, mj.nu
        self.act_dof = [int(mj.jnt_dofadr[mj.actuator_trnid[i, 0]]) for i in range(mj.nu)]
        self.gear = [float(g) for g in mj.actuator_gear[:, 0]]
        self.gain = [float(g) for g in mj.actuator_gainprm[:, 0]]
        self.bias = [tuple(float(x) for x in b[:3]) for b in mj.actuator_biasprm]
        clamp = not (mj.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CLAMPCTRL)
        self.ctrlrange = [tuple(map(float, r)) if (clamp and mj.actuator_ctrllimited[i]) else None
                          for i, r in enumerate(mj.actuator_ctrlrange)]
        self.forcerange = [tuple(map(float, r)) if mj.actuator_forcelimited[i] else None
                           for i, r in enumerate(mj.actuator_forcerange)]
        # joint actuatorfrcrange: clamps qfrc_actuator per dof (after the actuators' own forcerange)
        self.actfrcrange = [tuple(map(float, mj.jnt_actfrcrange[j])) if mj.jnt_actfrclimited[j] else None
                            for j in mj.dof_jntid]
        damping = mj.dof_damping if not (mj.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_DAMPER) else np.zeros(nv)
        self.damping = [float(x) for x in damping]
        self.armature = [float(x) for x in mj.dof_armature]
        # implicitfast: M + dt * (damping + sum gear^2 * (-bias_vel))
        qd = list(self.damping)
        for i, dof in enumerate(self.act_dof):
            qd[dof] += -self.gear[i] ** 2 * self.bias[i][2]
        self.implicit_diag = [self.dt * x for x in qd]

    @staticmethod
    def _check(mj):
        D = mujoco.mjtDisableBit
        bad = []
        if mj.opt.integrator != mujoco.mjtIntegrator.mjINT_IMPLICITFAST:
            bad.append("integrator must be implicitfast")
        if mj.na or mj.ntendon or mj.neq or mj.nmocap or mj.nsensor:
            bad.append("no activations, tendons, equalities, mocap bodies or sensors")
        if not (mj.opt.disableflags & D.mjDSBL_CONSTRAINT) and (np.any(mj.jnt_limited) or np.any(mj.geom_contype)):
            bad.append("no constraints")
        if any(mj.body_jntnum[1:] != 1) or np.any((mj.jnt_type != 2) & (mj.jnt_type != 3)):
            bad.append("exactly one hinge or slide joint per body")
        if np.any(mj.jnt_stiffness) or np.any(mj.dof_frictionloss):
            bad.append("no joint springs or friction loss")
        if np.any(mj.actuator_trntype != mujoco.mjtTrn.mjTRN_JOINT) or np.any(mj.actuator_dyntype):
            bad.append("joint-transmission actuators without dynamics")
        if np.any(mj.actuator_gaintype != mujoco.mjtGain.mjGAIN_FIXED) or np.any(
                mj.actuator_biastype != mujoco.mjtBias.mjBIAS_AFFINE):
            bad.append("fixed-gain, affine-bias (position/velocity servo) actuators")
        gravity_on = not (mj.opt.disableflags & D.mjDSBL_GRAVITY) and np.any(mj.opt.gravity)
        if gravity_on and (np.any(mj.body_gravcomp[1:] != 1) or np.any(mj.jnt_actgravcomp)):
            bad.append("gravity off or fully compensated (gravcomp = 1 on every body, passive)")
        if mj.opt.density or mj.opt.viscosity or np.any(mj.opt.wind):
            bad.append("no fluid forces")
        if bad:
            raise ValueError("ChainDynamics does not cover this model: " + "; ".join(bad))

    # -- dynamics ------------------------------------------------------------------------------
    def _frames(self, q):
        """World rotation, joint anchor/axis and inertial frame of each body, as scalar tuples."""
        angle = {b: _sub(q[self.dof[b]], self.qpos0[self.dof[b]]) for b in range(1, self.nbody)}
        hinges = [b for b in range(1, self.nbody) if self.jtype[b] == 3]
        trig = _through_memory([jnp.cos(angle[b]) for b in hinges] + [jnp.sin(angle[b]) for b in hinges])
        cos_sin = {b: (trig[i], trig[len(hinges) + i]) for i, b in enumerate(hinges)}
        R = [((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))]
        p = [(0.0, 0.0, 0.0)]
        anchor, axis = [None], [None]
        for b in range(1, self.nbody):
            pp, Rp = p[self.parent[b]], R[self.parent[b]]
            pos = _vadd(pp, _mv(Rp, self.bpos[b]))
            rot = _mm(Rp, self.bmat[b])
            a = _vadd(pos, _mv(rot, self.jpos[b]))
            ax = _mv(rot, self.jaxis[b])
            if self.jtype[b] == 3:  # hinge
                rot = _mm(rot, _axis_rot(self.jaxis[b], *cos_sin[b]))
                pos = _vsub(a, _mv(rot, self.jpos[b]))
            else:  # slide
                pos = _vadd(pos, _vscale(ax, angle[b]))
            R.append(rot)
            p.append(pos)
            anchor.append(a)
            axis.append(ax)
        com = [_vadd(p[b], _mv(R[b], self.ipos[b])) for b in range(self.nbody)]
        return R, p, anchor, axis, com

    def _jac(self, frames, b, v=None):
        """Jacobian columns (lin, ang) at body b's COM for each dof; or J v if v is given."""
        R, p, anchor, axis, com = frames
        cols = {}
        for j in self.chain[b]:
            dof = self.dof[j]
            if self.jtype[j] == 3:
                cols[dof] = (_cross(axis[j], _vsub(com[b], anchor[j])), axis[j])
            else:
                cols[dof] = (axis[j], (0.0, 0.0, 0.0))
        if v is None:
            return cols
        lin = tuple(_sum(_mul(c[0][k], v[d]) for d, c in cols.items()) for k in range(3))
        ang = tuple(_sum(_mul(c[1][k], v[d]) for d, c in cols.items()) for k in range(3))
        return lin, ang

    def _world_inertia(self, R, b):
        Ri = _mm(R[b], self.imat[b])
        inertia = self.inertia[b]
        return tuple(tuple(_sum(_mul(_mul(Ri[i][k], inertia[k]), Ri[j][k]) for k in range(3)) for j in range(3))
                     for i in range(3))

    def accel(self, q, v, ctrl):
        nv = self.nv
        bodies = [b for b in range(1, self.nbody) if self.mass[b] > 0 or any(self.inertia[b])]

        def jv(qq):
            fr = self._frames(qq)
            return tuple(self._jac(fr, b, v) for b in bodies)

        frames = self._frames(q)
        Jv, Jdv = jax.jvp(jv, (tuple(q),), (tuple(v),))
        R = frames[0]
        M = [[0.0] * nv for _ in range(nv)]
        bias = [0.0] * nv
        for k, b in enumerate(bodies):
            cols = self._jac(frames, b)
            Iw = self._world_inertia(R, b)
            m = self.mass[b]
            w = Jv[k][1]
            f = _vscale(Jdv[k][0], m)
            tau = _vadd(_mv(Iw, Jdv[k][1]), _cross(w, _mv(Iw, w)))
            Icols = {d: _mv(Iw, c[1]) for d, c in cols.items()}
            for d1, c1 in cols.items():
                bias[d1] = _add(bias[d1], _add(_dot(c1[0], f), _dot(c1[1], tau)))
                for d2, c2 in cols.items():
                    if d2 > d1:
                        continue
                    M[d1][d2] = _add(M[d1][d2], _add(_mul(m, _dot(c1[0], c2[0])), _dot(c1[1], Icols[d2])))
        # forces: actuators (position/velocity servos) clamped per dof by the joint's actuatorfrcrange,
        # joint damping
        qact = [0.0] * nv
        for i, dof in enumerate(self.act_dof):
            c = ctrl[i]
            if self.ctrlrange[i] is not None:
                c = jnp.clip(c, *self.ctrlrange[i])
            g = self.gear[i]
            force = _add(_add(_mul(self.gain[i], c), self.bias[i][0]),
                         _add(_mul(self.bias[i][1] * g, q[dof]), _mul(self.bias[i][2] * g, v[dof])))
            if self.forcerange[i] is not None:
                force = jnp.clip(force, *self.forcerange[i])
            qact[dof] = _add(qact[dof], _mul(g, force))
        for i in range(nv):
            if self.actfrcrange[i] is not None:
                lo, hi = self.actfrcrange[i]
                qact[i] = min(max(qact[i], lo), hi) if _is_c(qact[i]) else jnp.clip(qact[i], lo, hi)
        qfrc = [_sub(qact[i], _mul(self.damping[i], v[i])) for i in range(nv)]
        rhs = [_sub(qfrc[i], bias[i]) for i in range(nv)]
        # implicitfast: (M + armature + dt * qDeriv) qacc = rhs, Cholesky (lower, unrolled)
        A = [[M[i][j] if j <= i else None for j in range(nv)] for i in range(nv)]
        for i in range(nv):
            A[i][i] = _add(A[i][i], self.armature[i] + self.implicit_diag[i])
        L = [[0.0] * nv for _ in range(nv)]
        for i in range(nv):
            for j in range(i + 1):
                s = _sub(A[i][j], _sum(_mul(L[i][k], L[j][k]) for k in range(j)))
                if i == j:
                    L[i][i] = jnp.sqrt(s)
                else:
                    L[i][j] = s / L[j][j] if not _is_c(s) else (0.0 if s == 0.0 else s / L[j][j])
        y = [0.0] * nv
        for i in range(nv):
            y[i] = _sub(rhs[i], _sum(_mul(L[i][k], y[k]) for k in range(i))) / L[i][i]
        x = [0.0] * nv
        for i in reversed(range(nv)):
            x[i] = _sub(y[i], _sum(_mul(L[k][i], x[k]) for k in range(i + 1, nv))) / L[i][i]
        return x

    def step(self, q, v, ctrl):
        a = self.accel(q, v, ctrl)
        v = tuple(_add(vi, _mul(self.dt, ai)) for vi, ai in zip(v, a))
        q = tuple(_add(qi, _mul(self.dt, vi)) for qi, vi in zip(q, v))
        return q, v


class UR3e(PipelineEnv):
    obs_dim = task.OBS_DIM
    goal_dim = task.GOAL_DIM
    action_dim = task.ACTION_DIM
    init_dim = task.INIT_DIM

    def __init__(
        self,
        reward: str = "sparse",
        init: str = "home",
        goal_sampler: str = "spherical",
        success_radius: float = task.SUCCESS_RADIUS,
        model_path: str | None = None,
        physics: str = "fast",
    ):
        task.validate_options(reward, init, goal_sampler, success_radius)
        if physics not in PHYSICS:
            raise ValueError(f"ur3e physics must be one of {PHYSICS}, got {physics!r}")
        self.physics = physics
        self.reward_type, self.init, self.goal_sampler = reward, init, goal_sampler
        self.success_radius = float(success_radius)
        mj = load_mj_model(model_path)
        if abs(mj.opt.timestep - task.TIMESTEP) > 1e-12:
            raise ValueError(f"ur3e model timestep {mj.opt.timestep} != {task.TIMESTEP}")
        self._qadr = [int(mj.jnt_qposadr[mj.joint(n).id]) for n in task.JOINT_NAMES]
        self._vadr = [int(mj.jnt_dofadr[mj.joint(n).id]) for n in task.JOINT_NAMES]
        self._fadr = [int(mj.jnt_qposadr[mj.joint(n).id]) for n in task.FINGER_JOINTS]
        if self._qadr != list(range(6)) or self._vadr != list(range(6)) or mj.nu != mj.nq:
            raise ValueError("ur3e model: the 6 arm joints must come first and each joint have one actuator")
        self._ee = mj.site(task.EE_SITE).id
        self.mj_model = mj
        self._chain = ChainDynamics(mj) if physics == "fast" else None
        super().__init__(sys=mjcf.load_model(mj), backend="mjx", n_frames=task.N_FRAMES)

    # -- Brax Env interface ---------------------------------------------------------------------
    @property
    def observation_size(self) -> int:
        return self.obs_dim

    @property
    def action_size(self) -> int:
        return self.action_dim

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
        ps = self.pipeline_init(q, jnp.zeros(self.sys.nv, jnp.float32), ctrl=q)
        obs = self._obs(ps)
        return self._state(ps, obs, goal, jnp.bool_(False), {}, {})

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
        return self._state(ps, obs, state.info["goal"], bad | diverged, state.info, state.metrics)

    def _physics_step(self, ps, ctrl: jax.Array):
        """``N_FRAMES`` physics steps with ``ctrl`` held. ``physics="mjx"``: Brax's ``pipeline_step``
        (``mjx.step`` each substep). ``"fast"``: the first ``N_FRAMES - 1`` substeps by
        :class:`ChainDynamics` on (qpos, qvel) only, the last one by ``mjx.step`` through Brax's pipeline,
        so the returned pipeline state (every MJX field, Brax's ``x``/``xd``) is built exactly as before."""
        if self._chain is None:
            return self.pipeline_step(ps, ctrl)
        n = self._n_frames - 1
        c = tuple(ctrl[i] for i in range(self.sys.nu))

        def body(qv, _):
            return self._chain.step(*qv, c), None

        qv = (tuple(ps.qpos[i] for i in range(self.sys.nq)), tuple(ps.qvel[i] for i in range(self.sys.nv)))
        q, v = jax.lax.scan(body, qv, None, n)[0]
        ps = ps.replace(qpos=jnp.stack(q), qvel=jnp.stack(v), time=ps.time + n * self.sys.opt.timestep)
        return self._pipeline.step(self.sys, ps, ctrl, self._debug)

    def _obs(self, ps) -> jax.Array:
        gripper = task.gripper_closure(ps.qpos[jnp.array(self._fadr)])
        return task.make_obs(ps.qpos[:6], ps.qvel[:6], gripper, ps.site_xpos[self._ee])

    def _state(self, ps, obs: jax.Array, goal: jax.Array, nan: jax.Array, info: dict, metrics: dict) -> State:
        """``info``/``metrics`` of the previous state are carried over (Brax's wrappers keep theirs there)."""
        achieved = task.achieved_from_obs(obs)
        success = self.is_success(achieved, goal) & ~nan
        reward = jnp.where(nan, jnp.zeros(()), self.compute_reward(achieved, goal))
        # float32 done, as Brax's wrappers and trainers need (bool flags are in info).
        done = (success | nan).astype(jnp.float32)
        info = {**info, "goal": goal, "achieved": achieved, "success": success, "nan": nan}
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


def ik_distance(mj: mujoco.MjModel, goal, restarts: int = 8, iters: int = 100, seed: int = 0,
                tol: float = 1e-3) -> float:
    """Smallest ||ee - goal|| found by damped least-squares IK (MuJoCo C) over the 5 controlled joints,
    clamped to the Table 4.1 ranges, from home and ``restarts - 1`` random starts. An upper bound on the
    true distance from ``goal`` to the reachable set (used to check the goal space is reachable)."""
    import numpy as np

    d = mujoco.MjData(mj)
    rng = np.random.default_rng(seed)
    goal = np.asarray(goal, float)
    ee = mj.site(task.EE_SITE).id
    jacp = np.zeros((3, mj.nv))
    best = np.inf
    for r in range(restarts):
        q = np.zeros(5) if r == 0 else rng.uniform(task.JOINT_LOW, task.JOINT_HIGH)
        for _ in range(iters):
            d.qpos[:] = 0
            d.qpos[:5] = q
            mujoco.mj_kinematics(mj, d)
            err = goal - d.site_xpos[ee]
            dist = float(np.linalg.norm(err))
            best = min(best, dist)
            if dist < tol:
                return best
            mujoco.mj_comPos(mj, d)
            mujoco.mj_jacSite(mj, d, jacp, None, ee)
            J = jacp[:, :5]
            dq = J.T @ np.linalg.solve(J @ J.T + 1e-3 * np.eye(3), err)
            q = np.clip(q + np.clip(dq, -0.3, 0.3), task.JOINT_LOW, task.JOINT_HIGH)
    return best


register_environment("asp_jax_ur3e", UR3e)

__all__ = ["PHYSICS", "ChainDynamics", "UR3e", "ik_distance", "load_mj_model"]
