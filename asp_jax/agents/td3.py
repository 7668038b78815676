"""TD3 / DDPG (Bob's learner): thesis §5.2, Algorithm 5 (Appendix A), Tables 5.2, 5.3, 6.1.

API (pure functions; ``spec`` is static, everything in ``TD3State`` is traced):
- ``spec = from_config(cfg.td3, obs_dim, action_dim)`` -> ``TD3Spec`` (frozen, hashable: sizes, delay,
  which variant) with the config's traced defaults in ``spec.defaults`` (a ``TD3Hyper``).
- ``state = init(spec, key, hyper=None)``: ``hyper`` is a ``TD3Hyper`` (or a dict of overrides) of
  learning rates, gamma, tau, noise scales, clip norm; stored as float32 arrays in ``state.hyper`` so
  ``jax.vmap(init, in_axes=(None, 0, 0))`` builds one learner per seed and per hyperparameter.
- ``act(spec, state, obs, key=None)``: tanh policy in [-1, 1] (the env scales to its units); with a
  key, adds N(0, expl_noise) (units of max action) and clips to [-1, 1].
- ``update(spec, state, batch, key) -> (state, metrics)``: one gradient step on a given ``Transition``
  batch ``[batch_size, ...]`` (curricula such as HER build their own batches).
- ``update_many(spec, state, buffer_state, key, num_updates)``: ``lax.scan`` of ``num_updates``
  updates, each on ``spec.batch_size`` transitions sampled uniformly from a ``replay`` buffer whose
  rows hold the ``Transition`` fields (a ``Transition`` or a dict with at least those keys).

A ``Transition`` has ``obs, action, reward, next_obs, terminal``; ``terminal`` is a true end (no
bootstrap). Time-limit truncation is *not* terminal: store ``terminal=False`` and the target bootstraps
through ``next_obs``. Target: y = r + gamma (1 - terminal) min_i Q_targ_i(s', a'), with
a' = clip(mu_targ(s') + clip(eps, -c, c), -1, 1), eps ~ N(0, target_noise) (``uniform_target_noise``:
eps ~ U[0, target_noise], the thesis's bug, §5.3.3). The critic loss is the sum of the critics' MSEs;
every ``policy_delay``-th critic update (counted from 1, as SB3) also updates the actor on
-Q_1(s, mu(s)) (+ ``action_l2`` mean(mu(s)^2), HER's action penalty, Andrychowicz et al. 2017, App. A:
it keeps the tanh policy off its bounds; 0 = off, the thesis) and Polyak-averages all targets with
``tau``. ``algo: ddpg``: one critic, no target smoothing, delay 1 (Table 5.2). Adam (PyTorch defaults,
eps 1e-8); optional global grad-norm clipping (``max_grad_norm``, 0 = off; Table 5.2's DDPG uses 1.0).

Two optional per-row fields of a ``Transition`` (None = off): ``weight``, importance weights of prioritized
replay that scale each row's squared TD error (Schaul et al. 2016), the update then reports each row's
``td_abs`` = max_i |Q_i(s, a) - y| (the larger twin error, as LAP, Fujimoto et al. 2020) for its new
priority; and ``demo``, rows from a demonstration buffer, which add an imitation loss to the actor's
(Nair et al. 2018; the thesis's proposal of §7.4): ``spec.bc_coef x sum_demo f_i ||mu(s_i) - a_i||^2 / n_demo``,
with the Q-filter f_i = [Q_1(s_i, a_i) > Q_1(s_i, mu(s_i))] (``spec.q_filter``; else f_i = 1).

Options of issue 42 (off by default; off, the update is the one above):
- ``n_step``: rows carry ``n_rewards``/``n_alive`` (``hindsight.with_n_step``); ``td_target`` sums them.
- ``num_atoms`` > 0, a distributional critic (C51, Bellemare et al. 2017, as FastTD3): each critic gives
  logits over atoms z evenly spaced in [v_min, v_max]; the target distribution is the critic's (of the
  target pair, at a') with the lower expected value, shifted to r + gamma' z and projected back onto z
  (``project``: m_i = sum_j p_j max(0, 1 - |b_j - i|), b_j = (clip(Tz_j) - v_min) / dz); the loss is each
  critic's cross-entropy to it. Q = sum_i softmax_i z_i wherever a value is needed (actor, VDS, TD errors).
- ``obs_norm``: ``state.obs_stats`` (``ObsStats``) holds a running mean and variance of the observations,
  merged from each critic minibatch (Chan et al.'s parallel formula); every network sees
  clip((o - mean) / max(std, 0.01), -5, 5) (HER baselines' normaliser: eps 0.01, clip 5).
- ``crossq``, CrossQ's critic training (Bhatt et al. 2024, as SBX): each critic has a ``BatchRenorm`` on its
  input and after each hidden ReLU (``networks.BatchRenorm``: momentum ``crossq_momentum``, plain batch norm
  for the first ``crossq_warmup`` critic updates), its running statistics in ``state.critic_stats`` (not in
  ``critic_params``: Adam never sees them); no target networks: y = R + g min_i Q_i(s', a') with the current
  critics and a' the current actor's smoothed action (``target_action``), under stop_gradient; the joint
  forward pass: one training-mode apply of the critics on (s, a) and (s', a') concatenated along the batch,
  so the batch statistics are those of both (and the new running statistics come from it). Every other Q
  (the actor's, VDS's, the Q-filter's) is the critics in evaluation mode, on the running statistics. No
  Polyak averaging (the target fields stay as initialised). Left out of CrossQ: Adam's beta1 0.5 (Adam
  keeps PyTorch's 0.9, as the other options), the actor's BatchRenorm and its 2,048-unit critics (``hidden``
  sets both networks' width); not with a C51 critic. A checkpoint of before ``critic_stats`` existed
  restores where crossq is off (``checkpoint.restore``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import jax
import jax.numpy as jnp
from flax import struct

from asp_jax import replay
from asp_jax.agents import common
from asp_jax.agents.networks import Actor, Critic
from asp_jax.config import TD3Config

_D = TD3Config()  # the defaults live in the config (Table 6.1), here as everywhere


@struct.dataclass
class Transition:
    obs: jax.Array  # [..., obs_dim]
    action: jax.Array  # [..., action_dim], policy units [-1, 1]
    reward: jax.Array  # [...]
    next_obs: jax.Array  # [..., obs_dim]
    terminal: jax.Array  # [...] bool/float: true end, no bootstrap
    weight: Any = None  # [...] importance weights of the squared TD errors (prioritized replay), or None
    demo: Any = None  # [...] bool: a demonstration row (imitation loss on the actor), or None
    n_rewards: Any = None  # [..., n] n-step returns (td3.n_step): the rewards of the row's next n steps, or None
    n_alive: Any = None  # [..., n] bool: step j counts (same episode, no termination before it)


TRANSITION_FIELDS = ("obs", "action", "reward", "next_obs", "terminal")
OPTIONAL_FIELDS = ("weight", "demo", "n_rewards", "n_alive")


@struct.dataclass
class TD3Hyper:
    actor_lr: Any = _D.actor_lr
    critic_lr: Any = _D.critic_lr
    gamma: Any = _D.gamma
    tau: Any = _D.tau
    expl_noise: Any = _D.expl_noise
    target_noise: Any = _D.target_noise
    target_noise_clip: Any = _D.target_noise_clip
    max_grad_norm: Any = _D.max_grad_norm
    action_l2: Any = _D.action_l2


@dataclass(frozen=True)
class TD3Spec:
    obs_dim: int
    action_dim: int
    hidden: int = _D.hidden
    layers: int = _D.layers
    batch_size: int = _D.batch_size
    policy_delay: int = _D.policy_delay
    num_critics: int = 2  # 1 for DDPG (td3.algo)
    target_smoothing: bool = True  # False for DDPG
    uniform_target_noise: bool = _D.uniform_target_noise
    bc_coef: float = _D.bc_coef  # static, so checkpoints of runs before it restore (TD3Hyper's leaves are unchanged)
    q_filter: bool = _D.q_filter
    critic_layernorm: bool = _D.critic_layernorm
    num_atoms: int = _D.num_atoms
    v_min: float = _D.v_min
    v_max: float = _D.v_max
    obs_norm: bool = _D.obs_norm
    crossq: bool = _D.crossq
    crossq_momentum: float = _D.crossq_momentum
    crossq_warmup: int = _D.crossq_warmup
    defaults: TD3Hyper = field(default_factory=TD3Hyper)

    def __post_init__(self):
        if self.crossq and self.num_atoms:
            raise ValueError("crossq has no C51 target: num_atoms must be 0")

    @property
    def actor(self) -> Actor:
        return Actor(self.hidden, self.layers, self.action_dim)

    def critic_net(self, num_critics: int | None = None, train: bool = False) -> Critic:
        """The critics (``num_critics`` of them, default all); ``train``: CrossQ's BatchRenorm on batch statistics."""
        n = self.num_critics if num_critics is None else num_critics
        return Critic(self.hidden, self.layers, n, self.critic_layernorm, self.num_atoms, batchrenorm=self.crossq,
                      train=train, momentum=self.crossq_momentum, warmup=self.crossq_warmup)

    @property
    def critic(self) -> Critic:
        """The critics as every Q value but CrossQ's critic loss reads them (BatchRenorm on running statistics)."""
        return self.critic_net()

    @property
    def support(self) -> jax.Array:
        """The distributional critic's atoms z [num_atoms]."""
        return jnp.linspace(self.v_min, self.v_max, self.num_atoms, dtype=jnp.float32)


