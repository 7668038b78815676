"""The UR3e reaching task (thesis §4.1.3) through MuJoCo Playground's ``MjxEnv`` interface: the generic
:class:`~asp_jax.envs.playground.PlaygroundAdapter` over :class:`~asp_jax.envs.ur3e.env.UR3e` with a
Playground config, so Playground's wrappers and Brax's trainers (``asp_jax.brax_compat``) run the same
task, model and physics as this package (the Brax registration ``asp_jax_ur3e`` stays as it is).

Optional: needs ``pip install playground`` (see ``asp_jax.envs.playground``). ``obs`` is
``observation || desired goal``; actions are in policy units [-1, 1].
"""

from __future__ import annotations

from ml_collections import config_dict

from asp_jax.envs.playground import PlaygroundAdapter
from asp_jax.envs.ur3e import task
from asp_jax.envs.ur3e.env import UR3e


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
