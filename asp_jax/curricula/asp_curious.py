"""A curiosity-driven Alice (the thesis's §7.5 proposal, after Pathak et al. 2017's forward-model bonus;
issue 40): ASP (``curricula.asp``, whose options this section also holds) where each of Alice's executed
moves adds ``curriculum.asp_curious.bonus_coef`` x the prediction error of a learned forward model to her
reward, so she is drawn to states her model cannot yet predict, rather than only to goals Bob fails.

The model ``f(s, a) -> s' - s`` is an MLP (``model_hidden`` x 2 ReLU layers, ``networks.MLP``) trained by
Adam (``model_lr``) on the iteration's executed moves after Alice's update (one full-batch step per
iteration, as the bonus of the next iteration reads it). The error of a move is the mean squared error
over the observation's dimensions, ``mean_i (f(s, a)_i - (s' - s)_i)^2``; the bonus uses the model
before this iteration's step, so it is the error on moves the model has not trained on.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp
from flax import struct

from asp_jax.agents import common
from asp_jax.agents.networks import MLP
from asp_jax.config import option
from asp_jax.curricula.asp import ASP, ASPConfig, ASPState

_ADAM = common.adam(1e-8)


@dataclass(frozen=True)
class CuriousConfig(ASPConfig):
    """``curriculum.asp_curious``: ASP's options and the forward model's."""

    bonus_coef: float = option(0.1, lo=0.0, doc="Alice's reward per move: this x the model's prediction error")
    model_hidden: int = option(64, lo=1, doc="width of the forward model's 2 hidden layers")
    model_lr: float = option(1e-3, lo=0.0, lo_open=True, doc="Adam learning rate of the forward model")


@struct.dataclass
class CuriousState(ASPState):
    model: Any = None  # (params, Adam state) of the forward model


def move_errors(net: MLP, params, obs: jax.Array, action: jax.Array, next_obs: jax.Array) -> jax.Array:
    """Per-move prediction error [...]: mean over obs dimensions of (f(s, a) - (s' - s))^2."""
    pred = net.apply(params, jnp.concatenate([obs, action], -1))
    return jnp.mean((pred - (next_obs - obs)) ** 2, -1)


class ASPCurious(ASP):
    name = "asp_curious"
    options = CuriousConfig
    moved = {}  # no configs of before issue 38
    columns = ASP.columns + ("curiosity_bonus", "curiosity_loss")

    @property
    def model_net(self) -> MLP:
        return MLP(self.opts.model_hidden, 2, self.env.obs_dim)

    def init(self, key: jax.Array) -> CuriousState:
        k_asp, k_model = jax.random.split(key)
        base = super().init(k_asp)
        params = self.model_net.init(k_model, jnp.zeros((1, self.env.obs_dim + self.env.action_dim)))
        fields = {f.name: getattr(base, f.name) for f in dataclasses.fields(base)}
        return CuriousState(**fields, model=(params, _ADAM.init(params)))

    def bonus(self, state, traj, mask):
        err = move_errors(self.model_net, state.model[0], traj.env_obs, traj.env_action, traj.env_next_obs)
        return jnp.where(mask & traj.moved, self.opts.bonus_coef * err, 0.0)

    def learn(self, state, record, from_alice, bob, buffer, key):
        new, buffer, metrics = super().learn(state, record, from_alice, bob, buffer, key)
        traj = record[2]
        moved = (traj.moved & from_alice[:, None]).astype(jnp.float32)
        n = jnp.maximum(jnp.sum(moved), 1.0)
        params, opt = state.model

        def loss_fn(p):
            err = move_errors(self.model_net, p, traj.env_obs, traj.env_action, traj.env_next_obs)
            return jnp.sum(err * moved) / n

        loss, grads = jax.value_and_grad(loss_fn)(params)
        params, opt, _ = common.apply_adam(_ADAM, params, grads, opt, jnp.float32(self.opts.model_lr),
                                           jnp.float32(0.0))
        # the mean bonus of Alice's moves: the loss above is their mean error under the same (pre-step) params
        bonus = self.opts.bonus_coef * loss
        return new.replace(model=(params, opt)), buffer, metrics | {"curiosity_bonus": bonus, "curiosity_loss": loss}
