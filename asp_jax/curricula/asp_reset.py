"""ASP with periodic Alice resets (the thesis's §7.4.1 proposal, after Active Domain Randomization's trick,
Mehta et al. 2019; issue 40): every ``curriculum.asp_reset.reset_every`` iterations each Alice starts
again from fresh parameters and optimiser state, so a teacher stuck on goals Bob has mastered (or can never
reach) is replaced. Everything else is ASP (``curricula.asp``), whose options this section also holds.
"""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp

from asp_jax.agents import ppo
from asp_jax.config import option
from asp_jax.curricula.asp import ASP, ASPConfig


@dataclass(frozen=True)
class ResetConfig(ASPConfig):
    """``curriculum.asp_reset``: ASP's options and the reset period."""

    reset_every: int = option(50, lo=1, doc="iterations between Alice resets (each iteration is num_envs episodes)")


class ASPReset(ASP):
    name = "asp_reset"
    options = ResetConfig
    moved = {}  # no configs of before issue 38
    columns = ASP.columns + ("alice_resets",)

    def learn(self, state, record, from_alice, bob, buffer, key):
        k_learn, k_fresh = jax.random.split(key)
        state, buffer, metrics = super().learn(state, record, from_alice, bob, buffer, k_learn)
        due = state.iteration % self.opts.reset_every == 0  # after the update of every reset_every-th iteration
        fresh = jax.vmap(lambda k: ppo.init(self.alice_spec, k))(jax.random.split(k_fresh, self.opts.num_alices))
        fresh = fresh.replace(hyper=state.alices.hyper)  # a sweep's per-seed values stay
        alices = jax.tree.map(lambda f, a: jnp.where(due, f, a), fresh, state.alices)
        return state.replace(alices=alices), buffer, metrics | {"alice_resets": due.astype(jnp.float32)}
