"""Typed, validated experiment configs.

A config is a tree of frozen dataclasses loaded from ``configs/*.yaml``; ``--set a.b=value`` overrides
are applied before validation. Every field declares its type and allowed values in its metadata, so an
unknown key, a wrong type or a value out of range fails on load with one line naming the file, the
field, the value and what is allowed (:class:`ConfigError`).

Sections (thesis names in brackets):
- ``env``: which environment and its task options (§4.1).
- ``ppo``: Alice's learner [Tables 5.1, 6.1, 7.1].
- ``td3``: Bob's learner [Tables 5.3, 6.1, 7.1, 7.2].
- ``curriculum``: who chooses Bob's goals, ``name``: a registered teacher (``asp_jax.curricula``: ``random``,
  ``asp``, ``her``, ``vds``, ``mega``, ...). The teacher's own
  options are the section of its name (``curriculum: {name: asp, asp: {alice_reward: time}}``), a dataclass
  its module defines and registers (``register_teacher``: also its cross-checks), so this module names no
  teacher option; ``her`` holds HER relabelling (§7.3.3), read where Bob's minibatches are relabelled. A
  section or option the chosen teacher ignores is refused in one line; so is a flat key of before issue 38,
  naming its new place (``migrate``, ``asp-jax config --migrate FILE``; run directories migrate on read).
- ``train``: sizes of the compiled program, evaluation and checkpoint cadence.

Static vs traced: integer sizes (hidden sizes, batch sizes, horizons, buffer capacity) fix array shapes
and are static; float coefficients (learning rates, noise scales, loss coefficients) are passed to the
learners as traced arrays so one program can ``vmap`` over them.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
import re
import sys
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from asp_jax.errors import UserError


class _Loader(yaml.SafeLoader):
    """YAML 1.2 floats: PyYAML (YAML 1.1) reads ``1e-4`` as a string; here it is the number users mean."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?|[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+][0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def _mapping_without_duplicates(loader, node, deep=False):
    """A YAML mapping whose keys are distinct: PyYAML keeps the last of repeated keys without a word."""
    loader.flatten_mapping(node)
    seen: dict = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r} (first at line {seen[key]})", key_node.start_mark)
        seen[key] = key_node.start_mark.line + 1
    return yaml.SafeLoader.construct_mapping(loader, node, deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_duplicates)


def yaml_load(text: str):
    """YAML text to Python values with YAML 1.2 floats (``1e-4`` is a number)."""
    return yaml.load(text, Loader=_Loader)


class ConfigError(UserError, ValueError):
    """A config that cannot be run. ``str(err)`` is a single line meant for the user."""


def _f(default, *, doc: str = "", lo=None, hi=None, lo_open=False, hi_open=False, choices=None):
    """A config field with its allowed range (``lo``/``hi`` inclusive unless ``*_open``) or choices."""
    meta = {"doc": doc, "lo": lo, "hi": hi, "lo_open": lo_open, "hi_open": hi_open, "choices": choices}
    return field(default=default, metadata=meta)


ENV_NAMES = ["pointmass", "maze", "ur3e"]  # asp_jax.envs.register adds a new env's name
CURRICULA: list[str] = []  # every registered teacher (register_teacher; the built-ins on first use, teacher_schema)
option = _f  # a teacher's options class declares its fields with it (e.g. asp_jax.curricula.asp.ASPConfig)


@dataclass(frozen=True)
class TeacherSchema:
    """What the config knows of a teacher; ``curricula.register`` records it from the teacher's class."""

    options: type | None = None  # its section: a frozen dataclass of ``option`` fields, YAML key = its name
    relabels: bool = False  # it HER-relabels Bob's minibatches, so curriculum.her applies
    check: Callable[[Any, str], None] | None = None  # check(cfg, source): its cross-checks, raising ConfigError
    moved: Mapping[str, str] = field(default_factory=dict)  # flat curriculum key before issue 38 -> its field


TEACHER_SCHEMAS: dict[str, TeacherSchema] = {}
HER_MOVED = {"her_strategy": "strategy", "her_k": "k", "her_terminal": "terminal"}  # before issue 38


