"""The UR3e reaching task (thesis §4.1.3) through MuJoCo Playground's ``MjxEnv`` interface: a thin adapter
over :class:`~asp_jax.envs.ur3e.env.UR3e`, so Playground's wrappers and trainers run the same task, model
and physics as this package (the Brax registration ``asp_jax_ur3e`` stays as it is).

Optional: needs ``pip install playground`` (0.2.0 installs beside this package's pinned jax 0.10.2,
mujoco / mujoco-mjx 3.17.0 and brax 0.14.2 without changing them; it adds warp-lang and ml-collections).

Playground's ``State(data, obs, reward, done, metrics, info)`` holds our MJX ``pipeline_state`` as
``data``; ``obs`` is ``observation || desired goal`` (the goal is drawn at reset from the env's goal
sampler), Bob's input, so a Playground trainer learns the goal-conditioned reacher. ``info`` keeps our
``goal``, ``achieved``, ``success`` and ``nan``; actions are in policy units [-1, 1].
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from ml_collections import config_dict
from mujoco_playground import MjxEnv
from mujoco_playground import State as PlaygroundState

from asp_jax.envs.base import State
from asp_jax.envs.ur3e import task
from asp_jax.envs.ur3e.env import UR3e


def default_config() -> config_dict.ConfigDict:
    """Playground's config: control and physics steps (10 Hz decisions of 10 x 0.01 s) and the UR3e's options."""
    return config_dict.create(ctrl_dt=task.TIMESTEP * task.N_FRAMES, sim_dt=task.TIMESTEP, episode_length=100,
                              reward="sparse", init="home", goal_sampler="spherical",
                              success_radius=task.SUCCESS_RADIUS, physics="fast")


class UR3ePlayground(MjxEnv):
    def __init__(self, config: config_dict.ConfigDict | None = None, config_overrides: dict | None = None):
        super().__init__(config or default_config(), config_overrides)
        c = self._config
        self.env = UR3e(reward=c.reward, init=c.init, goal_sampler=c.goal_sampler,
                        success_radius=c.success_radius, physics=c.physics)

    def _wrap(self, s: State) -> PlaygroundState:
        return PlaygroundState(data=s.pipeline_state, obs=jnp.concatenate([s.obs, s.info["goal"]]),
                               reward=s.reward, done=s.done, metrics=s.metrics, info=s.info)

    def reset(self, rng: jax.Array) -> PlaygroundState:
        return self._wrap(self.env.reset(rng))

    def step(self, state: PlaygroundState, action: jax.Array) -> PlaygroundState:
        obs = state.obs[: self.env.obs_dim]
        s = State(pipeline_state=state.data, obs=obs, reward=state.reward, done=state.done,
                  metrics=state.metrics, info=state.info)
        return self._wrap(self.env.step(s, action))

    @property
    def xml_path(self) -> str:
        return str(task.model_path())

    @property
    def action_size(self) -> int:
        return self.env.action_dim

    @property
    def mj_model(self):
        return self.env.mj_model

    @property
    def mjx_model(self):
        return self.env.sys