@struct.dataclass
class ObsStats:
    """Running statistics of Bob's observations (``obs_norm``): transitions counted, mean and variance."""

    count: jax.Array  # []
    mean: jax.Array  # [obs_dim]
    var: jax.Array  # [obs_dim]


@struct.dataclass
class TD3State:
    actor_params: Any
    critic_params: Any
    target_actor_params: Any
    target_critic_params: Any
    actor_opt: Any
    critic_opt: Any
    hyper: TD3Hyper
    step: jax.Array  # critic updates done
    obs_stats: Any = None  # ObsStats with obs_norm, else None (the pytree of runs without it is unchanged)
    critic_stats: Any = None  # crossq: the critics' ``batch_stats`` (BatchRenorm's running statistics), else None


_ADAM = common.adam(1e-8)


def from_config(cfg, obs_dim: int, action_dim: int) -> TD3Spec:
    """``cfg`` is a ``TD3Config``; DDPG fixes one critic, no smoothing and delay 1."""
    ddpg = cfg.algo == "ddpg"
    return common.from_section(
        TD3Spec, cfg, obs_dim=int(obs_dim), action_dim=int(action_dim), policy_delay=1 if ddpg else cfg.policy_delay,
        num_critics=1 if ddpg else 2, target_smoothing=not ddpg, defaults=common.from_section(TD3Hyper, cfg))