def register_teacher(name: str, schema: TeacherSchema) -> None:
    TEACHER_SCHEMAS[name] = schema
    if name not in CURRICULA:  # so a config may name it
        CURRICULA.append(name)


def teacher_schema(name: str) -> TeacherSchema:
    """The registered schema of teacher ``name`` (an empty one for unknown names). The built-in
    teachers register when ``asp_jax.curricula`` is imported, which this does on first use: the config
    layer holds the registry, the teachers fill it, and no module imports the other at load."""
    if "asp_jax.curricula" not in sys.modules:
        importlib.import_module("asp_jax.curricula")
    return TEACHER_SCHEMAS.get(name, TeacherSchema())


@dataclass(frozen=True)
class EnvConfig:
    name: str = _f("pointmass", doc="registered env name", choices=ENV_NAMES)
    dim: int = _f(2, doc="pointmass: dimension N", choices=(1, 2))
    reward: str = _f("sparse", doc="sparse: 1 on success else 0; dense: -distance", choices=("sparse", "dense"))
    init: str = _f("home", doc="initial state: home (pointmass: origin; maze: (-1, -1)) or random",
                   choices=("home", "random"))
    goal_sampler: str = _f(
        "spherical", doc="ur3e goal sampler (eq. 4.3) or uniform in volume", choices=("spherical", "uniform")
    )
    success_radius: float = _f(0.05, doc="goal reached within this distance", lo=0.0, lo_open=True)
    hard_region: str = _f(
        "none", choices=("none", "near_base", "box"),
        doc="ur3e: a hard subspace (issue 40): near_base = goals within 0.3 m of the base; box = inside an open "
            "box on the table whose walls end an episode on contact (a fixed evaluation set, 20 % in it; "
            "eval_success_hard/easy)",
    )
    physics: str = _f(
        "fast", choices=("mjx", "fast", "chain"),
        doc="ur3e: fast = 9 of 10 substeps by a chain solver equal to MJX's step to float32 (2-3x faster on CPU); "
            "chain = all 10 by it and no MJX in the program (the same to float32; compiles ~2x faster, but the "
            "env state holds only qpos, qvel, ctrl and positions); mjx = every physics step by MJX",
    )


@dataclass(frozen=True)
class PPOConfig:
    """Alice (PPO). Defaults: Table 6.1."""

    lr: float = _f(1e-3, lo=0.0, lo_open=True)
    clip_eps: float = _f(0.2, lo=0.0, lo_open=True)
    max_grad_norm: float = _f(0.5, lo=0.0, lo_open=True)
    epochs: int = _f(10, lo=1)
    num_minibatches: int = _f(1, lo=1, doc="minibatches per epoch over the iteration's B trajectories")
    gamma: float = _f(0.99, lo=0.0, hi=1.0)
    gae_lambda: float = _f(0.95, lo=0.0, hi=1.0)
    vf_coef: float = _f(0.5, lo=0.0)
    ent_coef: float = _f(0.0, lo=0.0)
    hidden: int = _f(128, lo=1)
    layers: int = _f(2, lo=1, hi=8)
    shared_trunk: bool = _f(False, doc="policy and value heads on shared hidden layers (the thesis's Alice, SB3 "
                                       "1.x's shared MlpPolicy) instead of separate networks")
    max_steps: int = _f(100, lo=1, doc="Alice's time limit (steps)")
    normalize_advantages: bool = _f(True)


