"""MuJoCo's ``implicitfast`` step for a chain of servo-driven joints, as scalar JAX arithmetic (the UR3e
env's ``physics="fast"`` and ``"chain"``, ``asp_jax.envs.ur3e.env``).

:class:`ChainDynamics` computes one physics step of ``models/ur3e.xml`` as MJX computes it (forward
kinematics, composite mass matrix, Newton-Euler bias forces, clamped servo forces, an unrolled Cholesky
solve), with every quantity a scalar: under ``vmap`` each becomes a [B] vector, ~5x cheaper than
``mjx.step`` on CPU. It refuses, in ``__init__``, any model outside the assumptions it makes (listed in
``ChainDynamics._check``). ``tests/test_ur3e.py`` checks one substep against ``mjx.step`` from random
states and each refusal; ``bench/bench_env.py --check`` compares whole rollouts.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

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
    by joint position/velocity servos (``models/ur3e.xml``; branches are fine, its two fingers share a
    parent), computed as MJX computes it: forward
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
        self.site_body = [int(b) for b in mj.site_bodyid]
        self.site_pos = [_const_vec(p) for p in mj.site_pos]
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
        """Raises ``ValueError`` naming each assumption ``mj`` breaks (one clause per assumption)."""
        D = mujoco.mjtDisableBit
        off = lambda bit: bool(mj.opt.disableflags & bit)  # noqa: E731
        contacts = not (off(D.mjDSBL_CONSTRAINT) or off(D.mjDSBL_CONTACT))
        limits = not (off(D.mjDSBL_CONSTRAINT) or off(D.mjDSBL_LIMIT))
        gravity = not off(D.mjDSBL_GRAVITY) and bool(np.any(mj.opt.gravity))
        rules = (
            (mj.opt.integrator != mujoco.mjtIntegrator.mjINT_IMPLICITFAST, "the integrator must be implicitfast"),
            (np.any(mj.body_jntnum[1:] != 1), "every body needs exactly one joint (no welded or multi-joint bodies)"),
            (np.any((mj.jnt_type != mujoco.mjtJoint.mjJNT_HINGE) & (mj.jnt_type != mujoco.mjtJoint.mjJNT_SLIDE)),
             "only hinge and slide joints (no free or ball joints)"),
            (contacts and (mj.npair > 0 or np.any(mj.geom_contype)),
             "no contacts (disable them, or give every geom contype 0 and no contact pairs)"),
            (limits and np.any(mj.jnt_limited), "no joint limits (limited=false, or disable limits)"),
            (mj.neq > 0, "no equality constraints"),
            (mj.ntendon > 0, "no tendons"),
            (mj.nflex > 0, "no flexes"),
            (mj.nmocap > 0, "no mocap bodies"),
            (mj.nsensor > 0, "no sensors"),
            (mj.nplugin > 0, "no plugins"),
            (np.any(mj.jnt_stiffness), "no joint springs (stiffness 0)"),
            (np.any(mj.dof_frictionloss), "no friction loss"),
            (mj.na > 0 or np.any(mj.actuator_dyntype), "actuators without dynamics (no activations)"),
            (np.any(mj.actuator_trntype != mujoco.mjtTrn.mjTRN_JOINT), "actuators must act on a joint (trn joint)"),
            (np.any(mj.actuator_gaintype != mujoco.mjtGain.mjGAIN_FIXED)
             or np.any(mj.actuator_biastype != mujoco.mjtBias.mjBIAS_AFFINE),
             "actuators must be fixed-gain, affine-bias (position/velocity servos)"),
            (off(D.mjDSBL_ACTUATION), "actuation must be enabled"),
            (gravity and (np.any(mj.body_gravcomp[1:] != 1) or np.any(mj.jnt_actgravcomp)),
             "gravity must be off or fully compensated (gravcomp 1 on every body, as a passive force)"),
            (bool(mj.opt.density or mj.opt.viscosity or np.any(mj.opt.wind)), "no fluid forces"),
        )
        bad = [msg for broken, msg in rules if broken]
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

    def positions(self, q):
        """MuJoCo's ``xpos`` [nbody, 3] (body frame origins) and ``site_xpos`` [nsite, 3] at ``q`` (a tuple)."""
        R, p = self._frames(q)[:2]
        sites = [_vadd(p[b], _mv(R[b], pos)) for b, pos in zip(self.site_body, self.site_pos)]
        as_array = lambda points: jnp.stack([jnp.stack([jnp.asarray(x, jnp.float32) for x in pt]) for pt in points])
        return as_array(p), as_array(sites)

    def step(self, q, v, ctrl):
        a = self.accel(q, v, ctrl)
        v = tuple(_add(vi, _mul(self.dt, ai)) for vi, ai in zip(v, a))
        q = tuple(_add(qi, _mul(self.dt, vi)) for qi, vi in zip(q, v))
        return q, v


__all__ = ["ChainDynamics"]
