"""Damped least-squares inverse kinematics of the UR3e (MuJoCo C): checks that the goal space is reachable
(``tests/test_ur3e.py``, ``bench/bench_env.py --reach``). Not part of the package: no env or learner uses it."""

from __future__ import annotations

import mujoco
import numpy as np

from asp_jax.envs.ur3e import task


def ik_distance(mj: mujoco.MjModel, goal, restarts: int = 8, iters: int = 100, seed: int = 0,
                tol: float = 1e-3, q0=None) -> float:
    """Smallest ||ee - goal|| found by damped least-squares IK (MuJoCo C) over the 5 controlled joints,
    clamped to the Table 4.1 ranges, from home (or ``q0``) and ``restarts - 1`` random starts. An upper bound
    on the true distance from ``goal`` to the reachable set (used to check the goal space is reachable)."""
    return ik_solve(mj, goal, restarts, iters, seed, tol, q0)[0]


def ik_solve(mj: mujoco.MjModel, goal, restarts: int = 8, iters: int = 100, seed: int = 0,
             tol: float = 1e-3, q0=None) -> tuple[float, np.ndarray]:
    """``ik_distance`` with the joint angles [5] that reached it."""
    d = mujoco.MjData(mj)
    rng = np.random.default_rng(seed)
    goal = np.asarray(goal, float)
    ee = mj.site(task.EE_SITE).id
    jacp = np.zeros((3, mj.nv))
    best, best_q = np.inf, np.zeros(5)
    for r in range(restarts):
        q = (np.zeros(5) if q0 is None else np.asarray(q0, float)) if r == 0 else rng.uniform(task.JOINT_LOW,
                                                                                               task.JOINT_HIGH)
        for _ in range(iters):
            d.qpos[:] = 0
            d.qpos[:5] = q
            mujoco.mj_kinematics(mj, d)
            err = goal - d.site_xpos[ee]
            dist = float(np.linalg.norm(err))
            if dist < best:
                best, best_q = dist, q.copy()
            if dist < tol:
                return best, best_q
            mujoco.mj_comPos(mj, d)
            mujoco.mj_jacSite(mj, d, jacp, None, ee)
            J = jacp[:, :5]
            dq = J.T @ np.linalg.solve(J @ J.T + 1e-3 * np.eye(3), err)
            q = np.clip(q + np.clip(dq, -0.3, 0.3), task.JOINT_LOW, task.JOINT_HIGH)
    return best, best_q


__all__ = ["ik_distance", "ik_solve"]