@dataclass(frozen=True)
class TD3Config:
    """Bob (TD3 / DDPG). Defaults: Table 6.1."""

    algo: str = _f("td3", choices=("td3", "ddpg"), doc="ddpg = no twin critic, no smoothing, delay 1")
    actor_lr: float = _f(1e-4, lo=0.0, lo_open=True)
    critic_lr: float = _f(1e-3, lo=0.0, lo_open=True)
    expl_noise: float = _f(0.01, lo=0.0, doc="std of Gaussian exploration noise, in units of max action")
    batch_size: int = _f(128, lo=1)
    buffer_size: int = _f(1_000_000, lo=1)
    gamma: float = _f(0.99, lo=0.0, hi=1.0)
    tau: float = _f(0.005, lo=0.0, hi=1.0, lo_open=True)
    policy_delay: int = _f(2, lo=1)
    target_noise: float = _f(0.2, lo=0.0)
    target_noise_clip: float = _f(0.5, lo=0.0)
    uniform_target_noise: bool = _f(False, doc="reproduce the thesis's uniform target-noise bug (§5.3)")
    critic_layernorm: bool = _f(False, doc="a LayerNorm before each hidden ReLU of the critics (FastTD3, CrossQ; "
                                           "issue 42)")
    n_step: int = _f(1, lo=1, hi=50, doc="n-step returns: each of Bob's minibatch rows sums gamma^j r_j over its "
                                         "episode's next n steps (rewards recomputed for a relabelled goal), stops "
                                         "at a termination and bootstraps with gamma^steps (issue 42); 1 = one-step")
    num_atoms: int = _f(0, lo=0, hi=1001, doc="a distributional critic (C51, Bellemare et al. 2017, as FastTD3): "
                                              "each critic's value is a distribution over num_atoms values evenly "
                                              "spaced in [v_min, v_max], trained by cross-entropy to the projected "
                                              "target (issue 42); 0 = the expected-value critic")
    v_min: float = _f(0.0, doc="the distributional critic's lowest value")
    v_max: float = _f(1.0, doc="the distributional critic's highest value: the sparse reward is 1 at the success "
                               "that ends the episode, so returns lie in [0, 1]; widen it for dense rewards or "
                               "her.terminal stored (returns up to 1 / (1 - gamma))")
    obs_norm: bool = _f(False, doc="normalise Bob's observations (with their goals) by a running mean and std kept in "
                                   "his state, merged from each minibatch, clipped to +-5 (HER baselines, FastTD3; "
                                   "issue 42)")
    crossq: bool = _f(False, doc="CrossQ's critic training (Bhatt et al. 2024): batch renormalisation in the critics "
                                 "(on the input and after each hidden ReLU), no target networks (the current critics "
                                 "and actor give the target), one forward pass of the critics on the current and next "
                                 "states together (issue 42); not with num_atoms > 0")
    crossq_momentum: float = _f(0.99, lo=0.0, hi=1.0, lo_open=True, hi_open=True,
                                doc="crossq: the batch renormalisation's running statistics move by 1 - momentum "
                                    "towards each batch's (CrossQ's 0.99)")
    crossq_warmup: int = _f(10_000, lo=0, doc="crossq: critic updates of plain batch norm before the renormalisation "
                                              "starts (SBX: 100,000, most of a 10^5-update run; the fast config's "
                                              "50 updates per episode reach 10,000 at episode 200, long after the "
                                              "running statistics settle, ~100 updates at momentum 0.99)")
    hidden: int = _f(128, lo=1)
    layers: int = _f(2, lo=1, hi=8)
    max_steps: int = _f(100, lo=1, doc="Bob's time limit (steps)")
    train_freq: float = _f(1.0, lo=0.0, doc="gradient updates per train_freq_unit")
    train_freq_unit: str = _f("step", choices=("step", "episode"))
    learning_starts: int = _f(0, lo=0, doc="transitions per seed before updates start")
    max_grad_norm: float = _f(0.0, lo=0.0, doc="global gradient-norm clip (0 = off; Table 5.2 DDPG: 1.0)")
    action_l2: float = _f(0.0, lo=0.0, doc="actor loss + action_l2 x mean(a^2), policy units (HER's action "
                                          "penalty, Andrychowicz et al. 2017; 0 = off, the thesis)")
    per_alpha: float = _f(0.0, lo=0.0, hi=1.0, doc="prioritized replay: P(i) ~ (|TD error| + per_eps)^per_alpha "
                                                   "(Schaul et al. 2016 use 0.6; 0 with per_recent 0 = uniform)")
    per_beta: float = _f(0.4, lo=0.0, hi=1.0, doc="prioritized replay: importance weights (N P(i))^-per_beta")
    per_eps: float = _f(1e-6, lo=0.0, lo_open=True, doc="prioritized replay: added to |TD error|")
    per_recent: float = _f(0.0, lo=0.0, hi=1.0, doc="share of each minibatch drawn uniformly from the "
                                                    "per_recent_window newest transitions (the thesis's recency bias)")
    per_recent_window: int = _f(10_000, lo=1, doc="prioritized replay: transitions counted as recent")
    bc_coef: float = _f(0.0, lo=0.0, doc="imitation loss weight on the demonstration rows (curriculum.asp.demo_buffer; "
                                         "Nair et al. 2018); 0 = the demos train the critic only")
    q_filter: bool = _f(True, doc="imitation loss only where Q(s, a_demo) > Q(s, mu(s)) (Nair et al.'s Q-filter)")

    @property
    def prioritized(self) -> bool:
        return self.per_alpha > 0 or self.per_recent > 0


