"""HER with non-uniform goal sampling (the thesis's §7.4.2 suggestion, issue 40): Bob's training goals lean
towards the parts of the target goal space where he has recently failed, and his minibatches are
HER-relabelled as under ``her`` (``curriculum.her``).

Each slot draws ``curriculum.her_focus.candidates`` goals from the target goal space and picks one with
probability proportional to ``floor + failure(cell)``: ``failure`` is an exponential moving average
(``decay`` per iteration) of Bob's failure on the training goals that fell in each cell of the diversity
grid (``train.goal_grid_cells``, ``asp_jax.diversity``), starting at 1 (a cell not yet tried counts as
failed). With one candidate, or a large ``floor``, the goals are HER's uniform ones. The teacher reads
only Bob's outcomes on its own goals, never the task's subspace labels.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import jax
import jax.numpy as jnp
from flax import struct

from asp_jax import diversity
from asp_jax.config import option
from asp_jax.curricula.base import Teacher


@dataclass(frozen=True)
class FocusConfig:
    """``curriculum.her_focus``."""

    candidates: int = option(8, lo=1, doc="target-space goals drawn per slot, one picked by its cell's failure")
    floor: float = option(0.2, lo=0.0, lo_open=True, doc="weight added to every cell's failure (large: uniform)")
    decay: float = option(0.9, lo=0.0, hi=1.0, hi_open=True,
                          doc="per-iteration decay of the failure average (0: the last iteration's only)")


@struct.dataclass
class FocusState:
    failure: jax.Array  # [cells ** goal_dim] moving average of Bob's failure per cell of the goal grid


def update_failure(failure: jax.Array, cells: jax.Array, counted: jax.Array, failed: jax.Array,
                   decay: float) -> jax.Array:
    """The moving average of cells that got goals this iteration: ``decay`` x old + (1 - decay) x their
    failure share; ``cells`` [B] the goals' cells, ``counted`` [B] in a target cell, ``failed`` [B]."""
    n = jnp.zeros_like(failure).at[cells].add(counted.astype(jnp.float32))
    f = jnp.zeros_like(failure).at[cells].add((counted & failed).astype(jnp.float32))
    return jnp.where(n > 0, decay * failure + (1.0 - decay) * f / jnp.maximum(n, 1.0), failure)


class HERFocus(Teacher):
    name = "her_focus"
    options = FocusConfig
    relabels = True
    columns = ("focus_failure",)  # mean failure average over the target cells

    @functools.cached_property
    def goal_grid(self) -> diversity.GoalGrid:
        return diversity.goal_grid(self.env, self.cfg.train.goal_grid_cells)

    def init(self, key: jax.Array) -> FocusState:
        return FocusState(failure=jnp.ones(self.goal_grid.target.shape, jnp.float32))

    def propose(self, state, bob, buffer, inits, random_goals, reset_keys, key):
        o, env = self.opts, self.env

        def one(k):
            k_cand, k_pick = jax.random.split(k)
            cand = jax.vmap(env.sample_goal)(jax.random.split(k_cand, o.candidates))
            flat, in_target = diversity.target_cell_index(self.goal_grid, cand)
            w = o.floor + jnp.where(in_target, state.failure[flat], 1.0)
            return cand[jax.random.choice(k_pick, o.candidates, p=w / jnp.sum(w))]

        goals = jax.vmap(one)(jax.random.split(key, self.num_envs))
        return goals, jnp.ones((self.num_envs,), bool), goals

    def learn(self, state, record, from_teacher, bob_result, buffer, key):
        flat, in_target = diversity.target_cell_index(self.goal_grid, record)
        failure = update_failure(state.failure, flat, in_target, ~bob_result.success, self.opts.decay)
        target = jnp.asarray(self.goal_grid.target)
        mean = jnp.sum(jnp.where(target, failure, 0.0)) / self.goal_grid.num_target
        return FocusState(failure=failure), buffer, {"focus_failure": mean}
