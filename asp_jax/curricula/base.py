"""The teacher interface: who chooses Bob's goals, as one class per curriculum (thesis §6, §7.3).

The one training loop (``asp_jax.program.Program.iteration``, Algorithm 1) holds Bob, his replay and an
opaque ``teacher_state``; it calls a teacher's hooks and never reads its state or its name. A teacher is
built once per program from the config, the env and Bob's spec (``Teacher(cfg, env, bob_spec)``), and
its hooks are pure functions of one seed's values, so ``vmap`` over seeds applies to them unchanged.

This base class is random goals (§7.3.1): every hook has the behaviour of a teacher that learns nothing,
so a new teacher overrides only what it changes. The hooks, in the order an iteration calls them:

- ``init(key) -> state``: the teacher's state pytree for one seed (None for a teacher without one).
- ``initial_states(key) -> [B, init_dim] | None``: the slots' initial states (None: the env's, by
  ``env.init``).
- ``propose(state, bob, buffer, inits, random_goals, reset_keys, key) -> (goals [B, goal_dim],
  from_teacher [B], record)``: the iteration's goals, whether the teacher chose each (else a target-space
  goal; ``from_alice`` in the run directory), and what ``learn`` needs. ``bob`` is Bob's ``TD3State``
  (VDS reads his critics), ``buffer`` his replay (MEGA reads its achieved goals).
- ``learn(state, record, from_teacher, bob_result, buffer, key) -> (state, buffer, metrics)``: the update
  from Bob's outcome (``rollout.EpisodeResult`` [B]); it may add transitions to Bob's replay. ``metrics``
  holds scalars named in ``columns``.
- ``minibatch(state, buffer, idx, key) -> rows``: rows ``idx`` of Bob's replay as the minibatch of one
  update (the program draws ``idx``, uniformly or by priority: that is Bob's business); the base relabels
  with HER (``curriculum.her``) where the teacher ``relabels`` or under ``curriculum.hindsight``.
- ``extra(state, buffer, key) -> rows | None``: ``extra_rows`` more rows appended to each minibatch (ASP's
  demonstration buffer), with any per-row fields Bob's update reads (``demo``: the imitation mask;
  ``weight``: importance weights, 1 where absent).

And for the host: ``columns`` / ``counters(state)`` (metrics.csv columns: iteration means, per-chunk
integers in ``int_columns``), ``env_steps(state)`` (the teacher's own env steps, for throughput),
``side_buffer_bytes()`` (memory beyond Bob's replay), ``with_hyper(state, values)`` (a sweep's per-seed
values of the teacher's traced hyperparameters) and ``show(state, home, key)`` (one proposal from the home
pose for ``asp-jax render``).

The config: a teacher's own options are the frozen dataclass ``options``, its YAML section
``curriculum.<name>`` (``config.option`` fields; the teacher reads them as ``self.opts``), cross-checked by
``check(cfg, source)``; ``relabels`` says it reads ``curriculum.her``. ``asp_jax.curricula.register``
records them in ``config.TEACHER_SCHEMAS``, so a section of another teacher is refused in one line.

A new teacher is one module with a subclass and one line in ``asp_jax.curricula``'s built-ins
(README, "Add a teacher").
"""

from __future__ import annotations

from typing import Any, ClassVar

import jax
import jax.numpy as jnp

from asp_jax import hindsight, replay
from asp_jax.config import ConfigError


class Teacher:
    """Random goals, and the interface every teacher implements (see the module docstring)."""

    name: ClassVar[str] = "random"
    options: ClassVar[type | None] = None  # its config section curriculum.<name>: a frozen dataclass (config.option)
    relabels: ClassVar[bool] = False  # Bob's minibatches are always HER-relabelled (curriculum.her applies)
    moved: ClassVar[dict[str, str]] = {}  # flat curriculum key before issue 38 -> field of options (config --migrate)
    columns: ClassVar[tuple[str, ...]] = ()  # learn()'s metrics, averaged over a chunk into metrics.csv
    int_columns: ClassVar[tuple[str, ...]] = ()  # counters(state), one integer per chunk
    extra_rows: int = 0  # rows extra() appends to each of Bob's minibatches

    def __init__(self, cfg, env, bob_spec):
        self.cfg, self.env, self.bob_spec = cfg, env, bob_spec
        self.num_envs = cfg.train.num_envs
        given = cfg.curriculum.options
        self.opts = given if given is not None else (self.options() if self.options else None)  # its section

    @staticmethod
    def check(cfg, source: str) -> None:
        """The config's cross-checks that concern this teacher; raises ``config.ConfigError`` in one line. A
        teacher without demonstration rows refuses Bob's imitation loss, which would read none."""
        if cfg.td3.bc_coef > 0:
            raise ConfigError(f"{source}: td3.bc_coef = {cfg.td3.bc_coef}: the imitation loss needs demonstrations, "
                              f"which teacher {cfg.curriculum.name!r} does not give (curriculum.asp.demo_buffer does)")

    # -- the iteration's hooks ------------------------------------------------------------------------
    def init(self, key: jax.Array) -> Any:
        return None

    def initial_states(self, key: jax.Array) -> jax.Array | None:
        return None

    def propose(self, state, bob, buffer, inits, random_goals, reset_keys, key):
        return random_goals, jnp.zeros((self.num_envs,), bool), None

    def learn(self, state, record, from_teacher, bob_result, buffer, key):
        return state, buffer, {}

    def minibatch(self, state, buffer, idx: jax.Array, key: jax.Array) -> dict:
        relabel, n = self.relabels or self.cfg.curriculum.hindsight, self.cfg.td3.n_step
        if relabel or n > 1:
            return hindsight.minibatch(self.cfg.curriculum.her, self.env, buffer, idx, key, n, relabel)
        return replay.gather(buffer, idx)

    def extra(self, state, buffer, key: jax.Array) -> dict | None:
        return None

    # -- the host's hooks -----------------------------------------------------------------------------
    def counters(self, state) -> dict:
        return {}

    def env_steps(self, state) -> jax.Array:
        return jnp.zeros((), jnp.int32)

    def side_buffer_bytes(self) -> int:
        return 0

    def with_hyper(self, state, values: dict) -> Any:
        return state

    def show(self, state, home: jax.Array, key: jax.Array) -> tuple[jax.Array, jax.Array | None, jax.Array | None]:
        """(goal, the teacher's env observations [T, obs_dim] or None, their mask [T] or None) of one
        proposal from ``home``, for ``asp-jax render``; here a target-space goal."""
        return self.env.sample_goal(key), None, None