def init(spec: TD3Spec, key: jax.Array, hyper: TD3Hyper | dict | None = None) -> TD3State:
    k_actor, k_critic = jax.random.split(key)
    obs = jnp.zeros((1, spec.obs_dim))
    act = jnp.zeros((1, spec.action_dim))
    actor_params = spec.actor.init(k_actor, obs)
    critic_params = spec.critic.init(k_critic, obs, act)
    critic_stats = None
    if spec.crossq:  # the running statistics leave the parameters, which Adam trains
        critic_stats = critic_params["batch_stats"]
        critic_params = {"params": critic_params["params"]}
    return TD3State(
        actor_params=actor_params, critic_params=critic_params,
        target_actor_params=actor_params, target_critic_params=critic_params,
        actor_opt=_ADAM.init(actor_params), critic_opt=_ADAM.init(critic_params),
        hyper=common.as_hyper(TD3Hyper, spec.defaults, hyper), step=jnp.int32(0),
        obs_stats=(ObsStats(jnp.float32(0.0), jnp.zeros(spec.obs_dim), jnp.ones(spec.obs_dim)) if spec.obs_norm
                   else None),
        critic_stats=critic_stats,
    )


def merge_stats(stats: ObsStats, x: jax.Array) -> ObsStats:
    """``stats`` with the rows of ``x`` [..., obs_dim] counted in (Chan et al. 1979: exact for any split)."""
    x = x.reshape(-1, x.shape[-1]).astype(jnp.float32)
    n = jnp.float32(x.shape[0])
    mean, var = jnp.mean(x, axis=0), jnp.var(x, axis=0)
    total = stats.count + n
    delta = mean - stats.mean
    m2 = stats.var * stats.count + var * n + delta ** 2 * stats.count * n / total
    return ObsStats(total, stats.mean + delta * n / total, m2 / total)


