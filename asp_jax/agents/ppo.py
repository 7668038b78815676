"""PPO (Alice's learner): thesis §5.1, Algorithm 4 (Appendix A), Tables 5.1, 6.1.

API (pure functions; ``spec`` is static, everything in ``PPOState`` is traced):
- ``spec = from_config(cfg.ppo, obs_dim, action_dim)`` -> ``PPOSpec`` (sizes, epochs, minibatches,
  ``normalize_advantages``) with the config's traced defaults in ``spec.defaults`` (a ``PPOHyper``).
- ``state = init(spec, key, hyper=None)``; ``hyper`` (``PPOHyper`` or dict of overrides: lr, clip_eps,
  max_grad_norm, gamma, gae_lambda, vf_coef, ent_coef) is stored as float32 arrays in ``state.hyper``,
  so one ``vmap`` covers seeds and hyperparameters.
- ``act(spec, state, obs, key=None) -> (action, log_prob, value)``: a ~ N(mean(s), exp(log_std)); no
  key = the deterministic mean. Actions are *not* clipped here (the env clips to [-1, 1]); the
  log-prob is of the unclipped sample, as SB3.
- ``gae(rollout, gamma, lam) -> (advantages, returns)``; ``update(spec, state, rollout, key)``;
  ``update_svpg(spec, states, rollouts, key, temperature)``: n particles moved by Stein variational policy
  gradient (Liu et al. 2017) of their PPO gradients (several Alices kept apart, the thesis's §7.4).

A ``Rollout`` is N trajectories padded to T steps (leaves ``[N, T, ...]``):
``obs, action, log_prob, value, reward``; ``mask`` (valid step); ``terminal`` (true end after this
step: no bootstrap); ``bootstrap_value`` (``[N]`` or ``[N, T]``: V of the state after step t, used where
the next step is not part of the same episode in this row and the step is not terminal, i.e. on
truncation and at the row's last valid step); ``done`` (optional ``[N, T]``: an episode ends after
step t, for rows that hold several episodes; default: only where the row's valid steps end). Masked
steps get advantage 0 and weight 0 in every loss and in the advantage statistics. An episode whose
only reward is at its last step (Alice) is the usual case: GAE carries it back through the row.

GAE: delta_t = r_t + gamma (1 - terminal_t) V_next,t - V_t; A_t = delta_t + gamma lam c_t A_{t+1},
with c_t = 1 iff step t+1 is the same episode. Returns = A + V (Algorithm 4, line 13). Each epoch
reshuffles the N*T steps into ``num_minibatches`` equal minibatches (N*T must divide); advantages are
normalised per minibatch over its valid steps (SB3; with one minibatch this is the thesis's
whole-rollout normalisation). Loss = clipped surrogate + vf_coef * MSE(V, R) - ent_coef * entropy;
global grad-norm clipping; Adam (eps 1e-5, as SB3). A minibatch with no valid step leaves the
parameters and optimiser state unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import jax
import jax.flatten_util
import jax.numpy as jnp
from flax import struct

from asp_jax.agents import common
from asp_jax.agents.networks import ActorCritic
from asp_jax.config import PPOConfig

_D = PPOConfig()  # the defaults live in the config (Table 6.1), here as everywhere


@struct.dataclass
class PPOHyper:
    lr: Any = _D.lr
    clip_eps: Any = _D.clip_eps
    max_grad_norm: Any = _D.max_grad_norm
    gamma: Any = _D.gamma
    gae_lambda: Any = _D.gae_lambda
    vf_coef: Any = _D.vf_coef
    ent_coef: Any = _D.ent_coef


@dataclass(frozen=True)
class PPOSpec:
    obs_dim: int
    action_dim: int
    hidden: int = _D.hidden
    layers: int = _D.layers
    epochs: int = _D.epochs
    num_minibatches: int = _D.num_minibatches
    normalize_advantages: bool = _D.normalize_advantages
    shared_trunk: bool = _D.shared_trunk
    defaults: PPOHyper = field(default_factory=PPOHyper)

    @property
    def net(self) -> ActorCritic:
        return ActorCritic(self.hidden, self.layers, self.action_dim, shared=self.shared_trunk)


@struct.dataclass
class PPOState:
    params: Any
    opt_state: Any
    hyper: PPOHyper
    step: jax.Array  # updates (calls of ``update``) done


@struct.dataclass
class Rollout:
    obs: jax.Array  # [N, T, obs_dim]
    action: jax.Array  # [N, T, action_dim]
    log_prob: jax.Array  # [N, T]
    value: jax.Array  # [N, T]
    reward: jax.Array  # [N, T]
    mask: jax.Array  # [N, T] bool
    terminal: jax.Array  # [N, T] bool
    bootstrap_value: jax.Array  # [N] or [N, T]
    done: jax.Array | None = None  # [N, T] bool, optional


_ADAM = common.adam(1e-5)
_LOG_2PI = math.log(2.0 * math.pi)


def from_config(cfg, obs_dim: int, action_dim: int) -> PPOSpec:
    """``cfg`` is a ``PPOConfig``."""
    return common.from_section(PPOSpec, cfg, obs_dim=int(obs_dim), action_dim=int(action_dim),
                               defaults=common.from_section(PPOHyper, cfg))


def init(spec: PPOSpec, key: jax.Array, hyper: PPOHyper | dict | None = None) -> PPOState:
    params = spec.net.init(key, jnp.zeros((1, spec.obs_dim)))
    return PPOState(
        params=params, opt_state=_ADAM.init(params), hyper=common.as_hyper(PPOHyper, spec.defaults, hyper),
        step=jnp.int32(0),
    )


def log_prob(mean: jax.Array, log_std: jax.Array, action: jax.Array) -> jax.Array:
    z = (action - mean) * jnp.exp(-log_std)
    return jnp.sum(-0.5 * z**2 - log_std - 0.5 * _LOG_2PI, axis=-1)


def entropy(log_std: jax.Array) -> jax.Array:
    return jnp.sum(log_std + 0.5 * (_LOG_2PI + 1.0))


def act(
    spec: PPOSpec, state: PPOState, obs: jax.Array, key: jax.Array | None = None
) -> tuple[jax.Array, jax.Array, jax.Array]:
    mean, log_std, value = spec.net.apply(state.params, obs)
    if key is None:
        action = mean
    else:
        action = mean + jnp.exp(log_std) * jax.random.normal(key, mean.shape)
    return action, log_prob(mean, log_std, action), value


def value(spec: PPOSpec, state: PPOState, obs: jax.Array) -> jax.Array:
    return spec.net.apply(state.params, obs)[2]


def gae(rollout: Rollout, gamma: jax.Array, lam: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Masked GAE(lambda). Returns ``(advantages, returns)``, both ``[N, T]``, zero where masked."""
    mask = rollout.mask.astype(bool)
    n, t = mask.shape
    terminal = rollout.terminal.astype(bool)
    next_mask = jnp.concatenate([mask[:, 1:], jnp.zeros((n, 1), bool)], axis=1)
    done = ~next_mask if rollout.done is None else rollout.done.astype(bool)
    cont = next_mask & ~done & ~terminal  # step t+1 continues step t's episode
    boot = jnp.broadcast_to(
        rollout.bootstrap_value[:, None] if rollout.bootstrap_value.ndim == 1 else rollout.bootstrap_value,
        (n, t),
    )
    v = rollout.value
    v_next = jnp.where(cont, jnp.concatenate([v[:, 1:], jnp.zeros((n, 1), v.dtype)], axis=1), boot)
    delta = rollout.reward + gamma * (1.0 - terminal) * v_next - v
    delta = jnp.where(mask, delta, 0.0)

    def back(carry, x):  # scans t = T-1 .. 0
        d, c = x
        a = d + gamma * lam * c * carry
        return a, a

    _, adv = jax.lax.scan(back, jnp.zeros((n,), v.dtype), (delta.T, cont.T.astype(v.dtype)), reverse=True)
    adv = jnp.where(mask, adv.T, 0.0)
    return adv, jnp.where(mask, adv + v, 0.0)


