"""Curricula: who chooses Bob's goals (thesis §6, §7.3), each a *teacher* of four pure functions
(``init``, ``propose``, ``learn``, ``minibatch``; described in ``random_goals``) that the one training
loop (``asp_jax.program.Program.iteration``, Algorithm 1) calls without branching on its name.

- ``random``: goals uniform in the target goal space (``random_goals``, §7.3.1).
- ``asp``: asymmetric self-play, Alice proposes by reaching (``asp``, Algorithms 1-2, §6.2-6.4).
- ``her``: random goals with hindsight relabelling of Bob's minibatches (``her``, §7.3.3).
- ``vds``: goals where Bob's critics disagree (``vds``; Zhang et al. 2020, not in the thesis).
- ``mega``: Bob's rarest achieved goals (``mega``; after Pitis et al. 2020, not in the thesis).

A new teacher is one new module with those four functions and one line in ``TEACHERS``.
"""

from __future__ import annotations

from types import SimpleNamespace

from asp_jax.curricula import asp, her, mega, random_goals, vds

TEACHERS = {
    "random": random_goals,
    "asp": asp,
    "her": SimpleNamespace(init=random_goals.init, propose=random_goals.propose, learn=random_goals.learn,
                           minibatch=her.minibatch),
    "vds": vds,
    "mega": mega,
}


def get(name: str):
    if name not in TEACHERS:
        raise ValueError(f"unknown curriculum {name!r}; teachers: {', '.join(TEACHERS)}")
    return TEACHERS[name]
