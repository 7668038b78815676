"""ReLU MLPs for the learners (thesis §5.1-5.2; SB3 defaults where the thesis is silent).

API:
- ``MLP(hidden, layers, out, scheme="torch", out_gain=1.0)``: ``layers`` ReLU hidden layers of width
  ``hidden`` and a linear output layer of ``out`` units.
- ``Actor(hidden, layers, action_dim)``: deterministic TD3/DDPG policy, ``tanh`` output in [-1, 1]
  (the policy's units). Scaling to the env's units happens in one place: the env's ``step``.
- ``Critic(hidden, layers, num_critics, layernorm=False)``: ``num_critics`` independent Q-networks on
  ``obs‖action`` (twin critics for TD3, one for DDPG); returns ``[num_critics, ...batch]``. ``layernorm``
  puts a LayerNorm before each hidden ReLU (FastTD3's and CrossQ's critics; issue 42); ``atoms`` > 0 makes
  each critic return logits over that many atoms (a C51 critic), ``[num_critics, ...batch, atoms]``;
  ``batchrenorm`` puts a ``BatchRenorm`` on the input of every Dense layer (CrossQ's critic, issue 42): the
  MLP's input and each hidden layer's output after its ReLU; its running statistics are the ``batch_stats``
  collection, one per critic, and ``train`` (static) picks batch statistics or the running ones.
- ``BatchRenorm(train, momentum=0.99, warmup=10_000)``: batch renormalisation (Ioffe 2017) as CrossQ uses it.
- ``ActorCritic(hidden, layers, action_dim)``: PPO Gaussian policy. Separate mean and value MLPs
  (as SB3's ``MlpPolicy``) and a state-independent ``log_std`` vector initialised at 0 (std 1, §5.3.1).
  Returns ``(mean, log_std, value)``.

Initialisation (``scheme``): ``"torch"`` is PyTorch's ``nn.Linear`` default (weights and biases uniform in
±1/sqrt(fan_in)), which the thesis uses throughout and SB3 uses for TD3 (our TD3); ``"orthogonal"`` is SB3's
PPO init (gain sqrt(2) hidden, 0.01 policy head, 1 value head, zero biases; our PPO).
"""

from __future__ import annotations

import math

import flax.linen as nn
import jax
import jax.numpy as jnp


def _uniform(bound: float):
    def init(key, shape, dtype=jnp.float32):
        return jax.random.uniform(key, shape, dtype, -bound, bound)

    return init


class Dense(nn.Module):
    features: int
    scheme: str = "torch"
    gain: float = 1.0

    @nn.compact
    def __call__(self, x: jax.Array) -> jax.Array:
        fan_in = x.shape[-1]
        if self.scheme == "torch":
            bound = 1.0 / math.sqrt(fan_in)
            kernel = self.param("kernel", _uniform(bound), (fan_in, self.features))
            bias = self.param("bias", _uniform(bound), (self.features,))
        elif self.scheme == "orthogonal":
            kernel = self.param("kernel", nn.initializers.orthogonal(self.gain), (fan_in, self.features))
            bias = self.param("bias", nn.initializers.zeros, (self.features,))
        else:
            raise ValueError(f"scheme must be 'torch' or 'orthogonal', got {self.scheme!r}")
        return x @ kernel + bias


class BatchRenorm(nn.Module):
    """Batch renormalisation (Ioffe 2017), as CrossQ's critic uses it (Bhatt et al. 2024; SBX's layer).

    Training (``train``, static; apply with ``mutable=["batch_stats"]``): with the batch's mean mu_B and
    sigma_B = sqrt(var_B + eps) over every axis but the last, and the running sigma = sqrt(var + eps),
    y = (x - mu_B) / sigma_B * r + d, r = clip(sigma_B / sigma, 1/r_max, r_max), d = clip((mu_B - mean) /
    sigma, -d_max, d_max), both under stop_gradient (gradients flow through mu_B and sigma_B, as batch norm);
    where the clips do not bind that is (x - mean) / sigma, the running statistics' normalisation. For the
    first ``warmup`` training calls r = 1 and d = 0: plain batch norm while the running statistics settle
    (Ioffe does so for 5,000 steps, then relaxes r_max and d_max gradually; SBX and this layer switch to
    r_max 3, d_max 5 at once). Each training call moves mean and var (population variance) towards the
    batch's by 1 - ``momentum`` and counts itself in ``steps``. Evaluation: y = (x - mean) / sigma. Then
    y * scale + bias (learnt; 1 and 0 at init). eps 1e-3 as SBX (flax's BatchNorm has 1e-5); the statistics
    start at mean 0, var 1, steps 0."""

    train: bool = False
    momentum: float = 0.99
    warmup: int = 10_000
    r_max: float = 3.0
    d_max: float = 5.0
    eps: float = 1e-3

    @nn.compact
    def __call__(self, x: jax.Array) -> jax.Array:
        features = x.shape[-1]
        scale = self.param("scale", nn.initializers.ones, (features,))
        bias = self.param("bias", nn.initializers.zeros, (features,))
        mean = self.variable("batch_stats", "mean", jnp.zeros, (features,), jnp.float32)
        var = self.variable("batch_stats", "var", jnp.ones, (features,), jnp.float32)
        steps = self.variable("batch_stats", "steps", jnp.zeros, (), jnp.int32)
        sigma = jnp.sqrt(var.value + self.eps)
        if not self.train or self.is_initializing():
            return (x - mean.value) / sigma * scale + bias
        rows = x.reshape(-1, features)
        mu_b, var_b = jnp.mean(rows, axis=0), jnp.var(rows, axis=0)  # [features]
        sigma_b = jnp.sqrt(var_b + self.eps)
        renorm = steps.value >= self.warmup
        r = jnp.where(renorm, jnp.clip(sigma_b / sigma, 1.0 / self.r_max, self.r_max), 1.0)
        d = jnp.where(renorm, jnp.clip((mu_b - mean.value) / sigma, -self.d_max, self.d_max), 0.0)
        y = (x - mu_b) / sigma_b * jax.lax.stop_gradient(r) + jax.lax.stop_gradient(d)
        m = self.momentum
        mean.value = m * mean.value + (1.0 - m) * jax.lax.stop_gradient(mu_b)
        var.value = m * var.value + (1.0 - m) * jax.lax.stop_gradient(var_b)
        steps.value = steps.value + 1
        return y * scale + bias