def normalise(state: TD3State, obs: jax.Array) -> jax.Array:
    """What Bob's networks see: ``obs`` itself, or with ``obs_norm`` clip((o - mean) / max(std, 0.01), -5, 5)."""
    s = state.obs_stats
    if s is None:
        return obs
    return jnp.clip((obs - s.mean) / jnp.maximum(jnp.sqrt(s.var), 1e-2), -5.0, 5.0)


def policy(spec: TD3Spec, state: TD3State, params: Any, obs: jax.Array) -> jax.Array:
    """mu(obs) of the actor ``params`` (the current or the target actor)."""
    return spec.actor.apply(params, normalise(state, obs))


def expected(spec: TD3Spec, out: jax.Array) -> jax.Array:
    """Q values from the critics' outputs: themselves, or sum_i softmax_i z_i for a C51 critic."""
    return out if not spec.num_atoms else jax.nn.softmax(out, axis=-1) @ spec.support


def critic_variables(state: TD3State, params: Any) -> Any:
    """What the critics' ``apply`` takes: ``params``, with CrossQ's running statistics (``state.critic_stats``)."""
    return params if state.critic_stats is None else {**params, "batch_stats": state.critic_stats}


def q_values(spec: TD3Spec, state: TD3State, obs: jax.Array, action: jax.Array, params: Any = None) -> jax.Array:
    """Q_i(obs, action) of every critic [num_critics, ...batch] (``params``: the current critics by default)."""
    params = state.critic_params if params is None else params
    return expected(spec, spec.critic.apply(critic_variables(state, params), normalise(state, obs), action))


def act(spec: TD3Spec, state: TD3State, obs: jax.Array, key: jax.Array | None = None) -> jax.Array:
    a = policy(spec, state, state.actor_params, obs)
    if key is not None:
        a = a + state.hyper.expl_noise * jax.random.normal(key, a.shape)
    return jnp.clip(a, -1.0, 1.0)


def as_transition(data: Any) -> Transition:
    if isinstance(data, Transition):
        return data
    if isinstance(data, Mapping):
        return Transition(**{k: data[k] for k in TRANSITION_FIELDS}, **{k: data.get(k) for k in OPTIONAL_FIELDS})
    return Transition(**{k: getattr(data, k) for k in TRANSITION_FIELDS + OPTIONAL_FIELDS})


def target_action(spec: TD3Spec, state: TD3State, next_obs: jax.Array, key: jax.Array) -> jax.Array:
    """a'(s') of Algorithm 5 line 13: the target policy (``crossq``: the current one), smoothed by clipped
    noise for TD3."""
    h = state.hyper
    next_a = policy(spec, state, state.actor_params if spec.crossq else state.target_actor_params, next_obs)
    if not spec.target_smoothing:
        return next_a
    if spec.uniform_target_noise:  # the thesis's bug: U[0, sigma] instead of N(0, sigma)
        eps = jax.random.uniform(key, next_a.shape) * h.target_noise
    else:
        eps = jax.random.normal(key, next_a.shape) * h.target_noise
    eps = jnp.clip(eps, -h.target_noise_clip, h.target_noise_clip)
    return jnp.clip(next_a + eps, -1.0, 1.0)


def returns(state: TD3State, b: Transition) -> tuple[jax.Array, jax.Array]:
    """(R, g) of a target R + g Q(s', a'): (r, gamma (1 - d)), or with n-step rows (``n_rewards``, ``n_alive``)
    (sum_j gamma^j r_j over the counted steps, gamma^steps (1 - d)), s' the state after the last counted step."""
    h = state.hyper
    if b.n_rewards is None:
        reward, boot = b.reward.astype(jnp.float32), h.gamma
    else:
        alive = b.n_alive.astype(jnp.float32)
        powers = h.gamma ** jnp.arange(alive.shape[-1], dtype=jnp.float32)
        reward, boot = jnp.sum(powers * alive * b.n_rewards, axis=-1), h.gamma ** jnp.sum(alive, axis=-1)
    return reward, boot * (1.0 - b.terminal.astype(jnp.float32))