@dataclass(frozen=True)
class HERConfig:
    """``curriculum.her``: HER relabelling of Bob's minibatches (§7.3.3, Table 7.2; ``asp_jax.hindsight``), read
    by a teacher that relabels (``her``) or under ``curriculum.hindsight``."""

    strategy: str = _f("future", choices=("future", "final", "episode"))
    k: int = _f(4, lo=0, doc="relabelled goals per transition")
    terminal: str = _f("success", choices=("success", "stored"),
                       doc="a relabelled transition is terminal where it reaches its new goal (success), or keeps "
                           "its stored termination as SB3's HerReplayBuffer (stored)")


@dataclass(frozen=True)
class CurriculumConfig:
    """Who chooses Bob's goals: the teacher ``name``, and its own options in the section of that name
    (``curriculum: {name: asp, asp: {...}}``; the class ``options`` of its teacher, ``register_teacher``)."""

    name: str = _f("random", choices=CURRICULA)
    hindsight: bool = _f(False, doc="HER relabelling (curriculum.her) of Bob's minibatches under a teacher that does "
                                    "not relabel (not in the thesis); 'her' always relabels")
    her: HERConfig = field(default_factory=HERConfig)
    options: Any = field(default=None, metadata={"doc": "the teacher's own section, YAML key: its name"})

    @property
    def relabels(self) -> bool:
        """Bob's minibatches are HER-relabelled (``curriculum.her`` applies)."""
        return self.hindsight or teacher_schema(self.name).relabels

    def __getattr__(self, key: str) -> Any:
        """``cfg.curriculum.asp`` is the options of teacher ``asp`` where it is the chosen one, as in YAML."""
        if not key.startswith("_") and key not in ("name", "options"):
            if key == self.name and self.options is not None:
                return self.options
            if key in TEACHER_SCHEMAS:
                raise AttributeError(f"curriculum {self.name!r} holds no options of teacher {key!r}")
        raise AttributeError(key)


@dataclass(frozen=True)
class TrainConfig:
    episodes: int = _f(1000, lo=1, doc="episodes per seed")
    num_envs: int = _f(20, lo=1, doc="B: parallel episode slots per seed")
    seeds: int = _f(1, lo=1)
    seed: int = _f(0, lo=0, doc="base seed; seed i of a sweep uses seed + i")
    seed_ids: tuple[int, ...] = _f(
        (), lo=0, doc="train only these seed indices of the config's train.seeds (values seed + i), e.g. [3, 4] "
                      "to split a 5-seed run over sittings; each equals the same seed trained with the others; "
                      "[] = all")
    eval_every: int = _f(100, lo=1, doc="episodes per seed between evaluations")
    eval_goals: int = _f(20, lo=1)
    checkpoint_every: int = _f(1, lo=0, doc="evaluations between checkpoints (0 = only at the end)")
    updates_ratio: float = _f(1.0, lo=0.0, doc="scales Bob's updates per iteration (thesis rate x B x ratio)")
    goal_grid_cells: int = _f(5, lo=1, hi=20, doc="cells per axis of the grid of the goal-diversity metrics "
                                                  "(goal_coverage, goal_entropy; asp_jax.diversity)")
    cpu_fusion_emitters: str = _f(
        "auto", choices=("auto", "enabled", "disabled"),
        doc="XLA CPU fusion emitters for the training program; auto = disabled for the UR3e (its rollouts ~23x "
            "slower with them, either physics; bench/README.md, 'Compile time, part by part') and at XLA_FLAGS' "
            "--xla_backend_optimization_level=0 (compiles ~1.6x faster without them), else enabled (Bob's "
            "updates ~1.4x faster)",
    )


