"""Minimum-density goals, in the spirit of MEGA (Pitis et al. 2020), a goal teacher of the literature to
set against ASP (issue 20): Bob's goals are goals he has already achieved where those are rarest.

Each slot draws ``curriculum.mega_candidates`` achieved goals from Bob's replay (``achieved_next`` of
uniformly drawn rows) and ``curriculum.mega_kde_samples`` more as the density sample, and proposes the
candidate of lowest density under a Gaussian kernel density estimate of the sample (bandwidth
``curriculum.mega_bandwidth``, in goal units): the sparse edge of what Bob reaches, so the frontier
moves outwards. Left out from MEGA: its cutoff of candidates by Bob's value (achievability), and its
density model's refits (the sample is fresh every iteration). Until the replay holds a transition the
goals are random.

With ``curriculum.mega_target_only`` (not in MEGA) only candidates in the target cells of the program's
goal grid (``asp_jax.diversity``) are proposed, and a slot with none keeps its random goal: on the UR3e
most of Bob's rarest achieved goals lie outside the evaluated quarter sphere (docs/RESULTS.md, issue 20).

Its goals count as the teacher's (``from_alice``). Bob's minibatches are as under random goals
(relabelled with ``curriculum.hindsight``).
"""

from __future__ import annotations

import functools

import jax
import jax.numpy as jnp

from asp_jax import diversity, replay
from asp_jax.curricula.base import Teacher


def log_density(points: jax.Array, sample: jax.Array, bandwidth: float) -> jax.Array:
    """log of the Gaussian KDE of ``sample`` [M, d] at ``points`` [N, d], up to a constant: [N]."""
    d2 = jnp.sum((points[:, None, :] - sample[None, :, :]) ** 2, -1)
    return jax.scipy.special.logsumexp(-0.5 * d2 / bandwidth**2, axis=1)


class MEGA(Teacher):
    name = "mega"

    @functools.cached_property
    def goal_grid(self) -> diversity.GoalGrid:
        """The diversity metrics' grid (``train.goal_grid_cells``; the program's), for ``mega_target_only``."""
        return diversity.goal_grid(self.env, self.cfg.train.goal_grid_cells)

    def propose(self, state, bob, buffer, inits, random_goals, reset_keys, key):
        cur = self.cfg.curriculum

        def one(k, fallback):
            k_cand, k_kde = jax.random.split(k)
            cand = replay.gather(buffer, replay.sample_indices(buffer, k_cand, cur.mega_candidates))
            sample = replay.gather(buffer, replay.sample_indices(buffer, k_kde, cur.mega_kde_samples))
            dens = log_density(cand["achieved_next"], sample["achieved_next"], cur.mega_bandwidth)
            ok = jnp.ones(dens.shape, bool)
            if cur.mega_target_only:
                ok = diversity.target_cell_index(self.goal_grid, cand["achieved_next"])[1]
            pick = jnp.argmin(jnp.where(ok, dens, jnp.inf))
            return jnp.where((buffer.size > 0) & ok[pick], cand["achieved_next"][pick], fallback)

        goals = jax.vmap(one)(jax.random.split(key, self.num_envs), random_goals)
        return goals, jnp.ones((self.num_envs,), bool), None
