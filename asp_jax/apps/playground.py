"""Any goal env of this package (``asp_jax.envs.base.GoalEnv``) through MuJoCo Playground's ``MjxEnv``
interface, so Playground's training wrapper and Brax's trainers (``asp_jax.apps.brax_compat``) run it;
``UR3ePlayground`` is the UR3e reaching task (thesis §4.1.3) so, set by a Playground config (the Brax
registration ``asp_jax_ur3e`` stays as it is).

Optional: needs ``pip install playground`` (0.2.0 installs beside this package's pinned jax 0.10.2,
mujoco / mujoco-mjx 3.17.0 and brax 0.14.2 without changing them; it adds warp-lang and ml-collections).

Playground's ``State(data, obs, reward, done, metrics, info)`` holds the env's ``pipeline_state`` as
``data`` (``None`` for the point mass, a ``ChainState`` with the UR3e's ``physics="chain"``); ``obs`` is
``observation || desired goal`` (the goal is drawn at reset from the env's goal sampler), Bob's input, so
a Playground trainer learns the goal-conditioned policy. ``info`` keeps the env's ``goal``, ``achieved``,
``success`` and ``nan``, and ``step`` keeps the entries Playground's wrappers add to ``info`` and
``metrics``; actions are in policy units [-1, 1].
``mj_model`` / ``mjx_model`` (used by Playground only for rendering and domain randomisation) are the
env's own and missing where it has none.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from ml_collections import config_dict
from mujoco_playground import MjxEnv
from mujoco_playground import State as PlaygroundState

from asp_jax.envs.base import GoalEnv, State
from asp_jax.envs.ur3e import task
from asp_jax.envs.ur3e.env import UR3e


class PlaygroundAdapter(MjxEnv):
    """``env`` as an ``MjxEnv``. ``config`` needs ``ctrl_dt`` and ``sim_dt``; by default both 1 (one
    decision per step, for an env without a physics clock)."""

    def __init__(self, env: GoalEnv, config: config_dict.ConfigDict | None = None,
                 config_overrides: dict | None = None):
        super().__init__(config or config_dict.create(ctrl_dt=1.0, sim_dt=1.0), config_overrides)
        self.env = env

    def _wrap(self, s: State) -> PlaygroundState:
        return PlaygroundState(data=s.pipeline_state, obs=jnp.concatenate([s.obs, s.info["goal"]]),
                               reward=s.reward, done=s.done, metrics=s.metrics, info=s.info)

    def reset(self, rng: jax.Array) -> PlaygroundState:
        return self._wrap(self.env.reset(rng))

    def step(self, state: PlaygroundState, action: jax.Array) -> PlaygroundState:
        obs = state.obs[: self.env.obs_dim]
        s = State(pipeline_state=state.data, obs=obs, reward=state.reward, done=state.done,
                  metrics=state.metrics, info=state.info)
        out = self.env.step(s, action)
        # the wrappers keep their own entries in info and metrics; an env may return fresh dicts (the point mass)
        return self._wrap(out.replace(info=state.info | out.info, metrics=state.metrics | out.metrics))

    @property
    def xml_path(self) -> str:
        return self.env.xml_path

    @property
    def action_size(self) -> int:
        return self.env.action_dim

    @property
    def mj_model(self):
        return self.env.mj_model

    @property
    def mjx_model(self):
        return self.env.sys


def default_config() -> config_dict.ConfigDict:
    """Playground's config: control and physics steps (10 Hz decisions of 10 x 0.01 s) and the UR3e's options."""
    return config_dict.create(ctrl_dt=task.TIMESTEP * task.N_FRAMES, sim_dt=task.TIMESTEP, episode_length=100,
                              reward="sparse", init="home", goal_sampler="spherical",
                              success_radius=task.SUCCESS_RADIUS, physics="fast")


class UR3ePlayground(PlaygroundAdapter):
    def __init__(self, config: config_dict.ConfigDict | None = None, config_overrides: dict | None = None):
        c = config or default_config()
        if config_overrides:
            c.update_from_flattened_dict(config_overrides)
        super().__init__(UR3e(reward=c.reward, init=c.init, goal_sampler=c.goal_sampler,
                              success_radius=c.success_radius, physics=c.physics), c)

    @property
    def xml_path(self) -> str:
        return str(task.model_path())
