"""The UR3e reaching task (thesis §4.1.3, SPEC §1a), in three files that only point down:

- :mod:`~asp_jax.envs.ur3e.task`: the task itself (joint ranges, action scaling, observation layout, goal
  samplers, rewards) in NumPy and JAX, shared by the MJX env and the Gymnasium env (``asp_jax.apps.gym``);
- :mod:`~asp_jax.envs.ur3e.chain`: :class:`ChainDynamics`, MuJoCo's ``implicitfast`` step for the arm as
  scalar JAX arithmetic (the env's ``physics="fast"`` and ``"chain"``);
- :mod:`~asp_jax.envs.ur3e.env`: :class:`UR3e`, the Brax/MJX env (registered with Brax as
  ``asp_jax_ur3e`` and here as ``ur3e``);

The same env as a MuJoCo Playground ``MjxEnv`` is ``asp_jax.apps.playground.UR3ePlayground`` (optional:
``pip install -e .[playground]``).
"""

from asp_jax.envs.ur3e import task
from asp_jax.envs.ur3e.chain import ChainDynamics
from asp_jax.envs.ur3e.env import PHYSICS, ChainState, UR3e, load_mj_model

__all__ = ["PHYSICS", "ChainDynamics", "ChainState", "UR3e", "load_mj_model", "task"]
