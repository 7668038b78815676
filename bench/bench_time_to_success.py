"""Time to success on the UR3e (issue 17): Stable-Baselines3 and asp_jax raced one after another.

The task of the thesis's Fig. 7.8 for every run: UR3e reach, sparse reward, HER (``future``, k = 4),
random initial states for training, Bob's 200-step horizon, success within 0.05 m; every 100 episodes
(per seed) an evaluation on 20 goals of the spherical sampler (eq. 4.3) from the home pose with the
deterministic policy (§7.1). Runs (``--runs``, each in its own process, one after another):

- ``sb3-thesis-N``: SB3 ``TD3`` + ``HerReplayBuffer`` on ``asp_jax/UR3eReach-v0`` (``init="random"``,
  ``max_episode_steps=200``) with Table 7.2's settings: lr 0.001 (actor and critic), Gaussian exploration
  std 0.4, 50 gradient steps per episode, batch 64, [256, 256], buffer 1e6, delay 2, target noise 0.2/0.5.
- ``sb3-fast-N``: SB3 with the fast config's settings where SB3 can express them: ``train.num_envs``
  envs in a ``DummyVecEnv``, its batch size, network and gradient steps per round of ``num_envs``
  episodes (``train_freq = (200, "step")``, ``gradient_steps = td3.train_freq x num_envs``).
- ``asp-thesis-N``: ``configs/ur3e_sparse_her.yaml`` (Table 7.2) with N seeds in one program.
- ``asp-fast-N``: ``configs/ur3e_sparse_her_fast.yaml`` with N seeds in one program; ``asp-parallel-N``:
  ``configs/ur3e_sparse_her_parallel.yaml`` (issue 42's winning learner options on top of it).

N = 1 or 5. A run name ending ``@alt`` runs under ``--alt-python`` (another venv: e.g. jax 0.12 beside the
pinned 0.10.2, issue 39), in the same invocation; ``asp-fast-5:td3.n_step=3,td3.batch_size=256`` runs the
recipe with those ``--set`` overrides (issue 42's options). A suffix ``-sK`` runs seed K alone
(``asp-fast-1-s2``; N must be 1), so ``--runs asp-fast-1-s0 asp-fast-1-s1 asp-fast-1-s2 sb3-fast-1-s0 ...``
races 3 seeds per side, each run alone, and the table ends with each side's median time to 0.5 and 0.8 over
its seeds (a seed that did not reach a threshold counts as its budget, and the median is then marked as a
bound).
SB3's N seeds run as N processes at once (what an SB3 user does with 5 seeds), each with one torch thread;
asp_jax's N seeds are one process. Each run stops at ``--stop-at`` mean evaluation success
(default 0.8; 0 = never), at its config's end, or at ``--budget`` seconds, whichever comes first; a run that
hits its budget is marked ``"hit_budget": true``. Wall-clock counts from the process launch: imports,
model construction and compilation included (asp_jax compiles with an empty compilation cache unless
``--warm-cache``). Written: ``--json`` (every curve, time and env steps per seed to 0.5 and 0.8, peak RSS
summed over a run's processes, machine load before and after each run) and ``--plot`` (evaluation success
against wall-clock seconds and against env steps per seed, all runs).

    python bench/bench_time_to_success.py --runs asp-fast-5 asp-thesis-5 sb3-thesis-1 --budget 1800 \\
        --json bench/data/time_to_success.json --plot docs/img/time_to_success.png
    python bench/bench_time_to_success.py --quick   # smoke: tiny budget, sb3-thesis-1 and asp-fast-1
    python bench/bench_time_to_success.py --merge a.json b.json --plot all.png   # runs made separately
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

from bench_gym_vs_sb3 import machine_info, peak_rss_bytes, sb3_eval_success  # noqa: E402

EP_LEN = 200
EVAL_EVERY = 100
EVAL_GOALS = 20
THRESHOLDS = (0.5, 0.8)
CONFIGS = {"thesis": HERE.parent / "configs" / "ur3e_sparse_her.yaml",
           "fast": HERE.parent / "configs" / "ur3e_sparse_her_fast.yaml",
           "parallel": HERE.parent / "configs" / "ur3e_sparse_her_parallel.yaml"}


def sb3_settings(recipe: str) -> dict:
    """SB3's TD3 + HER arguments for a recipe: Table 7.2, or the fast config's values SB3 can express."""
    from asp_jax import config as C

    t = C.load(CONFIGS[recipe]).td3
    n_envs = 1 if recipe == "thesis" else C.load(CONFIGS[recipe]).train.num_envs
    if t.train_freq_unit != "episode":
        raise SystemExit(f"{CONFIGS[recipe]}: td3.train_freq_unit must be episode for the SB3 mapping")
    return {"n_envs": n_envs, "lr_actor": t.actor_lr, "lr_critic": t.critic_lr, "noise": t.expl_noise,
            "batch_size": t.batch_size, "hidden": [t.hidden] * t.layers, "buffer_size": t.buffer_size,
            "gamma": t.gamma, "tau": t.tau, "policy_delay": t.policy_delay, "target_noise": t.target_noise,
            "target_noise_clip": t.target_noise_clip,
            # one round = one episode per env (EP_LEN vec steps); updates per round as asp_jax's iteration
            "gradient_steps": int(round(t.train_freq * n_envs))}


# -- workers (each in its own process) --------------------------------------------------------------
def _write_curve(out: Path, rows: list[dict]) -> None:
    tmp = out / "metrics.csv.tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, out / "metrics.csv")


def _finish(out: Path, extra: dict) -> None:
    (out / "worker.json").write_text(json.dumps({"peak_rss_bytes": peak_rss_bytes(), **extra}))
    sys.stdout.flush()
    os._exit(0)


def worker_asp(out: Path, recipe: str, seeds: int, budget: float, stop_at: float, t_launch: float,
               seed: int = 0, overrides: list[str] | None = None) -> None:
    from asp_jax import sharding

    sharding.set_host_devices(min(seeds, 8))  # one CPU device per seed, as 'asp-jax train' lays them out
    import numpy as np

    from asp_jax import config as C
    from asp_jax import train

    over = {"train.seeds": seeds, "train.checkpoint_every": 0, "train.seed": seed}
    cfg = C.load(CONFIGS[recipe], list(overrides or []) + [f"{k}={v}" for k, v in over.items()])
    rows: list[dict] = []

    def progress(info):
        now = time.time() - t_launch
        for r in info["rows"]:
            rows.append({"seed": r["seed"], "episode": r["episode"], "env_steps": r["env_steps"],
                         "wall_time": round(now, 3), "eval_success": r["eval_success"]})
        _write_curve(out, rows)
        mean = float(np.mean(info["eval_success"]))
        return not ((stop_at > 0 and mean >= stop_at) or now >= budget)

    s = train.run(cfg, out / "run", progress_fn=progress)
    import jax

    _finish(out, {"compile_seconds": s["compile_seconds"], "stopped_early": bool(s.get("stopped_early")),
                  "config_episodes": cfg.train.episodes, "jax": jax.__version__})


def worker_sb3(out: Path, recipe: str, seed: int, budget: float, stop_at: float, t_launch: float) -> None:
    import gymnasium
    import numpy as np
    import torch
    from stable_baselines3 import TD3, HerReplayBuffer
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.noise import NormalActionNoise
    from stable_baselines3.common.vec_env import DummyVecEnv

    import asp_jax.apps.gym as G

    torch.set_num_threads(1)
    p = sb3_settings(recipe)
    make = lambda: gymnasium.make("asp_jax/UR3eReach-v0", init="random", max_episode_steps=EP_LEN)
    env = DummyVecEnv([make for _ in range(p["n_envs"])])
    eval_env = G.UR3eReachEnv(reward="sparse")
    goal_rng = np.random.default_rng(10_000 + seed)
    if p["lr_actor"] != p["lr_critic"]:
        raise SystemExit("SB3's TD3 has one learning rate; the recipe's actor and critic rates differ")
    model = TD3(
        "MultiInputPolicy", env, learning_rate=p["lr_actor"], buffer_size=p["buffer_size"],
        batch_size=p["batch_size"], gamma=p["gamma"], tau=p["tau"],
        train_freq=(1, "episode") if p["n_envs"] == 1 else (EP_LEN, "step"),
        gradient_steps=p["gradient_steps"], policy_delay=p["policy_delay"],
        target_policy_noise=p["target_noise"], target_noise_clip=p["target_noise_clip"],
        action_noise=NormalActionNoise(np.zeros(5), p["noise"] * np.ones(5)),
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs={"n_sampled_goal": 4, "goal_selection_strategy": "future"},
        policy_kwargs={"net_arch": p["hidden"]}, seed=seed, device="cpu", verbose=0,
    )
    rows: list[dict] = []
    state = {"episodes": 0}

    class Cb(BaseCallback):
        def _on_step(self) -> bool:
            state["episodes"] += int(np.sum(self.locals["dones"]))
            while state["episodes"] >= (len(rows) + 1) * EVAL_EVERY:
                ev = sb3_eval_success(model, eval_env, goal_rng, EVAL_GOALS, EP_LEN)
                rows.append({"seed": seed, "episode": (len(rows) + 1) * EVAL_EVERY, "env_steps": self.num_timesteps,
                             "wall_time": round(time.time() - t_launch, 3), "eval_success": ev})
                _write_curve(out, rows)
            return time.time() - t_launch < budget and not (out / "stop").exists()

    model.learn(total_timesteps=10**9, callback=Cb())
    _finish(out, {"env_steps": int(model.num_timesteps), "gradient_steps": int(model._n_updates),
                  "torch_threads": torch.get_num_threads(), "settings": p})


# -- the parent ---------------------------------------------------------------------------------------
def read_rows(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def curve(rows: list[dict], seeds: int) -> list[dict]:
    """Mean over seeds per evaluation, only where all seeds evaluated; wall = the last seed's."""
    by_ep: dict[float, list[dict]] = {}
    for r in rows:
        by_ep.setdefault(r["episode"], []).append(r)
    return [{"episode": ep, "env_steps": sum(r["env_steps"] for r in rs) / len(rs),
             "wall_time": max(r["wall_time"] for r in rs),
             "eval_success": sum(r["eval_success"] for r in rs) / len(rs)}
            for ep, rs in sorted(by_ep.items()) if len(rs) == seeds]