@dataclass(frozen=True)
class Config:
    env: EnvConfig = field(default_factory=EnvConfig)
    ppo: PPOConfig = field(default_factory=PPOConfig)
    td3: TD3Config = field(default_factory=TD3Config)
    curriculum: CurriculumConfig = field(default_factory=CurriculumConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    name: str = _f("experiment", doc="experiment name, used for output folders: no / or \\, not starting with a dot")

    def replace(self, **overrides: Any) -> Config:
        """``cfg.replace(**{"td3.actor_lr": 3e-4})``: a validated copy with dotted overrides."""
        return from_dict(apply_overrides(to_dict(self), overrides), source="<replace>")


# ---------------------------------------------------------------------------------------------------
# Conversion and validation


def to_dict(cfg: Any) -> dict:
    """Plain YAML/JSON values: tuple fields (``train.seed_ids``) become lists; ``curriculum`` holds ``her`` only
    where it applies and the teacher's options under the teacher's name."""
    plain = lambda x: dataclasses.asdict(x, dict_factory=lambda kv: {k: list(v) if isinstance(v, tuple) else v
                                                                      for k, v in kv})
    if isinstance(cfg, CurriculumConfig):
        out = {"name": cfg.name, "hindsight": cfg.hindsight}
        if cfg.relabels:
            out["her"] = plain(cfg.her)
        if cfg.options is not None:
            out[cfg.name] = plain(cfg.options)
        return out
    out = plain(cfg)
    if isinstance(cfg, Config):
        out["curriculum"] = to_dict(cfg.curriculum)
    return out


def _hints(cls) -> dict:
    return typing.get_type_hints(cls)


def allowed(f: dataclasses.Field) -> str:
    m = f.metadata
    if m.get("choices") is not None:
        return "one of " + ", ".join(repr(c) for c in m["choices"])
    parts = []
    if m.get("lo") is not None:
        parts.append(f"{'>' if m['lo_open'] else '>='} {m['lo']}")
    if m.get("hi") is not None:
        parts.append(f"{'<' if m['hi_open'] else '<='} {m['hi']}")
    return " and ".join(parts) if parts else "any value"


def _coerce(value: Any, typ: Any, where: str) -> Any:
    """Checks ``value`` against a scalar field type; ints are accepted for floats, nothing else converts."""
    if typ is bool:
        if isinstance(value, bool):
            return value
        raise ConfigError(f"{where} = {value!r}: expected true or false")
    if typ is int:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer() and abs(value) < 2**53:
                return int(value)  # YAML "1e6" is a float; accept integral floats for sizes
            raise ConfigError(f"{where} = {value!r}: expected an integer")
        return value
    if typ is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where} = {value!r}: expected a number")
        value = float(value)
        if not math.isfinite(value):
            raise ConfigError(f"{where} = {value!r}: expected a finite number")
        return value
    if typ is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where} = {value!r}: expected a string")
        return value
    if typing.get_origin(typ) is tuple:  # tuple[int, ...]: a YAML list of integers
        if isinstance(value, int) and not isinstance(value, bool):
            value = [value]
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{where} = {value!r}: expected a list of integers, e.g. [0, 2]")
        return tuple(_coerce(v, int, where) for v in value)
    raise TypeError(f"unsupported config field type {typ}")  # pragma: no cover - schema bug


def _check_range(value: Any, f: dataclasses.Field, where: str) -> None:
    if isinstance(value, tuple):
        for v in value:
            _check_range(v, f, where)
        return
    m = f.metadata
    ok = True
    if m.get("choices") is not None:
        ok = value in m["choices"]
    else:
        lo, hi = m.get("lo"), m.get("hi")
        if lo is not None:
            ok &= value > lo if m["lo_open"] else value >= lo
        if hi is not None:
            ok &= value < hi if m["hi_open"] else value <= hi
    if not ok:
        raise ConfigError(f"{where} = {value!r}: must be {allowed(f)}")