def td_target(spec: TD3Spec, state: TD3State, b: Transition, key: jax.Array) -> jax.Array:
    """y = R + g min_i Q_targ_i(s', a') (Algorithm 5 line 13; R, g from ``returns``): [batch]."""
    reward, boot = returns(state, b)
    next_a = target_action(spec, state, b.next_obs, key)
    q_next = jnp.min(q_values(spec, state, b.next_obs, next_a, state.target_critic_params), axis=0)
    return jax.lax.stop_gradient(reward + boot * q_next)


def project(spec: TD3Spec, values: jax.Array, probs: jax.Array) -> jax.Array:
    """C51's projection of the distribution {values_j: probs_j} [..., n] onto ``spec.support``: [..., num_atoms],
    m_i = sum_j p_j max(0, 1 - |b_j - i|), b_j = (clip(values_j, v_min, v_max) - v_min) / dz."""
    dz = (spec.v_max - spec.v_min) / (spec.num_atoms - 1)
    b = (jnp.clip(values, spec.v_min, spec.v_max) - spec.v_min) / dz
    weight = jnp.maximum(0.0, 1.0 - jnp.abs(b[..., :, None] - jnp.arange(spec.num_atoms, dtype=jnp.float32)))
    return jnp.sum(probs[..., :, None] * weight, axis=-2)


def target_distribution(spec: TD3Spec, state: TD3State, b: Transition, key: jax.Array) -> jax.Array:
    """The C51 target [batch, num_atoms]: the target critic (at s', a') with the lower expected value, its atoms
    moved to R + g z (``returns``) and projected back onto z."""
    reward, boot = returns(state, b)
    next_a = target_action(spec, state, b.next_obs, key)
    probs = jax.nn.softmax(spec.critic.apply(state.target_critic_params, normalise(state, b.next_obs), next_a))
    lower = jnp.argmin(probs @ spec.support, axis=0)  # [batch]
    p = jnp.take_along_axis(probs, lower[None, :, None], axis=0)[0]
    return jax.lax.stop_gradient(project(spec, reward[:, None] + boot[:, None] * spec.support, p))


def joint_forward(spec: TD3Spec, state: TD3State, params: Any, obs: jax.Array, action: jax.Array,
                  next_obs: jax.Array, next_a: jax.Array) -> tuple[jax.Array, jax.Array, Any]:
    """CrossQ's joint forward pass: one training-mode apply of the critics ``params`` on (obs, action) and
    (next_obs, next_a) concatenated along the batch, so the batch statistics are those of both (observations
    as the networks see them, ``normalise``): (Q_i(s, a) [num_critics, batch], min_i Q_i(s', a') [batch], the
    new ``batch_stats``, BatchRenorm's running statistics moved by this batch)."""
    n = obs.shape[0]
    out, new = spec.critic_net(train=True).apply(
        critic_variables(state, params), jnp.concatenate([obs, next_obs]), jnp.concatenate([action, next_a]),
        mutable=["batch_stats"],
    )  # [num_critics, 2 batch]
    return out[:, :n], jnp.min(out[:, n:], axis=0), new["batch_stats"]


