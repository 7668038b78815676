"""``asp-jax eval RUN_DIR [RUN_DIR ...]``: Bob's evaluation (thesis §7.1) reproduced from a run's latest checkpoint.

A table of success, time to goal, final distance and mean action change (how shaky Bob's motion is,
§7.3.2) per seed, goal sampler (UR3e: spherical, eq. 4.3, and uniform) and initial state (home,
random), on fresh goals; and the trainer's last evaluation reproduced on its own goals
(``evaluate.eval_key`` of the last evaluation index), which equals the row in ``metrics.csv``.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np

from asp_jax import config as C
from asp_jax import rundir, train
from asp_jax.agents import td3
from asp_jax.apps import runfiles
from asp_jax.envs import make_from_config
from asp_jax.errors import UserError
from asp_jax.evaluate import eval_key, evaluate_bob, fixed_goals
from asp_jax.files import atomic_write_json


def _env_variants(cfg) -> list[tuple[str, object]]:
    """(sampler label, env) for each goal sampler the env has."""
    env = make_from_config(cfg.env)
    if fixed_goals(env, 1) is not None:  # the task's fixed set (the maze's, the UR3e near-base task's)
        return [("fixed", env)]
    if cfg.env.name == "ur3e":
        return [(s, make_from_config(dataclasses.replace(cfg.env, goal_sampler=s))) for s in ("spherical", "uniform")]
    return [("uniform", env)]


def evaluate_run(run_dir, goals: int = 20) -> dict:
    """Reloads the latest checkpoint and evaluates every seed; returns rows and the reproduced last evaluation."""
    prog, state, step = train.restore(run_dir)
    cfg = prog.cfg
    seeds = rundir.seed_ids(cfg)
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
                             "action_change": float(out["action_change"][i])}
                            | {k: float(v[i]) for k, v in out["env"].items()})  # the env's own (per subspace)
    # The trainer's last evaluation, on the same goals (eval_key of the last evaluation index).
    last = jax.jit(jax.vmap(lambda bob, s, idx: run_one(prog.env, bob, eval_key(s, idx), cfg.train.eval_goals,
                                                         "home")))
    rep = jax.device_get(last(state.bob, jnp.asarray(seeds), state.evaluations - 1))
    reproduced = {int(s): float(rep["success"][i]) for i, s in enumerate(seeds)}
    return {"run_dir": str(run_dir), "checkpoint_chunk": step, "episodes": int(state.iteration[0]) * prog.num_envs,
            "rows": rows, "last_evaluation_reproduced": reproduced}


def evaluate_runs(run_dirs, goals: int = 20) -> dict:
    """``evaluate_run`` of each directory, rows combined: run directories of one config that trained
    different seed subsets (``train.seed_ids``, issue 18) give one table over all their seeds, with the
    mean and std over seeds per goal sampler and initial state."""

    run_dirs = list(run_dirs)
    cfgs = [C.to_dict(rundir.read_config(d)) for d in run_dirs]
    if any(runfiles.without_seed_ids(c) != runfiles.without_seed_ids(cfgs[0]) for c in cfgs[1:]):
        raise UserError(f"{', '.join(map(str, run_dirs))}: eval combines run directories of one config "
                        "(differing only in train.seed_ids); evaluate different configs one by one")
    parts = [evaluate_run(d, goals=goals) for d in run_dirs]
    seeds = [s for p in parts for s in p["last_evaluation_reproduced"]]
    if len(set(seeds)) != len(seeds):
        raise UserError(f"{', '.join(map(str, run_dirs))}: these run directories repeat seeds {sorted(seeds)}")
    rows = [r for p in parts for r in p["rows"]]
    summary = []
    for key in dict.fromkeys((r["goals"], r["init"]) for r in rows):
        v = np.array([r["success"] for r in rows if (r["goals"], r["init"]) == key])
        summary.append({"goals": key[0], "init": key[1], "seeds": len(v), "success_mean": float(v.mean()),
                        "success_std": float(v.std())})
    return {"run_dirs": [str(d) for d in run_dirs], "episodes": [p["episodes"] for p in parts], "rows": rows,
            "summary": summary, "last_evaluation_reproduced": {s: v for p in parts
                                                               for s, v in p["last_evaluation_reproduced"].items()},
            "parts": [{k: v for k, v in p.items() if k != "rows"} for p in parts]}


def main(run_dirs, episodes: int = 20, out_json=None) -> dict:
    from rich.console import Console  # rich: only for the terminal
    from rich.table import Table

    run_dirs = [run_dirs] if not isinstance(run_dirs, (list, tuple)) else list(run_dirs)
    res = evaluate_run(run_dirs[0], goals=episodes) if len(run_dirs) == 1 else evaluate_runs(run_dirs, episodes)
    eps = res["episodes"] if isinstance(res["episodes"], int) else "/".join(map(str, res["episodes"]))
    t = Table(title=f"{', '.join(map(str, run_dirs))}: checkpoint after {eps} episodes per seed")
    # two-line headers keep the table within an 80-column terminal
    for col in ("seed", "goals", "init", "n", "success", "time to\ngoal", "final\ndistance", "action\nchange"):
        t.add_column(col, justify="right")
    for r in res["rows"]:
        t.add_row(str(r["seed"]), r["goals"], r["init"], str(r["n"]), f"{r['success']:.2f}",
                  f"{r['time_to_goal']:.1f}", f"{r['final_distance']:.3f}", f"{r['action_change']:.3f}")
    console = Console()
    console.print(t)
    for r in res["rows"]:
        extra = {k: v for k, v in r.items() if k.startswith("success_")}
        if extra:
            console.print(f"seed {r['seed']} from {r['init']}: " + ", ".join(f"{k} {v:.2f}" for k, v in extra.items()))
    for m in res.get("summary", []):
        console.print(f"{m['goals']} goals from {m['init']}: success {m['success_mean']:.2f} ± {m['success_std']:.2f} "
                      f"over {m['seeds']} seeds")
    rep = ", ".join(f"seed {s}: {v:.2f}" for s, v in res["last_evaluation_reproduced"].items())
    console.print(f"trainer's last evaluation, reproduced on its goals: {rep}")
    if out_json is not None:
        atomic_write_json(out_json, res)
    return res