def _build(cls, data: Any, prefix: str, source: str):
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: {prefix.rstrip('.') or 'config'} must be a mapping, got {data!r}")
    hints = _hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        key = f"{prefix}{unknown[0]}"
        raise ConfigError(
            f"{source}: unknown field {key!r}; allowed in {prefix.rstrip('.') or 'top level'}: "
            + ", ".join(fields)
        )
    kwargs = {}
    for name, value in data.items():
        f, typ, where = fields[name], hints[name], f"{source}: {prefix}{name}"
        if typ is CurriculumConfig:
            kwargs[name] = _build_curriculum(value, f"{prefix}{name}.", source)
        elif dataclasses.is_dataclass(typ):
            kwargs[name] = _build(typ, value, f"{prefix}{name}.", source)
        else:
            value = _coerce(value, typ, where)
            _check_range(value, f, where)
            kwargs[name] = value
    return cls(**kwargs)


def moved_to(key: str) -> tuple[str, str] | None:
    """(section, field) of a flat curriculum key from before teachers had sections (issue 38), else None."""
    if key in HER_MOVED:
        return "her", HER_MOVED[key]
    return next(((t, s.moved[key]) for t, s in TEACHER_SCHEMAS.items() if key in s.moved), None)


def _build_curriculum(data: Any, prefix: str, source: str) -> CurriculumConfig:
    """``curriculum``: the teacher's name, ``hindsight``, ``her`` where Bob's minibatches are relabelled, and
    the section named after the teacher with its own options; any other key is refused in one line."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: curriculum must be a mapping, got {data!r}")
    fields = {f.name: f for f in dataclasses.fields(CurriculumConfig)}
    name = _coerce(data.get("name", fields["name"].default), str, f"{source}: {prefix}name")
    schema = teacher_schema(name)  # (first: it registers the built-in teachers' names)
    _check_range(name, fields["name"], f"{source}: {prefix}name")
    hindsight = _coerce(data.get("hindsight", fields["hindsight"].default), bool, f"{source}: {prefix}hindsight")
    relabels = hindsight or schema.relabels
    for key in data:
        if key in ("name", "hindsight") or (key == "her" and relabels) or (key == name and schema.options):
            continue
        if key == "her":
            raise ConfigError(f"{source}: {prefix}her: HER relabelling options, but teacher {name!r} does not "
                              f"relabel and {prefix}hindsight is false; remove the section or set hindsight: true")
        moved = moved_to(key)
        if moved and (moved[0] == name or (moved[0] == "her" and relabels)):
            raise ConfigError(f"{source}: {prefix}{key} is now {prefix}{moved[0]}.{moved[1]} (each teacher's options "
                              f"have their own section); 'asp-jax config --migrate FILE' rewrites a config file")
        if moved:
            whose = "HER relabelling" if moved[0] == "her" else f"teacher {moved[0]!r}"
            raise ConfigError(f"{source}: {prefix}{key}: an option of {whose} (now {prefix}{moved[0]}.{moved[1]}), "
                              f"which teacher {name!r} ignores; remove it")
        if TEACHER_SCHEMAS.get(key, TeacherSchema()).options is not None:
            raise ConfigError(f"{source}: {prefix}{key}: options of teacher {key!r}, but {prefix}name is {name!r}, "
                              f"which ignores them; remove the section or set name: {key}")
        allowed = ["name", "hindsight"] + ["her"] * relabels + [name] * (schema.options is not None)
        raise ConfigError(f"{source}: unknown field {prefix + key!r}; allowed in curriculum with teacher {name!r}: "
                          + ", ".join(allowed))
    her = _build(HERConfig, data.get("her") or {}, f"{prefix}her.", source)
    options = _build(schema.options, data.get(name) or {}, f"{prefix}{name}.", source) if schema.options else None
    return CurriculumConfig(name=name, hindsight=hindsight, her=her, options=options)


def migrate(data: dict) -> tuple[dict, list[str]]:
    """A config mapping written before teachers had sections (issue 38: flat ``curriculum`` keys) in today's
    layout, and one line per key moved or dropped. A key of a teacher other than the chosen one (or of HER
    relabelling where nothing relabels) was ignored by the run, so it is dropped; its note says so unless it
    held its default (resolved configs hold every key). A mapping in today's layout comes back unchanged."""
    if not isinstance(data, dict):
        return data, []
    dropped = []
    for (sec, key), new in BENCH_ONLY.items():
        if isinstance(data.get(sec), dict) and key in data[sec] and not isinstance(data.get("single_task"), dict):
            data = {**data, sec: {k: v for k, v in data[sec].items() if k != key}}
            dropped.append(f"{sec}.{key} dropped: only single-task runs read it (now {new}, bench/single_task.py)")
    cur = data.get("curriculum")
    if not isinstance(cur, dict) or cur.get("name") == "none":
        return data, dropped
    name = cur.get("name", "random")
    schema = teacher_schema(name) if isinstance(name, str) else TeacherSchema()
    relabels = cur.get("hindsight") is True or schema.relabels
    new, notes = {}, []
    for key, value in cur.items():
        moved = moved_to(key)
        if moved is None:
            new[key] = {**new.get(key, {}), **value} if isinstance(value, dict) else value
            continue
        section, fld = moved
        if section == name or (section == "her" and relabels):
            new[section] = {**new.get(section, {}), fld: value}
            notes.append(f"curriculum.{key} -> curriculum.{section}.{fld}")
            continue
        cls = HERConfig if section == "her" else TEACHER_SCHEMAS[section].options
        default = next(f.default for f in dataclasses.fields(cls) if f.name == fld)
        if value != default:
            notes.append(f"curriculum.{key} = {value!r} dropped: teacher {name!r} ignores it (and the run did)")
    return {**data, "curriculum": new}, dropped + notes


