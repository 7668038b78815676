"""How diverse Bob's training goals are (issue 20; the thesis asks how diverse Alice's goals are, §8).

A fixed grid of ``train.goal_grid_cells`` cells per axis over the bounding box of the target goal space
(the env's ``sample_goal``). The *target cells* are the cells that 20,000 draws of ``sample_goal`` (a
fixed key) fall into, so for the UR3e's quarter-sphere shell only the cells the shell reaches count. Per
chunk and seed, over the chunk's ``train.eval_every`` training goals (Alice's, or the target sampler's
under random goals and HER):

- ``goal_coverage``: the share of target cells holding at least one goal;
- ``goal_entropy``: the entropy (nats) of the goals' histogram over the target cells (0 for one cell;
  at most ``log(target cells)``); goals outside the target cells count for neither;
- ``alice_goal_success``: the share of Alice's goals (not the random goal of every k-th episode) that
  Bob reached; NaN without Alice.

Random goals give the reference: the coverage a curriculum reaches with the same number of goals.
"""

from __future__ import annotations

import dataclasses
import functools

import jax
import jax.numpy as jnp
import numpy as np

TARGET_DRAWS = 20_000


@dataclasses.dataclass(frozen=True)
class GoalGrid:
    lo: np.ndarray  # [goal_dim] lower corner
    hi: np.ndarray  # [goal_dim] upper corner
    cells: int  # per axis
    target: np.ndarray  # [cells ** goal_dim] bool, the target cells

    @property
    def num_target(self) -> int:
        return int(self.target.sum())


def cell_index(grid: GoalGrid, goals: jax.Array, xp=jnp) -> tuple[jax.Array, jax.Array]:
    """(flat cell index, inside the box) of goals [..., goal_dim]; outside goals get index 0. ``xp``: jax.numpy
    in the program, numpy for the grid's own target cells (no op-by-op dispatch while a program is built)."""
    x = (goals - grid.lo) / (grid.hi - grid.lo) * grid.cells
    idx = xp.floor(x).astype(np.int32)
    inside = xp.all((idx >= 0) & (idx < grid.cells), axis=-1)
    flat = xp.ravel_multi_index(tuple(xp.moveaxis(idx, -1, 0)), (grid.cells,) * idx.shape[-1], mode="clip")
    return xp.where(inside, flat, 0), inside


def target_cell_index(grid: GoalGrid, goals: jax.Array) -> tuple[jax.Array, jax.Array]:
    """(flat cell index, in a target cell) of goals [..., goal_dim], in the program."""
    flat, inside = cell_index(grid, goals)
    return flat, inside & jnp.asarray(grid.target)[flat]


@functools.lru_cache(maxsize=8)
def goal_grid(env, cells: int, seed: int = 0) -> GoalGrid:
    """The grid of ``env``'s target goal space (``TARGET_DRAWS`` draws of its ``sample_goal``), computed
    eagerly, also inside a trace, and once per env instance (the program and MEGA share it)."""
    with jax.ensure_compile_time_eval():
        keys = jax.random.split(jax.random.PRNGKey(seed), TARGET_DRAWS)
        g = np.asarray(jax.jit(jax.vmap(env.sample_goal))(keys), np.float64)
    lo, hi = g.min(0), g.max(0)
    pad = 1e-6 * np.maximum(hi - lo, 1e-6)  # the largest draw falls inside the last cell
    grid = GoalGrid(lo=(lo - pad).astype(np.float32), hi=(hi + pad).astype(np.float32), cells=int(cells),
                    target=np.zeros(int(cells) ** g.shape[1], bool))
    flat, inside = cell_index(grid, g.astype(np.float32), xp=np)
    grid.target[flat[inside]] = True
    return grid


def goal_metrics(grid: GoalGrid, goals: jax.Array, success: jax.Array, from_alice: jax.Array) -> dict:
    """``goal_coverage``, ``goal_entropy`` and ``alice_goal_success`` of goals [N, goal_dim] with Bob's
    success [N] and whether Alice proposed each [N] (the module docstring defines them)."""
    flat, in_target = target_cell_index(grid, goals)
    counted = in_target.astype(jnp.float32)
    counts = jnp.zeros(grid.target.shape, jnp.float32).at[flat].add(counted)
    p = counts / jnp.maximum(counts.sum(), 1.0)
    entropy = -jnp.sum(jnp.where(p > 0, p * jnp.log(jnp.where(p > 0, p, 1.0)), 0.0))
    n_alice = jnp.sum(from_alice.astype(jnp.float32))
    reached = jnp.sum((success & from_alice).astype(jnp.float32))
    return {"goal_coverage": jnp.sum(counts > 0) / grid.num_target, "goal_entropy": entropy,
            "alice_goal_success": jnp.where(n_alice > 0, reached / jnp.maximum(n_alice, 1.0), jnp.nan)}


__all__ = ["GoalGrid", "cell_index", "goal_grid", "goal_metrics", "target_cell_index"]
