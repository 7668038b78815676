"""Hindsight experience replay as a teacher (Andrychowicz et al. 2017; thesis §7.3.3, Table 7.2): random
goals, with every one of Bob's minibatches relabelled by ``asp_jax.hindsight`` (``curriculum.her_k``,
``her_strategy``, ``her_terminal``)."""

from __future__ import annotations

import jax

from asp_jax import hindsight
from asp_jax.curricula.base import Teacher


class HER(Teacher):
    name = "her"

    def minibatch(self, state, buffer, idx: jax.Array, key: jax.Array) -> dict:
        return hindsight.minibatch(self.cfg.curriculum, self.env, buffer, idx, key)
