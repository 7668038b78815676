"""Brax's own trainers against asp_jax on the UR3e (issue 43): time from launch to a mean greedy success.

Rows (``--runs``, each in its own process(es), one after another), all on the UR3e reach of the thesis
(``--task dense``: Fig. 7.1's dense reward; ``--task sparse``: Fig. 7.8's), training from random initial
states, 200-step episodes, success within 0.05 m:

- ``asp-td3-N``: asp_jax's TD3 with random goals, ``configs/ur3e_dense_random.yaml`` (Table B.1; sparse:
  ``configs/ur3e_sparse_random.yaml``), N seeds in one program.
- ``asp-her-N`` (``--task sparse`` only): asp_jax's HER + TD3, ``configs/ur3e_sparse_her_fast.yaml``.
  Brax has no HER: its rows learn from the env's own reward only.
- ``brax-ppo-N`` / ``brax-sac-N``: ``brax.training.agents.{ppo,sac}`` through ``asp_jax.apps.brax_compat`` on
  ``UR3ePlayground(reward=task, init="random")`` (obs = observation || goal, Playground's wrapper with
  ``full_reset=True``, so each episode draws a new goal); N seeds as N processes at once (as
  bench_time_to_success.py runs SB3's), each seed one ``train`` call.

Every row is evaluated as asp_jax evaluates Bob (thesis §7.1, ``asp_jax.evaluate``): evaluation ``i`` of
seed ``s`` runs the greedy policy on the 20 goals of ``eval_key(s, i)`` from the home pose for 200 steps,
so every row sees the same goal sets. asp_jax evaluates every 100 episodes per seed (inside its program);
the Brax rows every ``EVAL_STEPS`` = 20,480 env steps per seed (about 100 full episodes), from PPO's
``policy_params_fn`` and, as Brax 0.14.2's SAC has none, from a stand-in for SAC's ``acting.Evaluator``
that hands over the params (Brax's own evaluation is skipped in both: ``run_evals=False`` for PPO). The
evaluation time counts in every row. Wall-clock counts from the process launch (imports and compilation
included, empty compilation cache). For Brax rows ``episode`` in the curves is the evaluation index.
A row stops at ``--stop-at`` mean success over its seeds (default 0.8), at ``--budget`` seconds, or at
its config's end.

Brax settings (for 2 CPU cores; Playground's PandaPickCube PPO and dm_control SAC configs, scaled down):
PPO: 128 envs, unroll 10, batch 128 x 8 minibatches (10,240 env steps per update round), 4 updates per
batch, lr 1e-3, entropy 1e-2, discount 0.97, GAE 0.95, clip 0.3, max grad norm 1.0, observation
normalisation, policy [32] x 4, value [256] x 3 (the 200-step limit is Playground's ``truncation``,
which Brax's GAE does not treat as a termination). SAC: 64 envs, batch 256, 2 gradient steps per actor
step, lr 1e-3, discount 0.99, tau 0.005, replay 1M (prefill 8,192), observation normalisation, [256, 256]
with layer norm in Q.

    python bench/bench_brax.py --task dense --runs asp-td3-5 brax-sac-5 brax-ppo-5 --budget 1800 \\
        --json bench/data/brax_dense.json
    python bench/bench_brax.py --task sparse --json bench/data/brax_sparse.json  # adds asp-her-5
    python bench/bench_brax.py --quick   # smoke: brax-ppo-1 and brax-sac-1 at tiny sizes, 2 evaluations
    python bench/bench_brax.py --from-json bench/data/brax_dense.json --plot docs/img/brax_dense.png
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from unittest import mock

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

import bench_time_to_success as tts  # noqa: E402
from bench_gym_vs_sb3 import machine_info  # noqa: E402

EVAL_STEPS = 20_480
CONFIGS = {("dense", "td3"): "ur3e_dense_random.yaml", ("sparse", "td3"): "ur3e_sparse_random.yaml",
           ("sparse", "her"): "ur3e_sparse_her_fast.yaml"}
BRAX = {
    "ppo": dict(num_envs=128, unroll_length=10, batch_size=128, num_minibatches=8, num_updates_per_batch=4,
                learning_rate=1e-3, entropy_cost=1e-2, discounting=0.97, gae_lambda=0.95, clipping_epsilon=0.3,
                max_grad_norm=1.0, normalize_observations=True, run_evals=False),
    "sac": dict(num_envs=64, batch_size=256, grad_updates_per_step=2, learning_rate=1e-3, discounting=0.99,
                tau=0.005, max_replay_size=1_000_000, min_replay_size=8192, normalize_observations=True,
                deterministic_eval=True),
}
QUICK = {"ppo": dict(num_envs=4, unroll_length=8, batch_size=4, num_minibatches=2, num_updates_per_batch=1),
         "sac": dict(num_envs=4, batch_size=8, grad_updates_per_step=1, min_replay_size=0, max_replay_size=1000)}
QUICK_EVAL_STEPS = {"ppo": 64, "sac": 8}


class _Stop(Exception):
    """Raised from a Brax callback to end training: budget spent, or the parent's stop file (stop-at reached)."""