def _masked_mean(x: jax.Array, w: jax.Array, count: jax.Array) -> jax.Array:
    return jnp.sum(x * w) / count


def _loss(spec: PPOSpec, params, hyper: PPOHyper, mb: dict) -> tuple[jax.Array, dict]:
    w = mb["mask"].astype(jnp.float32)
    count = jnp.maximum(jnp.sum(w), 1.0)
    adv = jnp.where(w > 0, mb["adv"], 0.0)
    if spec.normalize_advantages:
        mu = _masked_mean(adv, w, count)
        var = jnp.sum(w * (adv - mu) ** 2) / jnp.maximum(count - 1.0, 1.0)  # unbiased, as torch.std
        adv = (adv - mu) / (jnp.sqrt(var) + 1e-8)
    mean, log_std, v = spec.net.apply(params, mb["obs"])
    logp = log_prob(mean, log_std, mb["action"])
    log_ratio = logp - mb["log_prob"]
    ratio = jnp.exp(log_ratio)
    surr = jnp.minimum(ratio * adv, jnp.clip(ratio, 1.0 - hyper.clip_eps, 1.0 + hyper.clip_eps) * adv)
    valid = w > 0  # where(), not only weights, so garbage (even NaN) in padded steps cannot leak
    pg_loss = -_masked_mean(jnp.where(valid, surr, 0.0), w, count)
    v_loss = _masked_mean(jnp.where(valid, (mb["ret"] - v) ** 2, 0.0), w, count)
    ent = entropy(log_std)
    loss = pg_loss + hyper.vf_coef * v_loss - hyper.ent_coef * ent
    aux = {
        "pg_loss": pg_loss, "v_loss": v_loss, "entropy": ent,
        "approx_kl": _masked_mean(jnp.where(valid, (ratio - 1.0) - log_ratio, 0.0), w, count),
        "clip_frac": _masked_mean(jnp.where(valid, jnp.abs(ratio - 1.0) > hyper.clip_eps, 0.0), w, count),
    }
    return loss, aux


