"""Typed, validated experiment configs.

A config is a tree of frozen dataclasses loaded from ``configs/*.yaml``; ``--set a.b=value`` overrides
are applied before validation. Every field declares its type and allowed values in its metadata, so an
unknown key, a wrong type or a value out of range fails on load with one line naming the file, the
field, the value and what is allowed (:class:`ConfigError`).

Sections (thesis names in brackets):
- ``env``: which environment and its task options (§4.1).
- ``ppo``: Alice's learner [Tables 5.1, 6.1, 7.1]. Also the learner of single-task PPO runs.
- ``td3``: Bob's learner [Tables 5.3, 6.1, 7.1, 7.2]. Also the learner of single-task TD3/DDPG runs.
- ``curriculum``: how Bob's goals are chosen: ``random``, ``asp`` (Algorithms 1-3), ``her`` (§7.3.3),
  ``vds`` (value disagreement), ``mega`` (minimum density; both not in the thesis), or ``none`` for
  single-task envs such as Pendulum.
- ``train``: sizes of the compiled program, evaluation and checkpoint cadence.

Static vs traced: integer sizes (hidden sizes, batch sizes, horizons, buffer capacity) fix array shapes
and are static; float coefficients (learning rates, noise scales, loss coefficients) are passed to the
learners as traced arrays so one program can ``vmap`` over them.
"""

from __future__ import annotations

import dataclasses
import math
import re
import typing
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


ENV_NAMES = ["pointmass", "ur3e", "pendulum"]  # asp_jax.envs.register adds a new env's name
CURRICULA = ["none", "random", "asp", "her", "vds", "mega"]  # curricula.register adds a new teacher's name