def critic_update(spec: TD3Spec, state: TD3State, batch: Any, key: jax.Array) -> tuple[TD3State, dict]:
    """The critic half of one TD3 update (Algorithm 5 lines 12-15): one Adam step on the twin critics' MSE
    to y (``td_target``), or with a C51 critic their cross-entropy to ``target_distribution``, or with
    ``crossq`` their MSE to y = R + g min_i Q_i(s', a') of the current critics, from the joint forward pass
    that also gives ``critic_stats``; merges the minibatch into ``obs_stats`` first (``obs_norm``); counts
    the update in ``state.step``."""
    b = as_transition(batch)
    h = state.hyper
    if spec.obs_norm:
        state = state.replace(obs_stats=merge_stats(state.obs_stats, b.obs))
    obs = normalise(state, b.obs)
    w = 1.0 if b.weight is None else b.weight
    if spec.crossq:  # y comes from the critics being trained, inside the loss
        reward, boot = returns(state, b)
        next_a = jax.lax.stop_gradient(target_action(spec, state, b.next_obs, key))
    elif spec.num_atoms:
        target = target_distribution(spec, state, b, key)  # [batch, num_atoms]
        y = target @ spec.support
    else:
        y = td_target(spec, state, b, key)

    def critic_loss(cp):
        if spec.crossq:
            out, q_next, stats = joint_forward(spec, state, cp, obs, b.action, normalise(state, b.next_obs), next_a)
            y_ = jax.lax.stop_gradient(reward + boot * q_next)
        else:
            out, y_, stats = spec.critic.apply(cp, obs, b.action), y, None  # [num_critics, batch(, num_atoms)]
        if spec.num_atoms:
            per_row = -jnp.sum(target[None] * jax.nn.log_softmax(out, axis=-1), axis=-1)
        else:
            per_row = (out - y_[None]) ** 2
        return jnp.sum(jnp.mean(w * per_row, axis=-1)), (expected(spec, out), y_, stats)

    (c_loss, (q, y, stats)), c_grads = jax.value_and_grad(critic_loss, has_aux=True)(state.critic_params)
    critic_params, critic_opt, _ = common.apply_adam(
        _ADAM, state.critic_params, c_grads, state.critic_opt, h.critic_lr, h.max_grad_norm
    )
    new = state.replace(critic_params=critic_params, critic_opt=critic_opt, step=state.step + 1)
    if spec.crossq:
        new = new.replace(critic_stats=stats)
    return new, {"critic_loss": c_loss, "q_mean": jnp.mean(q[0]), "td_abs": jnp.max(jnp.abs(q - y[None]), axis=0)}


def q1(spec: TD3Spec, state: TD3State, obs: jax.Array, action: jax.Array) -> jax.Array:
    """Q_1(s, a) of the current critics alone: the first of the stacked critics, without computing the others."""
    first = jax.tree.map(lambda p: p[:1], critic_variables(state, state.critic_params))
    return expected(spec, spec.critic_net(1).apply(first, normalise(state, obs), action))[0]


def actor_update(spec: TD3Spec, state: TD3State, batch: Any) -> tuple[TD3State, dict]:
    """The delayed half (Algorithm 5 lines 16-19): one Adam step of the actor on -Q_1(s, mu(s)) (+ the
    ``action_l2`` penalty) with the current critics, then Polyak averaging of every target with ``tau``
    (none with ``crossq``, which has no target networks)."""
    b = as_transition(batch)
    h = state.hyper

    def actor_loss(ap):
        a = policy(spec, state, ap, b.obs)
        q_pi = q1(spec, state, b.obs, a)
        loss = -jnp.mean(q_pi) + h.action_l2 * jnp.mean(a ** 2)
        if b.demo is None:
            return loss, {}
        keep = b.demo.astype(bool)
        if spec.q_filter:  # imitate only where the demonstrated action's Q beats the policy's
            keep &= jax.lax.stop_gradient(q1(spec, state, b.obs, b.action) > q_pi)
        n_demo = jnp.maximum(jnp.sum(b.demo.astype(jnp.float32)), 1.0)
        bc = jnp.sum(jnp.where(keep, jnp.sum((a - b.action) ** 2, axis=-1), 0.0)) / n_demo
        return loss + spec.bc_coef * bc, {"bc_loss": bc, "q_filter_kept": jnp.sum(keep) / n_demo}

    (a_loss, aux), a_grads = jax.value_and_grad(actor_loss, has_aux=True)(state.actor_params)
    actor_params, actor_opt, _ = common.apply_adam(
        _ADAM, state.actor_params, a_grads, state.actor_opt, h.actor_lr, h.max_grad_norm
    )
    new = state.replace(actor_params=actor_params, actor_opt=actor_opt)
    if not spec.crossq:
        new = new.replace(target_actor_params=common.polyak(state.target_actor_params, actor_params, h.tau),
                          target_critic_params=common.polyak(state.target_critic_params, state.critic_params, h.tau))
    return new, {"actor_loss": a_loss} | aux


