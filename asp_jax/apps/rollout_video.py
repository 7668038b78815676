"""``asp-jax render RUN_DIR --out video.mp4``: episodes of a trained UR3e run as a video.

Bob (deterministic) reaches goals from the home pose, each proposed there by the run's teacher
(``curricula.base.Teacher.show``): a target-space goal, or for ASP Alice (stochastic, as in training)
reaching it first, whose episode is drawn before Bob's. Joint angles come from the observations (one
frame per 0.1 s decision, so ``fps=10`` is real time) and are drawn by
:func:`asp_jax.apps.render.render_trajectories`.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from asp_jax import rundir, train
from asp_jax.agents import td3
from asp_jax.apps import render
from asp_jax.envs.ur3e import task as ur3e_task
from asp_jax.errors import UserError
from asp_jax.rollout import bob_episode


def collect_episodes(run_dir: Path, episodes: int = 4, seed: int | None = None, key: int = 0) -> tuple[list, object]:
    cfg = rundir.read_config(run_dir)
    if cfg.env.name != "ur3e":
        raise UserError(f"{run_dir}: render draws the UR3e arm; this run trained {cfg.env.name!r}")
    i = 0 if seed is None else rundir.seed_index(cfg, seed, run_dir)
    prog, state, _ = train.restore(run_dir)
    env = prog.env
    bob = jax.tree.map(lambda x: x[i], state.bob)
    teacher = jax.tree.map(lambda x: x[i], state.teacher)
    home = env.home_init()

    def one(k):
        k_teacher, k_bob = jax.random.split(k)
        goal, teacher_obs, teacher_mask = prog.teacher.show(teacher, home, k_teacher)
        if teacher_obs is None:
            teacher_obs, teacher_mask = jnp.zeros((1, env.obs_dim)), jnp.zeros((1,), bool)
        s = env.reset(k_bob, init=home, goal=goal)
        traj_b, res, _ = bob_episode(env, lambda o, _k: td3.act(prog.bob_spec, bob, o), s, goal, cfg.td3.max_steps,
                                     k_bob)
        return s.obs, traj_b.next_obs, traj_b.mask, teacher_obs, teacher_mask, goal, res.success

    outs = jax.device_get(jax.jit(jax.vmap(one))(jax.random.split(jax.random.PRNGKey(key), episodes)))
    obs0, obs_b, mask_b, obs_a, mask_a, goals, success = (np.asarray(x) for x in outs)
    eps = []
    for e in range(episodes):
        start = obs0[e][None, :6]
        if mask_a[e].any():  # the teacher played an episode to propose it
            qa = np.concatenate([start, obs_a[e][mask_a[e], :6]])
            eps.append({"qpos": qa, "goal": goals[e], "label": f"proposing goal {e + 1}",
                        "success": bool(success[e]), "role": "alice"})
        qb = np.concatenate([start, obs_b[e][mask_b[e], :6]])
        eps.append({"qpos": qb, "goal": goals[e], "label": f"goal {e + 1}", "success": bool(success[e]),
                    "role": "bob"})
    return eps, env


def render_run(run_dir: Path, out: Path, episodes: int = 4, seed: int | None = None, fps: int = 10) -> Path:
    """The video; the box task's walls are drawn too (``hard_region: box``)."""
    eps, env = collect_episodes(Path(run_dir), episodes, seed)
    with tempfile.TemporaryDirectory() as tmp:
        model = ur3e_task.model_path()
        if getattr(env, "hard_region", "none") == "box":
            model = Path(tmp) / "ur3e_box.xml"
            model.write_text(ur3e_task.model_xml_with_box())
        try:
            return render.render_trajectories(model, eps, out, fps=fps)
        except render.GLBackendError as e:
            raise UserError(f"cannot render: {e}") from None