def _flat(rollout: Rollout, h: PPOHyper) -> dict:
    """The rollout's N*T steps with their advantages and returns, padded steps' inputs zeroed (a NaN there
    would otherwise reach the gradients through where())."""
    n, t = rollout.mask.shape
    total = n * t
    adv, ret = gae(rollout, h.gamma, h.gae_lambda)
    valid = rollout.mask.reshape(total).astype(bool)
    clean = lambda x: jnp.where(valid.reshape(total, *([1] * (x.ndim - 1))), x, 0.0)
    return {
        "obs": clean(rollout.obs.reshape(total, -1)), "action": clean(rollout.action.reshape(total, -1)),
        "log_prob": clean(rollout.log_prob.reshape(total)), "mask": valid,
        "adv": adv.reshape(total), "ret": ret.reshape(total),
    }


def _minibatches(spec: PPOSpec, flat: dict, key: jax.Array) -> dict:
    """One epoch's reshuffle into ``num_minibatches`` equal minibatches (leaves ``[m, total / m, ...]``)."""
    total, m = flat["mask"].shape[0], spec.num_minibatches
    if total % m:
        raise ValueError(f"ppo: {total} rollout steps do not split into {m} equal minibatches")
    perm = jax.random.permutation(key, total)
    return jax.tree_util.tree_map(lambda x: x[perm].reshape(m, total // m, *x.shape[1:]), flat)


def _adam_step(params, opt_state, grads, h: PPOHyper, any_valid: jax.Array):
    """Adam on ``grads``; a minibatch with no valid step leaves parameters and optimiser state unchanged."""
    new_params, new_opt, gnorm = common.apply_adam(_ADAM, params, grads, opt_state, h.lr, h.max_grad_norm)
    keep = lambda new, old: jax.tree_util.tree_map(lambda a, b: jnp.where(any_valid, a, b), new, old)
    return keep(new_params, params), keep(new_opt, opt_state), gnorm


def _metrics(aux: dict, rollout: Rollout) -> dict:
    metrics = {k: jnp.mean(v) for k, v in aux.items()}
    w = rollout.mask.astype(jnp.float32)
    metrics["value_mean"] = jnp.sum(rollout.value * w) / jnp.maximum(jnp.sum(w), 1.0)
    return metrics


def update(spec: PPOSpec, state: PPOState, rollout: Rollout, key: jax.Array) -> tuple[PPOState, dict]:
    h = state.hyper
    flat = _flat(rollout, h)

    def minibatch(carry, mb):
        params, opt_state = carry
        (_, aux), grads = jax.value_and_grad(_loss, argnums=1, has_aux=True)(spec, params, h, mb)
        params, opt_state, aux["grad_norm"] = _adam_step(params, opt_state, grads, h, jnp.any(mb["mask"]))
        return (params, opt_state), aux

    epoch = lambda carry, k: jax.lax.scan(minibatch, carry, _minibatches(spec, flat, k))
    (params, opt_state), aux = jax.lax.scan(epoch, (state.params, state.opt_state), jax.random.split(key, spec.epochs))
    return state.replace(params=params, opt_state=opt_state, step=state.step + 1), _metrics(aux, rollout)


def svpg_direction(theta: jax.Array, grad_j: jax.Array, temperature: jax.Array) -> jax.Array:
    """Stein variational policy gradient (Liu et al. 2017, eq. 5) for n particles ``theta`` [n, P] with
    policy gradients ``grad_j`` [n, P] (of the objective J, ascent): phi_i = 1/n sum_j [k(theta_j, theta_i)
    grad_j / temperature + grad_{theta_j} k(theta_j, theta_i)], the second term pushing particle i away from
    the others. RBF kernel k = exp(-||theta_j - theta_i||^2 / (2 h^2)) with the median heuristic of SVGD's
    reference code, h^2 = median of the n x n squared distances / (2 log(n + 1))."""
    n = theta.shape[0]
    diff = theta[:, None, :] - theta[None, :, :]  # [j, i, P]: theta_j - theta_i
    d2 = jnp.sum(diff ** 2, axis=-1)
    h2 = jnp.maximum(jnp.median(d2) / (2.0 * jnp.log(n + 1.0)), 1e-12)
    k = jax.lax.stop_gradient(jnp.exp(-d2 / (2.0 * h2)))  # [j, i]
    drive = jnp.einsum("ji,jp->ip", k, grad_j) / temperature
    repulse = jnp.einsum("ji,jip->ip", k, -diff / h2)
    return (drive + repulse) / n


def update_svpg(spec: PPOSpec, states: PPOState, rollouts: Rollout, key: jax.Array,
                temperature: jax.Array) -> tuple[PPOState, dict]:
    """PPO for n particles (leading axis of ``states`` and ``rollouts``, each on its own trajectories) whose
    minibatch steps follow ``svpg_direction`` of their PPO gradients instead of each its own (the thesis's
    proposal of §7.4 for several Alices). The kernel is over each particle's whole parameter vector (the
    thesis's Alice shares one trunk between policy and value). With one particle and temperature 1 this is
    ``update``."""
    h = states.hyper
    flat = jax.vmap(_flat)(rollouts, h)
    ravel = jax.vmap(lambda p: jax.flatten_util.ravel_pytree(p)[0])
    unravel = jax.flatten_util.ravel_pytree(jax.tree.map(lambda x: x[0], states.params))[1]

    def minibatch(carry, mb):
        params, opt_state = carry
        grad_fn = jax.vmap(jax.value_and_grad(_loss, argnums=1, has_aux=True), in_axes=(None, 0, 0, 0))
        (_, aux), grads = grad_fn(spec, params, h, mb)
        phi = svpg_direction(ravel(params), -ravel(grads), temperature)  # the loss's gradient is -grad J
        grads = jax.vmap(unravel)(-phi)
        params, opt_state, aux["grad_norm"] = jax.vmap(_adam_step)(params, opt_state, grads, h,
                                                                   jnp.any(mb["mask"], axis=-1))
        return (params, opt_state), aux

    def epoch(carry, k):  # one reshuffle for all particles (each of its own steps)
        mbs = jax.vmap(lambda f: _minibatches(spec, f, k))(flat)
        return jax.lax.scan(minibatch, carry, jax.tree.map(lambda x: jnp.swapaxes(x, 0, 1), mbs))

    carry = (states.params, states.opt_state)
    (params, opt_state), aux = jax.lax.scan(epoch, carry, jax.random.split(key, spec.epochs))
    merged = jax.tree.map(lambda x: x.reshape(-1, *x.shape[2:]), rollouts)  # metrics over all particles' steps
    metrics = _metrics(jax.tree.map(lambda v: v.reshape(-1), aux), merged)
    return states.replace(params=params, opt_state=opt_state, step=states.step + 1), metrics


__all__ = [
    "PPOHyper", "PPOSpec", "PPOState", "Rollout", "act", "entropy", "from_config", "gae", "init",
    "log_prob", "svpg_direction", "update", "update_svpg", "value",
]
