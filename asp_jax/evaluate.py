"""Evaluation of Bob (thesis §7.1): success rate over goals from the target goal space, from the home pose,
deterministic policy.

``evaluate_bob`` is pure JAX and runs inside the compiled training program. Its goals come from
``eval_key(seed, index)``, so the trainer's evaluation ``index`` can be reproduced from a checkpoint
(``asp-jax eval`` does, and its test checks it).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import jax
import jax.numpy as jnp
import numpy as np

from asp_jax.rollout import bob_episode

EVAL_STREAM = 0x5EED


def eval_key(seed: jax.Array | int, index: jax.Array | int) -> jax.Array:
    """The key of evaluation ``index`` of the run with ``seed``: independent of training randomness."""
    return jax.random.fold_in(jax.random.fold_in(jax.random.PRNGKey(seed), EVAL_STREAM), index)


def evaluate_bob(
    env, policy: Callable[[jax.Array], jax.Array], key: jax.Array, n_goals: int, horizon: int,
    init: str = "home",
) -> dict[str, jax.Array]:
    """Success rate, mean time to goal (over successes), mean final distance and mean action change on
    ``n_goals`` goals. ``action_change`` is the mean over episodes of the mean ``||a_t - a_{t-1}||_2``
    between consecutive actions of one episode, in policy units ([-1, 1] per dimension, so at most
    ``2 sqrt(action_dim)``): how shaky Bob's motion is (thesis §7.3.2 on BC). NaN if no episode took two
    steps."""
    k_goal, k_init, k_reset = jax.random.split(key, 3)
    goals = jax.vmap(env.sample_goal)(jax.random.split(k_goal, n_goals))
    if init == "home":
        inits = jnp.broadcast_to(env.home_init(), (n_goals, env.init_dim))
    elif init == "random":
        inits = jax.vmap(env.sample_init)(jax.random.split(k_init, n_goals))
    else:
        raise ValueError(f"init must be 'home' or 'random', got {init!r}")
    act = lambda obs_goal, _k: policy(obs_goal)

    def one(k, init_q, goal):
        s0 = env.reset(k, init=init_q, goal=goal)
        traj, res, _ = bob_episode(env, act, s0, goal, horizon, k)
        pair = traj.mask[1:] & traj.mask[:-1]  # consecutive steps both taken
        change = jnp.linalg.norm(traj.action[1:] - traj.action[:-1], axis=-1)
        n_pairs = jnp.sum(pair)
        return res, jnp.sum(jnp.where(pair, change, 0.0)), n_pairs

    res, change_sum, n_pairs = jax.vmap(one)(jax.random.split(k_reset, n_goals), inits, goals)
    per_episode = jnp.where(n_pairs > 0, change_sum / jnp.maximum(n_pairs, 1), jnp.nan)
    succ = res.success.astype(jnp.float32)
    n_succ = jnp.sum(succ)
    return {
        "success": jnp.mean(succ),
        "time_to_goal": jnp.where(n_succ > 0, jnp.sum(res.length * succ) / jnp.maximum(n_succ, 1), jnp.nan),
        "final_distance": jnp.mean(res.final_distance),
        "action_change": jnp.nanmean(per_episode),  # NaN when no episode took two steps
        "goals": goals,
        "goal_success": res.success,
    }


# ---------------------------------------------------------------------------------------------------
# ``asp-jax eval RUN_DIR``


def _env_variants(cfg) -> list[tuple[str, object]]:
    """(sampler label, env) for each goal sampler the env has."""
    from asp_jax.envs import make_from_config

    if cfg.env.name == "ur3e":
        return [(s, make_from_config(dataclasses.replace(cfg.env, goal_sampler=s))) for s in ("spherical", "uniform")]
    return [("uniform", make_from_config(cfg.env))]


def evaluate_run(run_dir, goals: int = 20) -> dict:
    """Reloads the latest checkpoint and evaluates every seed; returns rows and the reproduced last evaluation."""
    from asp_jax.agents import td3
    from asp_jax.policy import restore_program_state

    prog, state, step = restore_program_state(run_dir)
    cfg = prog.cfg
    seeds = np.arange(cfg.train.seeds) + cfg.train.seed
    horizon = cfg.td3.max_steps

    def run_one(env, bob, key, n, init):
        return evaluate_bob(env, lambda o: td3.act(prog.bob_spec, bob, o), key, n, horizon, init)

    rows = []
    for label, env in _env_variants(cfg):
        for init in ("home", "random"):
            fn = jax.jit(jax.vmap(lambda bob, k, env=env, init=init: run_one(env, bob, k, goals, init)))
            keys = jax.vmap(lambda s: jax.random.fold_in(eval_key(s, 0), 0xE7A1))(jnp.asarray(seeds))
            out = jax.device_get(fn(state.bob, keys))
            for i, seed in enumerate(seeds):
                rows.append({"seed": int(seed), "goals": label, "init": init, "n": goals,
                             "success": float(out["success"][i]), "time_to_goal": float(out["time_to_goal"][i]),
                             "final_distance": float(out["final_distance"][i]),
                             "action_change": float(out["action_change"][i])})
    # The trainer's last evaluation, on the same goals (eval_key of the last evaluation index).
    last = jax.jit(jax.vmap(lambda bob, s, idx: run_one(prog.env, bob, eval_key(s, idx), cfg.train.eval_goals,
                                                         "home")))
    rep = jax.device_get(last(state.bob, jnp.asarray(seeds), state.evaluations - 1))
    reproduced = {int(s): float(rep["success"][i]) for i, s in enumerate(seeds)}
    return {"run_dir": str(run_dir), "checkpoint_chunk": step, "episodes": int(state.iteration[0]) * prog.num_envs,
            "rows": rows, "last_evaluation_reproduced": reproduced}


def main(run_dir, episodes: int = 20, out_json=None) -> dict:
    from rich.console import Console
    from rich.table import Table

    from asp_jax.files import atomic_write_json

    res = evaluate_run(run_dir, goals=episodes)
    t = Table(title=f"{run_dir}: checkpoint after {res['episodes']} episodes per seed")
    # two-line headers keep the table within an 80-column terminal
    for col in ("seed", "goals", "init", "n", "success", "time to\ngoal", "final\ndistance", "action\nchange"):
        t.add_column(col, justify="right")
    for r in res["rows"]:
        t.add_row(str(r["seed"]), r["goals"], r["init"], str(r["n"]), f"{r['success']:.2f}",
                  f"{r['time_to_goal']:.1f}", f"{r['final_distance']:.3f}", f"{r['action_change']:.3f}")
    console = Console()
    console.print(t)
    rep = ", ".join(f"seed {s}: {v:.2f}" for s, v in res["last_evaluation_reproduced"].items())
    console.print(f"trainer's last evaluation, reproduced on its goals: {rep}")
    if out_json is not None:
        atomic_write_json(out_json, res)
    return res
