"""The point-mass U-maze task, independent of the array library (issue 40 (c): a goal space with a harder
subspace, the setting of the mazes where MEGA's paper, Pitis et al. 2020, reports HER failing).

The thesis's 2-D point mass (§4.1.2, ``asp_jax.envs.pointmass``: position in [-1.5, 1.5]^2, a move of at
most 0.05 per axis, success within 0.05, reward 1 on success else 0) with one wall, ``WALL``, from the
left edge to x = 0.5 at |y| < 0.25: a U whose two arms are joined on the right. Home is (-1, -1), in the
lower arm. The hard subspace, ``HARD`` (x < -0.25, y > 0.25: 19.5 % of the free area), is the far end of
the upper arm: at least 95 moves from home along the corridor, where a straight line runs into the wall.

Moves (``move``): x first, then y; a move that would end inside the wall is not made on that axis, so the
point slides along the wall. A move (<= 0.05) is thinner than the wall (0.5), so nothing tunnels.

Goals and random initial states are uniform over the free area (``from_unit``: the three free rectangles
drawn by area). The evaluation (``evaluation_goals``) is a fixed set, the same for every seed and
evaluation: ``round(HARD_SHARE x n)`` goals of the hard subspace and the rest outside it, drawn once from
a fixed NumPy seed, so success per subspace is measured on the same goals by every run. Teachers never
see the labels: only the evaluation's ``eval_success_hard`` / ``eval_success_easy`` columns use them.

One definition for the JAX env (``asp_jax.envs.maze``) and the Gymnasium twin (``asp_jax.apps.gym``); every
function works on numpy and on jax arrays, picking the module from its inputs.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

BOUND = 1.5
MAX_ACTION = 0.05
SUCCESS_RADIUS = 0.05
WALL = np.array([[-1.5, -0.25], [0.5, 0.25]], np.float32)  # [lo, hi] corners of the wall
HARD = np.array([[-1.5, 0.25], [-0.25, 1.5]], np.float32)  # [lo, hi] corners of the hard subspace
HARD_SHARE = 0.2
HOME = np.array([-1.0, -1.0], np.float32)
# The free area as disjoint rectangles [lo, hi]: the lower arm, the upper arm, the bend on the right.
FREE = np.array([[[-1.5, -1.5], [1.5, -0.25]], [[-1.5, 0.25], [1.5, 1.5]], [[0.5, -0.25], [1.5, 0.25]]],
                np.float32)
AREAS = np.prod(FREE[:, 1] - FREE[:, 0], axis=-1)
EVAL_SEED = 40  # the NumPy seed of the fixed evaluation goals


def _xp(*arrays):
    return jnp if any(isinstance(a, jax.Array) for a in arrays) else np


def in_box(p, box) -> object:
    """``p`` [..., 2] strictly inside the rectangle ``box`` [[lo], [hi]]."""
    xp = _xp(p)
    return xp.all((p > box[0]) & (p < box[1]), axis=-1)


def move(pos, action):
    """One move: ``action`` in policy units (clipped to [-1, 1], non-finite entries as in the point mass)
    scaled by ``MAX_ACTION``, x then y, each axis kept where it would enter the wall."""
    xp = _xp(pos, action)
    delta = MAX_ACTION * xp.clip(xp.nan_to_num(action, nan=0.0, posinf=1.0, neginf=-1.0), -1.0, 1.0)
    x = xp.clip(pos[..., 0] + delta[..., 0], -BOUND, BOUND)
    x = xp.where(in_box(xp.stack([x, pos[..., 1]], -1), WALL), pos[..., 0], x)
    y = xp.clip(pos[..., 1] + delta[..., 1], -BOUND, BOUND)
    y = xp.where(in_box(xp.stack([x, y], -1), WALL), pos[..., 1], y)
    return xp.stack([x, y], -1).astype(np.float32)


def is_success(achieved, desired, radius: float = SUCCESS_RADIUS):
    xp = _xp(achieved, desired)
    return xp.linalg.norm(achieved - desired, axis=-1) < radius


def is_hard(goal):
    """The subspace label of goals [..., 2]: in ``HARD`` (the evaluation's columns only)."""
    return in_box(goal, HARD)


def from_unit(u):
    """A point uniform over the free area from ``u`` uniform in [0, 1)^3: u[0] picks a rectangle by area,
    u[1:] the point in it."""
    xp = _xp(u)
    cum = np.cumsum(AREAS) / AREAS.sum()
    i = xp.minimum(xp.sum(u[..., :1] >= cum[:-1], axis=-1), len(AREAS) - 1)
    lo, hi = xp.asarray(FREE[:, 0])[i], xp.asarray(FREE[:, 1])[i]
    return (lo + u[..., 1:] * (hi - lo)).astype(np.float32)


def evaluation_goals(n: int) -> np.ndarray:
    """The fixed evaluation set [n, 2]: ``round(HARD_SHARE n)`` hard goals first, then the others, drawn by
    rejection from ``EVAL_SEED`` (at least 0.05 from the wall, so each is reachable without touching it)."""
    rng = np.random.default_rng(EVAL_SEED)
    n_hard = int(round(HARD_SHARE * n))
    out: list[np.ndarray] = []
    for want_hard, count in ((True, n_hard), (False, n - n_hard)):
        picked = 0
        while picked < count:
            p = from_unit(rng.random(3))
            near_wall = in_box(p, WALL + np.array([[-0.05], [0.05]], np.float32))
            if bool(is_hard(p)) == want_hard and not near_wall:
                out.append(p)
                picked += 1
    return np.stack(out).astype(np.float32)
