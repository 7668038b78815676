"""Curricula: who chooses Bob's goals (thesis §6, §7.3), each a *teacher* class (``curricula.base.Teacher``:
its hooks, state and metric columns) that the one training loop (``asp_jax.program.Program.iteration``,
Algorithm 1) calls without reading its state or its name.

- ``random``: goals uniform in the target goal space (``random_goals``, §7.3.1).
- ``asp``: asymmetric self-play, Alice proposes by reaching (``asp``, Algorithms 1-2, §6.2-6.4).
- ``her``: random goals with hindsight relabelling of Bob's minibatches (``her``, §7.3.3).
- ``vds``: goals where Bob's critics disagree (``vds``; Zhang et al. 2020, not in the thesis).
- ``mega``: Bob's rarest achieved goals (``mega``; after Pitis et al. 2020, not in the thesis).

A new teacher is one new module with a ``Teacher`` subclass and one line in ``TEACHERS`` (or a
``register`` call from outside the package; README, "Add a teacher").
"""

from __future__ import annotations

from asp_jax import config
from asp_jax.curricula.asp import ASP
from asp_jax.curricula.base import Teacher
from asp_jax.curricula.her import HER
from asp_jax.curricula.mega import MEGA
from asp_jax.curricula.random_goals import RandomGoals
from asp_jax.curricula.vds import VDS

TEACHERS: dict[str, type[Teacher]] = {t.name: t for t in (RandomGoals, ASP, HER, VDS, MEGA)}


def register(cls: type[Teacher]) -> type[Teacher]:
    """Adds a teacher class under its ``name`` (usable as a decorator)."""
    if not (isinstance(cls, type) and issubclass(cls, Teacher)):
        raise TypeError(f"{cls!r} is not a subclass of asp_jax.curricula.base.Teacher")
    TEACHERS[cls.name] = cls
    if cls.name not in config.CURRICULA:  # so a config may name it
        config.CURRICULA.append(cls.name)
    return cls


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