class MLP(nn.Module):
    hidden: int
    layers: int
    out: int
    scheme: str = "torch"
    out_gain: float = 1.0
    layernorm: bool = False  # LayerNorm (flax, eps 1e-6, scale 1 and bias 0 at init) before each ReLU
    batchrenorm: bool = False  # BatchRenorm on the MLP's input and after each ReLU (CrossQ's critic)
    train: bool = False  # BatchRenorm's mode: batch statistics (and updating the running ones) or running ones
    momentum: float = 0.99  # BatchRenorm's
    warmup: int = 10_000  # BatchRenorm's

    @nn.compact
    def __call__(self, x: jax.Array) -> jax.Array:
        renorm = lambda h: BatchRenorm(self.train, self.momentum, self.warmup)(h) if self.batchrenorm else h
        x = renorm(x)
        for _ in range(self.layers):
            x = Dense(self.hidden, self.scheme, math.sqrt(2.0))(x)
            x = renorm(nn.relu(nn.LayerNorm()(x) if self.layernorm else x))
        return Dense(self.out, self.scheme, self.out_gain)(x)


class Actor(nn.Module):
    hidden: int
    layers: int
    action_dim: int

    @nn.compact
    def __call__(self, obs: jax.Array) -> jax.Array:
        return jnp.tanh(MLP(self.hidden, self.layers, self.action_dim)(obs))


class Critic(nn.Module):
    hidden: int
    layers: int
    num_critics: int = 2
    layernorm: bool = False
    atoms: int = 0  # > 0: each critic returns logits over that many atoms (C51), [num_critics, ...batch, atoms]
    batchrenorm: bool = False  # CrossQ's BatchRenorm layers (MLP.batchrenorm); the rest as MLP's
    train: bool = False
    momentum: float = 0.99
    warmup: int = 10_000

    @nn.compact
    def __call__(self, obs: jax.Array, action: jax.Array) -> jax.Array:
        x = jnp.concatenate([obs, action], axis=-1)
        qs = nn.vmap(
            MLP,
            variable_axes={"params": 0, "batch_stats": 0},  # each critic its own running statistics
            split_rngs={"params": True},
            in_axes=None,
            out_axes=0,
            axis_size=self.num_critics,
        )(self.hidden, self.layers, self.atoms or 1, layernorm=self.layernorm, batchrenorm=self.batchrenorm,
          train=self.train, momentum=self.momentum, warmup=self.warmup)(x)
        return qs if self.atoms else qs[..., 0]  # [num_critics, ...batch(, atoms)]


class ActorCritic(nn.Module):
    """PPO's Gaussian policy and value: separate MLPs, or (``shared``) one trunk of ``layers`` hidden layers
    with a policy head and a value head (the thesis's Alice, SB3 1.x's shared ``MlpPolicy``)."""

    hidden: int
    layers: int
    action_dim: int
    scheme: str = "orthogonal"
    shared: bool = False

    @nn.compact
    def __call__(self, obs: jax.Array) -> tuple[jax.Array, jax.Array, jax.Array]:
        if self.shared:
            x = obs
            for i in range(self.layers):
                x = nn.relu(Dense(self.hidden, self.scheme, math.sqrt(2.0), name=f"trunk_{i}")(x))
            mean = Dense(self.action_dim, self.scheme, 0.01, name="pi_head")(x)
            value = Dense(1, self.scheme, 1.0, name="vf_head")(x)[..., 0]
        else:
            mean = MLP(self.hidden, self.layers, self.action_dim, self.scheme, out_gain=0.01, name="pi")(obs)
            value = MLP(self.hidden, self.layers, 1, self.scheme, out_gain=1.0, name="vf")(obs)[..., 0]
        log_std = self.param("log_std", nn.initializers.zeros, (self.action_dim,))
        return mean, log_std, value


__all__ = ["Actor", "ActorCritic", "BatchRenorm", "Critic", "Dense", "MLP"]