def _cross_checks(cfg: Config, source: str) -> None:
    """Constraints between fields."""
    e, c = cfg.env, cfg.curriculum
    if c.hindsight and c.her.k < 1:
        raise ConfigError(f"{source}: curriculum.hindsight = true needs curriculum.her.k >= 1 (got {c.her.k})")
    if e.name in ("pointmass", "maze") and e.reward != "sparse":
        raise ConfigError(f"{source}: env.reward = {e.reward!r}: the {e.name} has only the 'sparse' reward")
    if cfg.td3.num_atoms == 1:
        raise ConfigError(f"{source}: td3.num_atoms = 1: must be 0 (the expected-value critic) or >= 2 (C51)")
    if cfg.td3.num_atoms and not cfg.td3.v_min < cfg.td3.v_max:
        raise ConfigError(f"{source}: td3.v_min = {cfg.td3.v_min} must be below td3.v_max = {cfg.td3.v_max}")
    if cfg.td3.crossq and cfg.td3.num_atoms:
        raise ConfigError(f"{source}: td3.crossq = true has no C51 target: td3.num_atoms must be 0 (got "
                          f"{cfg.td3.num_atoms})")
    check = teacher_schema(c.name).check
    if check is not None:  # the teacher's own cross-checks (its options against the rest)
        check(cfg, source)
    if not cfg.name or cfg.name.startswith(".") or any(c in cfg.name for c in "/\\") or not cfg.name.isprintable():
        raise ConfigError(f"{source}: name = {cfg.name!r}: must be a plain name (no / or \\, not starting with "
                          "a dot): it names the run's folder under runs/")
    ids = cfg.train.seed_ids
    if ids and (len(set(ids)) != len(ids) or max(ids) >= cfg.train.seeds):
        raise ConfigError(
            f"{source}: train.seed_ids = {list(ids)}: must be distinct seed indices below train.seeds "
            f"({cfg.train.seeds})"
        )
    if cfg.train.eval_every % cfg.train.num_envs:
        raise ConfigError(
            f"{source}: train.eval_every = {cfg.train.eval_every}: must be a multiple of train.num_envs "
            f"({cfg.train.num_envs}), one iteration runs num_envs episodes per seed"
        )
    if cfg.train.episodes % cfg.train.eval_every:
        raise ConfigError(
            f"{source}: train.episodes = {cfg.train.episodes}: must be a multiple of train.eval_every "
            f"({cfg.train.eval_every}), training runs in chunks of one evaluation period"
        )


SINGLE_TASK = ("single-task learner validation (Pendulum) lives in bench/ (python bench/validate_learners.py, "
               "bench/single_task.py), not in asp-jax, which trains goal curricula")