def time_to(points: list[dict], threshold: float) -> dict | None:
    for p in points:
        if p["eval_success"] >= threshold:
            return {"wall_s": p["wall_time"], "env_steps_per_seed": p["env_steps"], "episode": p["episode"]}
    return None


def run_one(name: str, budget: float, stop_at: float, warm_cache: bool, alt_python: str | None = None) -> dict:
    """One run in its own process(es); a name ending ``@alt`` runs under ``alt_python`` (another venv)."""
    plain, _, alt = name.partition("@")
    plain, _, sets = plain.partition(":")
    lib, recipe, n, *suffix = plain.split("-")
    seeds, seed0 = int(n), int(suffix[0][1:]) if suffix else 0
    out = Path(tempfile.mkdtemp(prefix=f"tts_{name}_"))
    load_before = os.getloadavg()
    t_launch = time.time()
    env = dict(os.environ)
    if not warm_cache:
        env["JAX_COMPILATION_CACHE_DIR"] = ""  # real compilation, not cache hits
    python = alt_python if alt else sys.executable
    base = [python, str(Path(__file__).resolve()), "--worker", lib, "--recipe", recipe,
            "--budget", str(budget), "--stop-at", str(stop_at), "--t-launch", repr(t_launch)]
    if lib == "asp":
        dirs = [out]
        extra = [a for kv in sets.split(",") if kv for a in ("--set", kv)]
        args = ["--worker-out", str(out), "--seeds", str(seeds), "--seed", str(seed0)] + extra
        procs = [subprocess.Popen(base + args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)]
    else:
        dirs = [out / f"seed{s}" for s in range(seed0, seed0 + seeds)]
        for d in dirs:
            d.mkdir()
        procs = [subprocess.Popen(base + ["--worker-out", str(d), "--seed", str(s)], env=env,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for s, d in zip(range(seed0, seed0 + seeds), dirs)]
        # SB3's seeds stop together once their mean reaches stop_at (checked at every common evaluation)
        while any(p.poll() is None for p in procs):
            pts = curve([r for d in dirs for r in read_rows(d / "metrics.csv")], seeds)
            if stop_at > 0 and pts and pts[-1]["eval_success"] >= stop_at:
                for d in dirs:
                    (d / "stop").touch()
            time.sleep(1.0)
    errs = []
    for p in procs:
        _, err = p.communicate(timeout=budget + 600)
        if p.returncode:
            errs.append(err[-1500:])
    info = [json.loads((d / "worker.json").read_text()) for d in dirs if (d / "worker.json").exists()]
    rows = [r for d in dirs for r in read_rows(d / "metrics.csv")]
    pts = curve(rows, seeds)
    last = pts[-1] if pts else None
    reached_stop = bool(last and stop_at > 0 and last["eval_success"] >= stop_at)
    finished = lib == "asp" and info and not info[0].get("stopped_early")
    res = {"name": name, "library": lib, "recipe": recipe, "seeds": seeds, "first_seed": seed0, "python": python,
           "alt": bool(alt), "sets": f":{sets}" if sets else "",
           "budget_s": budget, "stop_at": stop_at,
           "process_wall_s": round(time.time() - t_launch, 2), "load_before": load_before,
           "load_after": os.getloadavg(), "evaluations": len(pts),
           "final_success": last["eval_success"] if last else None,
           "best_success": max((p["eval_success"] for p in pts), default=None),
           "hit_budget": not reached_stop and not finished,
           "to": {str(t): time_to(pts, t) for t in THRESHOLDS},
           "peak_rss_mib": round(sum(i["peak_rss_bytes"] for i in info) / 2**20, 1),
           "workers": info, "curve": pts, "errors": errs, "out": str(out)}
    if lib == "sb3":
        res["settings"] = sb3_settings(recipe)
    return res


def print_header() -> None:
    print(f"{'run':>14} {'evals':>5} {'final':>5} {'t->0.5 s':>8} {'t->0.8 s':>8} {'steps->0.8':>10} "
          f"{'RSS MiB':>8} {'budget?':>7} machine", flush=True)


def print_row(r: dict) -> None:
    t5, t8 = r["to"]["0.5"], r["to"]["0.8"]
    fmt = lambda x, s: format(x, s) if x is not None else "-"
    print(f"{r['name']:>14} {r['evaluations']:>5} {fmt(r['final_success'], '5.2f')} "
          f"{fmt(t5 and t5['wall_s'], '8.0f')} {fmt(t8 and t8['wall_s'], '8.0f')} "
          f"{fmt(t8 and t8['env_steps_per_seed'], '10.0f')} {fmt(r['peak_rss_mib'], '8.0f')} "
          f"{'hit' if r['hit_budget'] else '':>7} {r.get('machine', '')}", flush=True)


def merge(paths: list[Path], json_out: Path | None, plot_out: Path | None) -> None:
    """Combines the results of several race JSONs (runs made in separate invocations) into one table and
    plot; each result keeps its file's date and CPU (``machine``), so rows from different machines show."""
    results, sources = [], []
    for path in paths:
        try:
            d = json.loads(path.read_text())
            info, rs = d["info"], d["results"]
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise SystemExit(f"--merge {path}: not a bench_time_to_success JSON ({type(e).__name__}: {e})") from None
        sources.append({"file": str(path), "info": info})
        for r in rs:
            results.append({**r, "seeds": r.get("seeds", int(r["name"].split("-")[-1])),
                            "machine": f"{info['date'][:10]} {info['cpu']}"})
    print_header()
    for r in results:
        print_row(r)
    if json_out:
        json_out.parent.mkdir(parents=True, exist_ok=True)
        json_out.write_text(json.dumps({"merged_from": sources, "results": results}, indent=1))
    if plot_out:
        plot(results, plot_out)


LIBRARIES = {"asp": "asp_jax", "sb3": "SB3", "brax": "Brax"}


def plot(results: list[dict], path: Path,
         title: str = "UR3e sparse, HER: evaluation success against time and env steps") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4 + 0.12 * len(results)), sharey=True)
    several_machines = len({r.get("machine") for r in results}) > 1
    for r in results:
        if not r["curve"]:
            continue
        style = "-" if r["library"] == "asp" else "--"
        label = f"{LIBRARIES.get(r['library'], r['library'])} {r['recipe']}, {r['seeds']} seed(s)" + (
            f" (seed {r['first_seed']})" if r.get("first_seed") else "")
        if several_machines:
            label += f" ({r['machine']})"
        xs = [p["wall_time"] for p in r["curve"]]
        ys = [p["eval_success"] for p in r["curve"]]
        axes[0].plot(xs, ys, style, label=label)
        axes[1].plot([p["env_steps"] for p in r["curve"]], ys, style, label=label)
    for ax, xl in zip(axes, ("wall-clock seconds (launch to evaluation, compile included)", "env steps per seed")):
        ax.axhline(0.8, color="grey", lw=0.8, ls=":")
        ax.set_xlabel(xl)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("mean eval success (20 goals from home)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8, frameon=False)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.045 * ((len(labels) + 1) // 2), 1, 1))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", nargs="*", help="sb3|asp - thesis|fast - 1|5 (default: all eight)")
    p.add_argument("--budget", type=float, default=1800.0, help="seconds per run from launch (default 1800)")
    p.add_argument("--stop-at", type=float, default=0.8, help="stop a run at this mean eval success (0: never)")
    p.add_argument("--warm-cache", action="store_true", help="asp_jax: use the compilation cache")
    p.add_argument("--alt-python", help="the interpreter of runs named NAME@alt (another venv, e.g. another jax)")
    p.add_argument("--quick", action="store_true", help="smoke: sb3-thesis-1 and asp-fast-1, 120 s budget")
    p.add_argument("--json", type=Path)
    p.add_argument("--merge", nargs="+", type=Path, metavar="JSON",
                   help="no runs: combine the results of earlier --json files (one table, --plot, --json)")
    p.add_argument("--plot", type=Path)
    p.add_argument("--worker", choices=("asp", "sb3"), help=argparse.SUPPRESS)
    p.add_argument("--worker-out", type=Path, help=argparse.SUPPRESS)
    p.add_argument("--recipe", choices=tuple(CONFIGS), help=argparse.SUPPRESS)
    p.add_argument("--seeds", type=int, default=1, help=argparse.SUPPRESS)
    p.add_argument("--seed", type=int, default=0, help=argparse.SUPPRESS)
    p.add_argument("--t-launch", type=float, help=argparse.SUPPRESS)
    p.add_argument("--set", action="append", default=[], help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    if a.merge:
        return merge(a.merge, a.json, a.plot)
    if a.worker == "asp":
        return worker_asp(a.worker_out, a.recipe, a.seeds, a.budget, a.stop_at, a.t_launch, a.seed, a.set)
    if a.worker == "sb3":
        return worker_sb3(a.worker_out, a.recipe, a.seed, a.budget, a.stop_at, a.t_launch)
    runs = a.runs or [f"{lib}-{r}-{n}" for lib in ("sb3", "asp") for r in ("thesis", "fast") for n in (1, 5)]
    budget = 120.0 if a.quick and a.budget == 1800.0 else a.budget
    if a.quick and not a.runs:
        runs = ["sb3-thesis-1", "asp-fast-1"]
    for name in runs:
        if name.endswith("@alt") and not a.alt_python:
            raise SystemExit(f"--runs {name!r}: an @alt run needs --alt-python PATH")
        base_name, _, sets = name.removesuffix("@alt").partition(":")
        if sets and not base_name.startswith("asp-"):
            raise SystemExit(f"--runs {name!r}: KEY=VALUE overrides (after ':') apply to asp runs only")
        parts = base_name.split("-")
        seed_ok = len(parts) == 3 or (len(parts) == 4 and parts[2] == "1" and parts[3][:1] == "s"
                                      and parts[3][1:].isdigit())
        if not seed_ok or parts[0] not in ("sb3", "asp") or parts[1] not in CONFIGS or parts[2] not in ("1", "5"):
            raise SystemExit(f"--runs {name!r}: expected sb3|asp-thesis|fast|parallel-1|5[-sK], "
                             "e.g. asp-fast-5, asp-fast-1-s2")
    info = machine_info()
    print(json.dumps(info), flush=True)
    results = []
    print_header()
    for name in runs:
        r = run_one(name, budget, a.stop_at, a.warm_cache, a.alt_python)
        results.append(r)
        print_row(r)
        for e in r["errors"]:
            print("  worker error:", e[-400:])
        out = {"info": info, "results": results, "medians": medians(results), "loadavg_after": os.getloadavg()}
        if a.json:
            a.json.parent.mkdir(parents=True, exist_ok=True)
            a.json.write_text(json.dumps(out, indent=1))
    for m in medians(results):
        print(f"median over {m['runs']} runs of {m['side']}: " + ", ".join(
            f"to {t}: {'>' if v['bound'] else ''}{v['wall_s']:.0f} s" for t, v in m["to"].items()), flush=True)
    if a.plot:
        plot(results, a.plot)


def medians(results: list[dict]) -> list[dict]:
    """Per side (library-recipe-seeds) with 2+ runs: the median time to each threshold over its runs; a run
    that did not reach it counts as its budget, and a median at or above such a value is only a bound."""
    import numpy as np

    out = []
    key = lambda r: f"{r['library']}-{r['recipe']}-{r['seeds']}" + r.get("sets", "") + ("@alt" if r.get("alt") else "")
    for side in dict.fromkeys(map(key, results)):
        rs = [r for r in results if key(r) == side]
        if len(rs) < 2:
            continue
        to = {}
        for t in map(str, THRESHOLDS):
            vals = [(r["to"][t]["wall_s"], False) if r["to"][t] else (r["budget_s"], True) for r in rs]
            med = float(np.median([v for v, _ in vals]))
            to[t] = {"wall_s": med, "bound": any(cut and v <= med for v, cut in vals),
                     "per_run": [None if cut else v for v, cut in vals]}
        out.append({"side": side, "runs": len(rs), "to": to})
    return out


if __name__ == "__main__":
    main()