def actor_metric_names(batch: Any) -> tuple[str, ...]:
    """The actor step's metrics for ``batch``: its loss, and the imitation loss's where it has ``demo`` rows."""
    return ("actor_loss",) + (() if as_transition(batch).demo is None else ("bc_loss", "q_filter_kept"))


def update(spec: TD3Spec, state: TD3State, batch: Any, key: jax.Array) -> tuple[TD3State, dict]:
    """One TD3 update: the critic step, and every ``policy_delay``-th one (counted from 1, as SB3) the
    actor step on the same batch. The delay is a ``lax.cond`` on ``state.step``; under ``vmap`` that
    becomes a select that computes the actor step every time (see ``update_block`` for a loop that
    avoids it)."""
    state, m = critic_update(spec, state, batch, key)
    updated = state.step % spec.policy_delay == 0
    if spec.policy_delay == 1:
        state, m_a = actor_update(spec, state, batch)
    else:
        skipped = {k: jnp.float32(0.0) for k in actor_metric_names(batch)}
        state, m_a = jax.lax.cond(updated, lambda s: actor_update(spec, s, batch), lambda s: (s, skipped), state)
    return state, m | m_a | {"actor_updated": updated.astype(jnp.float32)}


def update_block(spec: TD3Spec, state: TD3State, batches: list, keys: list) -> tuple[TD3State, dict]:
    """``policy_delay`` updates in a row, equal to as many ``update`` calls when ``state.step`` is a
    multiple of ``policy_delay`` on entry: a critic step on each batch, then the actor step on the last.
    The delay is then known statically, so no update computes an actor step it discards (under ``vmap``
    ``update``'s ``lax.cond`` does). Metrics: summed critic loss and Q over the block, the actor's metrics,
    and ``td_abs`` [policy_delay, batch], each batch's TD errors."""
    if len(batches) != spec.policy_delay or len(keys) != spec.policy_delay:
        raise ValueError(f"update_block takes policy_delay = {spec.policy_delay} batches and keys")
    c_loss = q = jnp.float32(0.0)
    td = []
    for batch, key in zip(batches, keys):
        state, m = critic_update(spec, state, batch, key)
        c_loss, q = c_loss + m["critic_loss"], q + m["q_mean"]
        td.append(m["td_abs"])
    state, m_a = actor_update(spec, state, batches[-1])
    return state, {"critic_loss": c_loss, "q_mean": q, "td_abs": jnp.stack(td)} | m_a


def update_many(
    spec: TD3Spec, state: TD3State, buffer_state: replay.ReplayState, key: jax.Array, num_updates: int
) -> tuple[TD3State, dict]:
    """``num_updates`` (static) updates on uniform minibatches; metrics are means over the updates
    (``actor_loss`` over the updates that trained the actor)."""
    if num_updates < 1:
        raise ValueError(f"num_updates must be >= 1, got {num_updates}")

    def body(s, k):
        k_idx, k_up = jax.random.split(k)
        batch = replay.gather(buffer_state, replay.sample_indices(buffer_state, k_idx, spec.batch_size))
        return update(spec, s, as_transition(batch), k_up)

    state, m = jax.lax.scan(body, state, jax.random.split(key, num_updates))
    n_actor = jnp.maximum(jnp.sum(m["actor_updated"]), 1.0)
    metrics = {
        "critic_loss": jnp.mean(m["critic_loss"]), "q_mean": jnp.mean(m["q_mean"]),
        "actor_loss": jnp.sum(m["actor_loss"]) / n_actor,
    }
    return state, metrics


__all__ = [
    "ObsStats", "TD3Hyper", "TD3Spec", "TD3State", "Transition", "act", "actor_update", "as_transition",
    "critic_update", "critic_variables", "expected", "from_config", "init", "joint_forward", "merge_stats",
    "normalise", "policy", "project", "q1", "q_values", "returns", "target_action", "target_distribution",
    "td_target", "update", "update_block", "update_many",
]
