"""Random goals (thesis §7.3.1, the baseline of Figs 7.1 and 7.5): Bob's goals are drawn uniformly from the
target goal space, and the teacher learns nothing. This is ``curricula.base.Teacher`` itself, the model
for a new teacher (its docstring describes the hooks)."""

from __future__ import annotations

from asp_jax.curricula.base import Teacher


class RandomGoals(Teacher):
    name = "random"
