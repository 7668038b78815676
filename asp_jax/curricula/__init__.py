"""Curricula: who chooses Bob's goals (thesis §6, §7.3), each a *teacher* class (``curricula.base.Teacher``:
its hooks, state and metric columns) that the one training loop (``asp_jax.program.Program.iteration``,
Algorithm 1) calls without reading its state or its name.

- ``random``: goals uniform in the target goal space (``random_goals``, §7.3.1).
- ``asp``: asymmetric self-play, Alice proposes by reaching (``asp``, Algorithms 1-2, §6.2-6.4).
- ``her``: random goals with hindsight relabelling of Bob's minibatches (``her``, §7.3.3).
- ``vds``: goals where Bob's critics disagree (``vds``; Zhang et al. 2020, not in the thesis).
- ``mega``: Bob's rarest achieved goals (``mega``; after Pitis et al. 2020, not in the thesis).
- ``asp_reset``: ASP with every Alice reset periodically (``asp_reset``; the thesis's §7.4.1 proposal).
- ``asp_past``: ASP with Bob trained on past Alices' goals and Alice scored against past Bobs (``asp_past``;
  §7.4.1).
- ``asp_curious``: ASP with a forward-model curiosity bonus in Alice's reward (``asp_curious``; §7.5).
- ``her_focus``: HER with goals weighted by Bob's recent failure per grid cell (``her_focus``; the
  thesis's §7.4.2 suggestion of non-uniform sampling).

A new teacher is one new module with a ``Teacher`` subclass and one line in the built-ins below (or a
``register`` call from outside the package; README, "Add a teacher"). Its options are its own config
section, ``curriculum.<name>`` (``Teacher.options``).
"""

from __future__ import annotations

from asp_jax import config
from asp_jax.curricula.asp import ASP
from asp_jax.curricula.asp_curious import ASPCurious
from asp_jax.curricula.asp_past import ASPPast
from asp_jax.curricula.asp_reset import ASPReset
from asp_jax.curricula.base import Teacher
from asp_jax.curricula.her import HER
from asp_jax.curricula.her_focus import HERFocus
from asp_jax.curricula.mega import MEGA
from asp_jax.curricula.random_goals import RandomGoals
from asp_jax.curricula.vds import VDS

TEACHERS: dict[str, type[Teacher]] = {}


def register(cls: type[Teacher]) -> type[Teacher]:
    """Adds a teacher class under its ``name`` (usable as a decorator), and its config section, cross-checks
    and old keys to the config's registry (``config.register_teacher``), so a config may name it."""
    if not (isinstance(cls, type) and issubclass(cls, Teacher)):
        raise TypeError(f"{cls!r} is not a subclass of asp_jax.curricula.base.Teacher")
    TEACHERS[cls.name] = cls
    config.register_teacher(cls.name, config.TeacherSchema(options=cls.options, relabels=cls.relabels,
                                                           check=cls.check, moved=dict(cls.moved)))
    return cls


for _builtin in (RandomGoals, ASP, HER, VDS, MEGA, HERFocus, ASPReset, ASPCurious, ASPPast):
    register(_builtin)


def get(name: str) -> type[Teacher]:
    if name not in TEACHERS:
        raise ValueError(f"unknown curriculum {name!r}; teachers: {', '.join(TEACHERS)}")
    return TEACHERS[name]


def make(cfg, env, bob_spec) -> Teacher:
    """The config's teacher (``curriculum.name``) for ``env`` and Bob's spec."""
    return get(cfg.curriculum.name)(cfg, env, bob_spec)


def metric_columns() -> tuple[str, ...]:
    """Every registered teacher's metrics.csv columns, in registry order (for readers of any run)."""
    return tuple(dict.fromkeys(c for t in TEACHERS.values() for c in t.int_columns + t.columns))


__all__ = ["TEACHERS", "Teacher", "get", "make", "metric_columns", "register"]