def brax_settings(algo: str, quick: bool) -> dict:
    """Brax's ``train`` arguments: ``BRAX[algo]`` (``QUICK`` sizes with ``--quick``) and its network."""
    from brax.training.agents.ppo import networks as ppo_networks
    from brax.training.agents.sac import networks as sac_networks

    kw = {**BRAX[algo], **(QUICK[algo] if quick else {})}
    if algo == "ppo":
        kw["network_factory"] = functools.partial(ppo_networks.make_ppo_networks,
                                                  policy_hidden_layer_sizes=(32,) * 4,
                                                  value_hidden_layer_sizes=(256,) * 3)
    else:
        kw["network_factory"] = functools.partial(sac_networks.make_sac_networks, q_network_layer_norm=True)
    return kw


def worker_brax(out: Path, algo: str, task: str, seed: int, budget: float, t_launch: float, quick: bool) -> None:
    import jax
    from brax.training import acting

    from asp_jax.apps import brax_compat
    from asp_jax.apps.playground import UR3ePlayground
    from asp_jax.evaluate import eval_key, evaluate_bob

    env = UR3ePlayground(config_overrides={"reward": task, "init": "random"})
    kw = brax_settings(algo, quick)
    every = QUICK_EVAL_STEPS[algo] if quick else EVAL_STEPS
    evals = 2 if quick else 500  # the untrained policy and one epoch; a full run ends at its budget or stop-at
    per_epoch = kw["num_envs"] if algo == "sac" else kw["batch_size"] * kw["unroll_length"] * kw["num_minibatches"]
    kw |= {"num_evals": evals, "episode_length": tts.EP_LEN, "seed": seed,
           "num_timesteps": kw.get("min_replay_size", 0) + (evals - 1) * max(every // per_epoch, 1) * per_epoch}
    rows: list[dict] = []
    compiled = {}

    def on_params(step: int, policy_of, params) -> None:
        if "eval" not in compiled:  # the policy's closure is the same at every call: one compile
            key = jax.random.PRNGKey(0)
            compiled["eval"] = jax.jit(lambda p, i: evaluate_bob(
                env.env, lambda og: policy_of(p)(og, key)[0], eval_key(seed, i), tts.EVAL_GOALS, tts.EP_LEN,
            )["success"])
        success = float(compiled["eval"](params, len(rows)))
        now = time.time() - t_launch
        rows.append({"seed": seed, "episode": len(rows), "env_steps": step, "wall_time": round(now, 3),
                     "eval_success": success})
        tts._write_curve(out, rows)
        if now >= budget or (out / "stop").exists():
            raise _Stop

    stopped = True
    try:
        if algo == "ppo":
            brax_compat.train_ppo(env, policy_params_fn=lambda step, make_policy, params: on_params(
                step, lambda p: make_policy(p, deterministic=True), params), **kw)
        else:
            latest = {}

            class ParamsTap(acting.Evaluator):
                """Brax SAC's evaluator, replaced: keeps the greedy policy and params for progress_fn."""

                def __init__(self, eval_env, eval_policy_fn, **_):
                    latest["policy_of"] = eval_policy_fn  # make_policy(deterministic=deterministic_eval)

                def run_evaluation(self, policy_params, training_metrics, aggregate_episodes=True):
                    latest["params"] = policy_params
                    return training_metrics

            with mock.patch.object(acting, "Evaluator", ParamsTap):
                brax_compat.train_sac(env, progress_fn=lambda step, _m: on_params(
                    step, latest["policy_of"], latest["params"]), **kw)
        stopped = False
    except _Stop:
        pass
    tts._finish(out, {"env_steps": rows[-1]["env_steps"] if rows else 0, "stopped_early": stopped})


def worker_asp(out: Path, config: Path, seeds: int, budget: float, stop_at: float, t_launch: float) -> None:
    tts.CONFIGS["row"] = config  # bench_time_to_success's worker, on this row's config
    tts.worker_asp(out, "row", seeds, budget, stop_at, t_launch)


def asp_config(task: str, algo: str, quick: bool, tmp: Path) -> Path:
    """The row's config file; with ``--quick`` a tiny copy of it (40 episodes of 2 envs, evaluated every 20)."""
    path = HERE.parent / "configs" / CONFIGS[(task, algo)]
    if not quick:
        return path
    from asp_jax import config as C

    cfg = C.load(path, {"train.episodes": 40, "train.num_envs": 2, "train.eval_every": 20, "td3.batch_size": 8,
                        "td3.buffer_size": 10_000, "td3.hidden": 16})
    quick_path = tmp / f"quick_{path.name}"
    quick_path.write_text(C.dump(cfg))
    return quick_path


def parse_run(name: str, task: str) -> tuple[str, str, int]:
    parts = name.split("-")
    ok = (len(parts) == 3 and parts[2].isdigit() and int(parts[2]) >= 1
          and (parts[0], parts[1]) in {("brax", "ppo"), ("brax", "sac"), ("asp", "td3"), ("asp", "her")})
    if not ok or (parts[1] == "her" and task != "sparse"):
        raise SystemExit(f"--runs {name!r}: expected brax-ppo|brax-sac|asp-td3|asp-her (sparse only)-N, "
                         "e.g. brax-sac-5")
    return parts[0], parts[1], int(parts[2])


def run_row(name: str, task: str, budget: float, stop_at: float, quick: bool) -> dict:
    lib, algo, seeds = parse_run(name, task)
    out = Path(tempfile.mkdtemp(prefix=f"brax_{task}_{name}_"))
    load_before, t_launch = os.getloadavg(), time.time()
    env = {**os.environ, "JAX_COMPILATION_CACHE_DIR": ""}  # real compilation, not cache hits
    base = [sys.executable, str(Path(__file__).resolve()), "--task", task, "--budget", str(budget),
            "--stop-at", str(stop_at), "--t-launch", repr(t_launch)] + (["--quick"] if quick else [])
    if lib == "asp":
        dirs, settings = [out], str(asp_config(task, algo, quick, out))
        cmds = [base + ["--worker", "asp", "--worker-out", str(out), "--config", settings, "--seeds", str(seeds)]]
    else:
        dirs = [out / f"seed{s}" for s in range(seeds)]
        settings = {k: v for k, v in brax_settings(algo, quick).items() if k != "network_factory"}
        cmds = [base + ["--worker", algo, "--worker-out", str(d), "--seed", str(s)] for s, d in enumerate(dirs)]
        for d in dirs:
            d.mkdir()
    procs = [subprocess.Popen(c, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for c in cmds]
    while lib == "brax" and any(p.poll() is None for p in procs):  # Brax's seeds stop together, as SB3's
        pts = tts.curve([r for d in dirs for r in tts.read_rows(d / "metrics.csv")], seeds)
        if stop_at > 0 and pts and pts[-1]["eval_success"] >= stop_at:
            for d in dirs:
                (d / "stop").touch()
        time.sleep(1.0)
    errs = [err[-1500:] for p in procs for _, err in [p.communicate(timeout=budget + 600)] if p.returncode]
    info = [json.loads((d / "worker.json").read_text()) for d in dirs if (d / "worker.json").exists()]
    pts = tts.curve([r for d in dirs for r in tts.read_rows(d / "metrics.csv")], seeds)
    last = pts[-1] if pts else None
    # ever reached: Brax's seeds stop at their next callback after the stop file, so the curve may end on
    # one more evaluation below stop_at
    reached = bool(stop_at > 0 and tts.time_to(pts, stop_at) is not None)
    finished = bool(info) and not any(i.get("stopped_early") for i in info)  # ran to its config's end
    return {"name": name, "task": task, "library": lib, "recipe": algo, "seeds": seeds, "budget_s": budget,
            "stop_at": stop_at, "process_wall_s": round(time.time() - t_launch, 2), "load_before": load_before,
            "load_after": os.getloadavg(), "evaluations": len(pts),
            "final_success": last["eval_success"] if last else None,
            "best_success": max((p["eval_success"] for p in pts), default=None),
            "hit_budget": not reached and not finished,
            "to": {str(t): tts.time_to(pts, t) for t in tts.THRESHOLDS},
            "peak_rss_mib": round(sum(i["peak_rss_bytes"] for i in info) / 2**20, 1), "workers": info,
            "settings": settings, "curve": pts, "errors": errs, "out": str(out)}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", choices=("dense", "sparse"), default="dense")
    p.add_argument("--runs", nargs="*", help="brax-ppo|brax-sac|asp-td3|asp-her - N (default: all, N = --seeds)")
    p.add_argument("--seeds", type=int, default=5, help="seeds of the default rows (default 5)")
    p.add_argument("--budget", type=float, default=1800.0, help="seconds per row from launch (default 1800)")
    p.add_argument("--stop-at", type=float, default=0.8, help="stop a row at this mean eval success (0: never)")
    p.add_argument("--quick", action="store_true", help="smoke: brax-ppo-1, brax-sac-1 at tiny sizes, 2 evaluations")
    p.add_argument("--json", type=Path)
    p.add_argument("--plot", type=Path, help="draw the rows' curves (with --from-json: of that file's rows)")
    p.add_argument("--from-json", type=Path, help="no runs: the table and --plot of an earlier --json file")
    p.add_argument("--worker", choices=("asp", "ppo", "sac"), help=argparse.SUPPRESS)
    p.add_argument("--worker-out", type=Path, help=argparse.SUPPRESS)
    p.add_argument("--config", type=Path, help=argparse.SUPPRESS)
    p.add_argument("--seed", type=int, default=0, help=argparse.SUPPRESS)
    p.add_argument("--t-launch", type=float, help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    if a.worker == "asp":
        return worker_asp(a.worker_out, a.config, a.seeds, a.budget, a.stop_at, a.t_launch)
    if a.worker:
        return worker_brax(a.worker_out, a.worker, a.task, a.seed, a.budget, a.t_launch, a.quick)
    if a.from_json:
        results = json.loads(a.from_json.read_text())["results"]
        tts.print_header()
        for r in results:
            tts.print_row(r)
        if a.plot:
            tts.plot(results, a.plot, title=f"UR3e {results[0]['task']}: asp_jax and Brax, evaluation success")
        return None
    default = ["asp-td3", "brax-sac", "brax-ppo"] + (["asp-her"] if a.task == "sparse" else [])
    runs = a.runs or ([f"{r}-1" for r in ("brax-ppo", "brax-sac")] if a.quick else [f"{r}-{a.seeds}" for r in default])
    budget = 600.0 if a.quick and a.budget == 1800.0 else a.budget
    for name in runs:
        parse_run(name, a.task)
    info = machine_info() | {"task": a.task, "note": "Brax has no HER: its rows learn from the env's reward only"}
    print(json.dumps(info), flush=True)
    tts.print_header()
    results = []
    for name in runs:
        r = run_row(name, a.task, budget, a.stop_at, a.quick)
        results.append(r)
        tts.print_row(r)
        for e in r["errors"]:
            print("  worker error:", e[-400:])
        if a.json:
            a.json.parent.mkdir(parents=True, exist_ok=True)
            a.json.write_text(json.dumps({"info": info, "results": results, "loadavg_after": os.getloadavg()},
                                         indent=1))
    print("Brax has no HER: the brax-* rows learn from the env's own reward only.")
    if a.plot:
        tts.plot(results, a.plot, title=f"UR3e {a.task}: asp_jax and Brax, evaluation success")


if __name__ == "__main__":
    main()
