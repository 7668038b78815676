"""Hindsight experience replay as a teacher (Andrychowicz et al. 2017; thesis §7.3.3, Table 7.2): random
goals, with every one of Bob's minibatches relabelled by ``asp_jax.hindsight`` (``curriculum.her``: ``k``,
``strategy``, ``terminal``; ``curricula.base.Teacher.minibatch`` relabels for a teacher that ``relabels``)."""

from __future__ import annotations

from asp_jax.curricula.base import Teacher


class HER(Teacher):
    name = "her"
    relabels = True