# keys of single-task runs before they left the core config (issue 38); a resolved config held the first two
BENCH_ONLY = {("train", "agent"): "single_task.agent", ("ppo", "rollout_steps"): "single_task.rollout_steps"}


def _refuse_single_task(data: dict, source: str) -> None:
    cur, env = data.get("curriculum"), data.get("env")
    if "single_task" in data or (isinstance(cur, dict) and cur.get("name") == "none") or (
            isinstance(env, dict) and env.get("name") == "pendulum" and "pendulum" not in ENV_NAMES):
        raise ConfigError(f"{source}: {SINGLE_TASK}")
    for (sec, key), new in BENCH_ONLY.items():
        if isinstance(data.get(sec), dict) and key in data[sec]:
            raise ConfigError(f"{source}: {sec}.{key} is now {new} of bench/single_task.py ({SINGLE_TASK}); "
                              "remove it ('asp-jax config --migrate FILE')")


def build(cls, data: Any, prefix: str, source: str):
    """A validated ``cls`` (a dataclass of ``option`` fields) from a mapping: a section of a config that
    another module owns (a teacher's, ``bench/single_task.py``'s)."""
    return _build(cls, data, prefix, source)


def from_dict(data: dict | None, source: str = "<dict>") -> Config:
    _refuse_single_task(data or {}, source)
    cfg = _build(Config, data or {}, "", source)
    _cross_checks(cfg, source)
    return cfg


def parse_value(text: str) -> Any:
    """A ``--set`` value is parsed as YAML: ``3e-4`` is a float, ``true`` a bool, ``asp`` a string."""
    try:
        return yaml_load(text)
    except yaml.YAMLError:
        return text


def apply_overrides(data: dict, overrides: dict[str, Any] | list[str], source: str = "--set") -> dict:
    """Applies dotted overrides (``{"a.b": v}`` or ``["a.b=v", ...]``) to a nested dict copy."""
    if isinstance(overrides, list):
        pairs = {}
        for item in overrides:
            if "=" not in item:
                raise ConfigError(f"{source} {item!r}: expected KEY=VALUE, e.g. td3.actor_lr=3e-4")
            k, v = item.split("=", 1)
            pairs[k.strip()] = parse_value(v)
        overrides = pairs
    out = _deepcopy(data)
    for key, value in overrides.items():
        node, parts = out, key.split(".")
        for p in parts[:-1]:
            nxt = node.get(p)
            if nxt is None:
                nxt = node[p] = {}
            if not isinstance(nxt, dict):
                raise ConfigError(f"{source} {key}: {p!r} is not a section")
            node = nxt
        node[parts[-1]] = value
    return out


def _deepcopy(d: Any) -> Any:
    return {k: _deepcopy(v) for k, v in d.items()} if isinstance(d, dict) else d


def load(path: str | Path, overrides: list[str] | dict | None = None, *, old_layout: bool = False) -> Config:
    """Loads and validates a YAML config; raises :class:`ConfigError` with a one-line message.
    ``old_layout``: a file written before teachers had sections is migrated in memory (run directories)."""
    data = read(path)
    if old_layout:
        data = migrate(data)[0]
    if overrides:
        data = apply_overrides(data, overrides)
    data.setdefault("name", Path(path).stem)
    return from_dict(data, source=str(path))


def read(path: str | Path) -> dict:
    """A YAML config file as a mapping, unvalidated; one line if it cannot be read or parsed."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise ConfigError(f"{path}: cannot read config file: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"{path}: not a text file (byte {e.start} is not UTF-8)") from None
    try:
        data = yaml_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        at = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        raise ConfigError(f"{path}: not valid YAML{at}: {getattr(e, 'problem', e)}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of sections at the top level")
    return data


def dump(cfg: Config) -> str:
    return yaml.safe_dump(to_dict(cfg), sort_keys=False)


__all__ = [
    "Config", "ConfigError", "CurriculumConfig", "EnvConfig", "HERConfig", "PPOConfig", "TD3Config", "TeacherSchema",
    "TrainConfig", "allowed", "apply_overrides", "dump", "from_dict", "load", "migrate", "moved_to", "option", "read",
    "register_teacher", "teacher_schema", "to_dict", "build",
]
