"""Minimum-density goals, in the spirit of MEGA (Pitis et al. 2020), a goal teacher of the literature to
set against ASP (issue 20): Bob's goals are goals he has already achieved where those are rarest.

Each slot draws ``curriculum.mega.candidates`` achieved goals from Bob's replay (``achieved_next`` of
uniformly drawn rows) and ``kde_samples`` more as the density sample, and proposes the
candidate of lowest density under a Gaussian kernel density estimate of the sample (bandwidth
``bandwidth``, in goal units): the sparse edge of what Bob reaches, so the frontier
moves outwards. Left out from MEGA: its cutoff of candidates by Bob's value (achievability), and its
density model's refits (the sample is fresh every iteration). Until the replay holds a transition the
goals are random.

With ``target_only`` (not in MEGA) only candidates in the target cells of the program's
goal grid (``asp_jax.diversity``) are proposed, and a slot with none keeps its random goal: on the UR3e
most of Bob's rarest achieved goals lie outside the evaluated quarter sphere (docs/RESULTS.md, issue 20).

Its goals count as the teacher's (``from_alice``). Bob's minibatches are as under random goals
(relabelled with ``curriculum.hindsight``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import jax
import jax.numpy as jnp

from asp_jax import diversity, replay
from asp_jax.config import option
from asp_jax.curricula.base import Teacher


@dataclass(frozen=True)
class MEGAConfig:
    """``curriculum.mega``."""

    candidates: int = option(64, lo=1, doc="achieved goals from Bob's replay scored per slot by density")
    kde_samples: int = option(256, lo=1, doc="achieved goals of the density estimate per slot")
    bandwidth: float = option(0.1, lo=0.0, lo_open=True, doc="Gaussian kernel width, in goal units")
    target_only: bool = option(False, doc="only candidates in the target goal space's cells (train.goal_grid_cells) "
                                          "are proposed, else the slot's random goal (not in MEGA)")


def log_density(points: jax.Array, sample: jax.Array, bandwidth: float) -> jax.Array:
    """log of the Gaussian KDE of ``sample`` [M, d] at ``points`` [N, d], up to a constant: [N]."""
    d2 = jnp.sum((points[:, None, :] - sample[None, :, :]) ** 2, -1)
    return jax.scipy.special.logsumexp(-0.5 * d2 / bandwidth**2, axis=1)


class MEGA(Teacher):
    name = "mega"
    options = MEGAConfig
    moved = {"mega_candidates": "candidates", "mega_kde_samples": "kde_samples", "mega_bandwidth": "bandwidth",
             "mega_target_only": "target_only"}

    @functools.cached_property
    def goal_grid(self) -> diversity.GoalGrid:
        """The diversity metrics' grid (``train.goal_grid_cells``; the program's), for ``target_only``."""
        return diversity.goal_grid(self.env, self.cfg.train.goal_grid_cells)

    def propose(self, state, bob, buffer, inits, random_goals, reset_keys, key):
        cur = self.opts

        def one(k, fallback):
            k_cand, k_kde = jax.random.split(k)
            cand = replay.gather(buffer, replay.sample_indices(buffer, k_cand, cur.candidates))
            sample = replay.gather(buffer, replay.sample_indices(buffer, k_kde, cur.kde_samples))
            dens = log_density(cand["achieved_next"], sample["achieved_next"], cur.bandwidth)
            ok = jnp.ones(dens.shape, bool)
            if cur.target_only:
                ok = diversity.target_cell_index(self.goal_grid, cand["achieved_next"])[1]
            pick = jnp.argmin(jnp.where(ok, dens, jnp.inf))
            return jnp.where((buffer.size > 0) & ok[pick], cand["achieved_next"][pick], fallback)

        goals = jax.vmap(one)(jax.random.split(key, self.num_envs), random_goals)
        return goals, jnp.ones((self.num_envs,), bool), None