@dataclass(frozen=True)
class EnvConfig:
    name: str = _f("pointmass", doc="registered env name", choices=ENV_NAMES)
    dim: int = _f(2, doc="pointmass: dimension N", choices=(1, 2))
    reward: str = _f("sparse", doc="sparse: 1 on success else 0; dense: -distance", choices=("sparse", "dense"))
    init: str = _f("home", doc="initial state: home (pointmass: origin) or random", choices=("home", "random"))
    goal_sampler: str = _f(
        "spherical", doc="ur3e goal sampler (eq. 4.3) or uniform in volume", choices=("spherical", "uniform")
    )
    success_radius: float = _f(0.05, doc="goal reached within this distance", lo=0.0, lo_open=True)
    physics: str = _f(
        "fast", choices=("mjx", "fast"),
        doc="ur3e: fast = 9 of 10 substeps by a chain solver equal to MJX's step to float32 (2-3x faster on CPU); "
            "mjx = every physics step by MJX",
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
    # Single-task PPO (Pendulum, Table 5.1): rollout length per env between updates.
    rollout_steps: int = _f(2048, lo=1)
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
    bc_coef: float = _f(0.0, lo=0.0, doc="imitation loss weight on the demonstration rows (curriculum.demo_buffer; "
                                         "Nair et al. 2018); 0 = the demos train the critic only")
    q_filter: bool = _f(True, doc="imitation loss only where Q(s, a_demo) > Q(s, mu(s)) (Nair et al.'s Q-filter)")

    @property
    def prioritized(self) -> bool:
        return self.per_alpha > 0 or self.per_recent > 0


@dataclass(frozen=True)
class CurriculumConfig:
    name: str = _f("random", choices=CURRICULA)
    alice_reward: str = _f("time", choices=("time", "time_bounded", "sparse"), doc="Alice's reward (§6.2)")
    stop_threshold: float = _f(0.2, lo=0.0, doc="STOP when ||a||_2 / action_dim < threshold (time rewards)")
    stop: str = _f("norm", choices=("norm", "head"), doc="Alice's STOP: a small action norm (eq. 6.5), or a "
                                                      "separate output of her policy (head; thesis §8)")
    stop_head_at: float = _f(2.0, doc="stop: head: STOP where Alice's STOP output exceeds this (her policy starts "
                                      "at mean 0, std 1: 2.3 % per step)")
    dynamic_window: bool = _f(False, doc="eq. 6.2: Alice's limit +1 after Bob succeeds, -1 after he fails")
    behaviour_cloning: bool = _f(False, doc="relabel Alice's trajectory with g into Bob's buffer if Bob failed")
    demo_buffer: bool = _f(False, doc="asp: Alice's relabelled trajectories (as behaviour_cloning) go to a "
                                      "separate demonstration buffer of Bob instead (thesis §7.4; Nair et al. 2018)")
    demo_buffer_size: int = _f(100_000, lo=1, doc="demo_buffer: capacity in transitions per seed")
    demo_batch: int = _f(8, lo=1, doc="demo_buffer: rows of each of Bob's minibatches from it (of td3.batch_size)")
    random_init: bool = _f(False, doc="ASP episodes start from random initial states")
    random_goal_every: int = _f(0, lo=0, doc="every k-th episode Bob gets a random goal (0 = never)")
    num_alices: int = _f(1, lo=1, doc="several Alices (see alices)")
    alices: str = _f("turns", choices=("turns", "svpg"),
                     doc="several Alices take turns, one playing all slots of an iteration (§6.5), or all play "
                         "(num_envs / num_alices slots each) and update together by Stein variational policy "
                         "gradient, kept apart by its kernel (svpg; the thesis's §7.4 proposal, Liu et al. 2017)")
    svpg_temperature: float = _f(1.0, lo=0.0, lo_open=True,
                                 doc="svpg: alpha, the PPO gradients are divided by it (larger: more repulsion)")
    vds_candidates: int = _f(64, lo=1, doc="vds: target-space goals scored per slot by Bob's critic disagreement")
    mega_candidates: int = _f(64, lo=1, doc="mega: achieved goals from Bob's replay scored per slot by density")
    mega_kde_samples: int = _f(256, lo=1, doc="mega: achieved goals of the density estimate per slot")
    mega_bandwidth: float = _f(0.1, lo=0.0, lo_open=True, doc="mega: Gaussian kernel width, in goal units")
    mega_target_only: bool = _f(False, doc="mega: only candidates in the target goal space's cells (train.goal_grid_"
                                           "cells) are proposed, else the slot's random goal (not in MEGA)")
    her_strategy: str = _f("future", choices=("future", "final", "episode"))
    her_k: int = _f(4, lo=0, doc="relabelled goals per transition")
    hindsight: bool = _f(False, doc="HER relabelling (her_k, her_strategy) of Bob's minibatches under asp/random too"
                                    " (not in the thesis); 'her' always relabels")
    her_terminal: str = _f("success", choices=("success", "stored"),
                           doc="HER: a relabelled transition is terminal where it reaches its new goal (success), "
                               "or keeps its stored termination as SB3's HerReplayBuffer (stored)")
    # The thesis-faithful choices of the vectorised loop (issue 18); the first value of each is the
    # "vectorised" variant the published asp_jax results ran with.
    alice_updates: str = _f("iteration", choices=("iteration", "episode"),
                            doc="Alice's PPO updates: one per iteration on its B episodes (vectorised), or one per "
                                "episode, B in slot order (the thesis: one per episode)")
    window_per: str = _f("slot", choices=("slot", "seed"),
                         doc="dynamic windowing: one window per slot moved by that slot's episodes (vectorised), "
                             "or one per seed moved by every episode's outcome in slot order (eq. 6.2 per episode)")
    stop_step: str = _f("recorded", choices=("recorded", "dropped"),
                        doc="Alice's STOP decision: a step of her trajectory carrying her reward (recorded), or "
                            "not recorded, her reward on her last move (dropped; Algorithm 2)")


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
    agent: str = _f("td3", choices=("td3", "ppo"), doc="single-task runs (curriculum none): which learner")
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
    """Plain YAML/JSON values: tuple fields (``train.seed_ids``) become lists."""
    return dataclasses.asdict(cfg, dict_factory=lambda kv: {k: list(v) if isinstance(v, tuple) else v for k, v in kv})


def _hints(cls) -> dict:
    return typing.get_type_hints(cls)


def _allowed(f: dataclasses.Field) -> str:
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
        raise ConfigError(f"{where} = {value!r}: must be {_allowed(f)}")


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
        if dataclasses.is_dataclass(typ):
            kwargs[name] = _build(typ, value, f"{prefix}{name}.", source)
        else:
            value = _coerce(value, typ, where)
            _check_range(value, f, where)
            kwargs[name] = value
    return cls(**kwargs)


def _cross_checks(cfg: Config, source: str) -> None:
    """Constraints between fields."""
    e, c = cfg.env, cfg.curriculum
    if e.name == "pendulum" and c.name != "none":
        raise ConfigError(f"{source}: curriculum.name = {c.name!r}: pendulum is not goal-conditioned; use 'none'")
    if e.name != "pendulum" and c.name == "none":
        raise ConfigError(
            f"{source}: curriculum.name = 'none': env {e.name!r} is goal-conditioned; use random, asp or her"
        )
    if c.hindsight and (c.name == "none" or c.her_k < 1):
        raise ConfigError(
            f"{source}: curriculum.hindsight = true needs a goal-conditioned curriculum and curriculum.her_k >= 1"
            f" (got name {c.name!r}, her_k {c.her_k})"
        )
    if c.name == "vds" and cfg.td3.algo != "td3":
        raise ConfigError(f"{source}: curriculum.name = 'vds' scores goals by the disagreement of TD3's twin "
                          f"critics; td3.algo = {cfg.td3.algo!r} has one critic")
    if c.demo_buffer and (c.name != "asp" or c.behaviour_cloning or c.demo_batch >= cfg.td3.batch_size):
        raise ConfigError(
            f"{source}: curriculum.demo_buffer = true needs curriculum.name 'asp' (got {c.name!r}), "
            f"behaviour_cloning false (got {c.behaviour_cloning}) and demo_batch < td3.batch_size "
            f"(got {c.demo_batch} >= {cfg.td3.batch_size})"
        )
    if c.alices == "svpg" and (c.name != "asp" or c.num_alices < 2 or cfg.train.num_envs % c.num_alices
                               or c.alice_updates != "iteration"
                               or (cfg.train.num_envs // c.num_alices * cfg.ppo.max_steps) % cfg.ppo.num_minibatches):
        raise ConfigError(
            f"{source}: curriculum.alices = 'svpg' needs curriculum.name 'asp' (got {c.name!r}), num_alices >= 2 "
            f"dividing train.num_envs (got {c.num_alices} and {cfg.train.num_envs}), alice_updates 'iteration' "
            f"(got {c.alice_updates!r}) and ppo.num_minibatches ({cfg.ppo.num_minibatches}) dividing each Alice's "
            f"padded steps (num_envs / num_alices x ppo.max_steps)"
        )
    if cfg.td3.bc_coef > 0 and not c.demo_buffer:
        raise ConfigError(f"{source}: td3.bc_coef = {cfg.td3.bc_coef}: the imitation loss needs "
                          f"curriculum.demo_buffer = true")
    if e.name == "pointmass" and e.reward != "sparse":
        raise ConfigError(f"{source}: env.reward = {e.reward!r}: the point mass has only the 'sparse' reward")
    steps = cfg.train.num_envs * cfg.ppo.max_steps
    if c.name == "asp" and c.alice_updates == "episode" and cfg.ppo.max_steps % cfg.ppo.num_minibatches:
        raise ConfigError(
            f"{source}: ppo.num_minibatches = {cfg.ppo.num_minibatches}: must divide ppo.max_steps "
            f"({cfg.ppo.max_steps}), the padded steps of one episode's update (curriculum.alice_updates: episode)"
        )
    if c.name == "asp" and steps % cfg.ppo.num_minibatches:
        raise ConfigError(
            f"{source}: ppo.num_minibatches = {cfg.ppo.num_minibatches}: must divide train.num_envs x "
            f"ppo.max_steps ({steps}), the padded steps of Alice's update"
        )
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


def from_dict(data: dict | None, source: str = "<dict>") -> Config:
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


def load(path: str | Path, overrides: list[str] | dict | None = None) -> Config:
    """Loads and validates a YAML config; raises :class:`ConfigError` with a one-line message."""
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
    if overrides:
        data = apply_overrides(data, overrides)
    data.setdefault("name", path.stem)
    return from_dict(data, source=str(path))


def dump(cfg: Config) -> str:
    return yaml.safe_dump(to_dict(cfg), sort_keys=False)


def field_docs(cls=Config, prefix: str = "") -> list[tuple[str, Any, str, str]]:
    """(dotted name, default, allowed, doc) for every field: used by ``asp-jax config --help``."""
    rows = []
    hints = _hints(cls)
    for f in dataclasses.fields(cls):
        typ = hints[f.name]
        if dataclasses.is_dataclass(typ):
            rows += field_docs(typ, prefix + f.name + ".")
        else:
            rows.append((prefix + f.name, f.default, _allowed(f), f.metadata.get("doc", "")))
    return rows


__all__ = [
    "Config", "ConfigError", "CurriculumConfig", "EnvConfig", "PPOConfig", "TD3Config", "TrainConfig",
    "apply_overrides", "dump", "from_dict", "load", "to_dict", "field_docs",
]
