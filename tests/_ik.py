"""Damped least-squares inverse kinematics of the UR3e (MuJoCo C): checks that the goal space is reachable
(``tests/test_ur3e.py``, ``bench/bench_env.py --reach``). Not part of the package: no env or learner uses it."""

from __future__ import annotations

import mujoco
import numpy as np

from asp_jax.envs.ur3e import task


def ik_distance(mj: mujoco.MjModel, goal, restarts: int = 8, iters: int = 100, seed: int = 0,
                tol: float = 1e-3) -> float:
    """Smallest ||ee - goal|| found by damped least-squares IK (MuJoCo C) over the 5 controlled joints,
    clamped to the Table 4.1 ranges, from home and ``restarts - 1`` random starts. An upper bound on the
    true distance from ``goal`` to the reachable set (used to check the goal space is reachable)."""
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


__all__ = ["ik_distance"]
