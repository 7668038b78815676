"""The applications built on the core: the ``asp-jax`` command line (``cli``) and what its commands run
(``sweep``, ``eval_cmd``, ``plots``, ``report`` with ``stats``, ``render`` and ``rollout_video``,
``tensorboard``), the Gymnasium twins of the tasks (``gym``) and a trained policy outside JAX (``policy``).

Layers point one way: an application imports the core (``asp_jax.config``, ``train``, ``rundir``, the
envs, agents and curricula), and the core imports no application (``tests/test_layers.py``)."""
