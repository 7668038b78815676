"""Random hyperparameter search (thesis §7.1): ``asp-jax sweep CONFIG --trials N``.

The thesis ran ~30 trials per experiment over the ranges of Table 7.1, then repeated the best with 5
seeds. Here trial ``i`` is ``CONFIG`` with sampled values and seed ``train.seed + i``. Trials whose static
(shape-fixing) values agree — hidden sizes, batch size, time limits — form one group and train as one
compiled program, vmapped over trials exactly like seeds; the traced values (learning rate, noise,
entropy coefficient, train frequency) are written into each trial's state after ``init``. Groups run one
after another.

Output directory::

    trials.csv     one row per trial: trial, seed, group, sampled values, final / best / mean eval success
    best.yaml      CONFIG with the best trial's values (and its seed), ready for ``asp-jax train``
    group_<k>/     the trainer's run directory of group k (metrics.csv: column ``seed`` = trial seed;
                   trials.json: each trial's values, since config.yaml holds only the shared ones)
    sweep.json     the search space, the trials and the ranking

Ranking: mean evaluation success over the last ``rank_last`` evaluations (default 3), ties broken by the
mean over all evaluations.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import jax.numpy as jnp
import numpy as np

from asp_jax import config as C
from asp_jax import rundir, train
from asp_jax.errors import RunError, UserError
from asp_jax.files import atomic_write_json, atomic_write_text


@dataclass(frozen=True)
class Param:
    field: str  # dotted config field
    kind: str  # "log" (log-uniform), "uniform", "int" (uniform integer), "choice"
    low: float = 0.0
    high: float = 0.0
    choices: tuple = ()
    traced: bool = False  # lives in the training state (one program can vary it across trials)
    asp_only: bool = False  # Alice's parameters: only searched for curriculum asp

    def sample(self, rng: np.random.Generator):
        if self.kind == "log":
            return float(math.exp(rng.uniform(math.log(self.low), math.log(self.high))))
        if self.kind == "uniform":
            return float(rng.uniform(self.low, self.high))
        if self.kind == "int":
            return int(rng.integers(int(self.low), int(self.high) + 1))
        return self.choices[int(rng.integers(len(self.choices)))]

    def describe(self) -> str:
        if self.kind == "choice":
            return f"{self.field} in {list(self.choices)}"
        return f"{self.field} ~ {self.kind}[{self.low:g}, {self.high:g}]"


# Table 7.1 (thesis): the ranges of the random search for the UR3e experiments.
TABLE_7_1 = (
    Param("td3.actor_lr", "log", 5e-5, 1e-3, traced=True),
    Param("td3.expl_noise", "uniform", 0.1, 0.4, traced=True),
    Param("td3.train_freq", "int", 1, 100, traced=True),
    Param("ppo.ent_coef", "uniform", 0.0, 0.001, traced=True, asp_only=True),
    Param("td3.batch_size", "choice", choices=(32, 64, 128)),
    Param("td3.hidden", "choice", choices=(128, 256, 512)),
    Param("td3.max_steps", "choice", choices=(150, 200)),
    Param("ppo.max_steps", "choice", choices=(100, 150, 200), asp_only=True),
)
SPACES = {
    "thesis": TABLE_7_1,  # every range of Table 7.1
    "traced": tuple(p for p in TABLE_7_1 if p.traced),  # only what one program can vary: a single group
}


def space_for(cfg: C.Config, name: str) -> tuple[Param, ...]:
    if name not in SPACES:
        raise UserError(f"--space {name!r}: expected one of {', '.join(SPACES)}")
    return tuple(p for p in SPACES[name] if not p.asp_only or cfg.curriculum.name == "asp")


def sample_trials(cfg: C.Config, space: tuple[Param, ...], trials: int, rng_seed: int) -> list[dict]:
    """``trials`` dicts of sampled values (validated against the config rules)."""
    rng = np.random.default_rng(rng_seed)
    out = []
    for i in range(trials):
        values = {p.field: p.sample(rng) for p in space}
        try:
            cfg.replace(**values)
        except C.ConfigError as e:
            raise UserError(f"trial {i}: sampled values make an invalid config: {e}") from None
        out.append(values)
    return out


def group_trials(space: tuple[Param, ...], trials: list[dict]) -> list[list[int]]:
    """Trial indices grouped by their static values (first appearance order)."""
    static = [p.field for p in space if not p.traced]
    groups: dict[tuple, list[int]] = {}
    for i, v in enumerate(trials):
        groups.setdefault(tuple(v[f] for f in static), []).append(i)
    return list(groups.values())


def _set_traced(state, prog, values: list[dict]):
    """Writes each trial's traced values into its slice of the vmapped state."""
    def col(field, default):
        return jnp.asarray([v.get(field, default) for v in values], jnp.float32)

    cfg = prog.cfg
    bob = state.bob.replace(hyper=state.bob.hyper.replace(
        actor_lr=col("td3.actor_lr", cfg.td3.actor_lr), expl_noise=col("td3.expl_noise", cfg.td3.expl_noise)))
    state = state.replace(bob=bob, train_freq=col("td3.train_freq", cfg.td3.train_freq))
    if state.alice is not None:
        ent = col("ppo.ent_coef", cfg.ppo.ent_coef)  # [T]; Alices carry a [num_alices] axis after the trial axis
        hyper = state.alice.hyper.replace(ent_coef=jnp.broadcast_to(ent[:, None], state.alice.hyper.ent_coef.shape))
        state = state.replace(alice=state.alice.replace(hyper=hyper))
    return state


def run(cfg: C.Config, out_dir: Path, trials: int, space_name: str = "thesis", rng_seed: int = 0,
        rank_last: int = 3, progress: bool = True) -> dict:
    out_dir = Path(out_dir)
    if (out_dir / "trials.csv").exists():
        raise RunError(f"{out_dir}: already holds a sweep; use another --out")
    if cfg.curriculum.name == "none":
        raise UserError("sweep needs a curriculum run (random, asp or her), not curriculum none")
    space = space_for(cfg, space_name)
    if any(p.field == "td3.train_freq" for p in space):
        cfg = cfg.replace(**{"td3.train_freq_unit": "episode"})  # Table 7.1: [1-100] updates per episode
    values = sample_trials(cfg, space, trials, rng_seed)
    groups = group_trials(space, values)
    out_dir.mkdir(parents=True, exist_ok=True)
    static = [p.field for p in space if not p.traced]
    results = []
    for g, idx in enumerate(groups):
        first = values[idx[0]]
        gcfg = cfg.replace(**{f: first[f] for f in static}, **{"train.seeds": len(idx), "name": f"{cfg.name}-g{g}"})
        seeds = [cfg.train.seed + i for i in idx]
        if progress:
            print(f"sweep: group {g + 1}/{len(groups)}: trials {idx} ({', '.join(f'{f}={first[f]}' for f in static)})")
        train.run(gcfg, out_dir / f"group_{g}", progress=progress, plots=False,
                  seeds=seeds, init_hook=lambda st, prog, idx=idx: _set_traced(st, prog, [values[i] for i in idx]),
                  traced_train_freq=any(p.field == "td3.train_freq" and p.traced for p in space))
        atomic_write_json(out_dir / f"group_{g}" / "trials.json",
                          [{"trial": i, "seed": cfg.train.seed + i, **values[i]} for i in idx])
        rows = rundir.read_rows(out_dir / f"group_{g}")
        for i in idx:
            ev = [r["eval_success"] for r in rows if r["seed"] == cfg.train.seed + i]
            results.append({"trial": i, "seed": cfg.train.seed + i, "group": g, **values[i],
                             "final_eval_success": ev[-1], "best_eval_success": max(ev),
                             "rank_score": float(np.mean(ev[-rank_last:])), "mean_eval_success": float(np.mean(ev))})
    results.sort(key=lambda r: r["trial"])
    ranked = sorted(results, key=lambda r: (-r["rank_score"], -r["mean_eval_success"], r["trial"]))
    best = ranked[0]
    best_cfg = cfg.replace(**{p.field: best[p.field] for p in space}, **{"train.seed": best["seed"]})
    fields = ["trial", "seed", "group", *[p.field for p in space], "final_eval_success", "best_eval_success",
              "rank_score", "mean_eval_success"]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
    w.writeheader()
    w.writerows(results)
    atomic_write_text(out_dir / "trials.csv", buf.getvalue())
    header = (f"# best of {trials} trials ({space_name} space) of {cfg.name}: trial {best['trial']}, "
              f"eval success {best['rank_score']:.3f} (mean of the last {rank_last} evaluations)\n")
    atomic_write_text(out_dir / "best.yaml", header + C.dump(best_cfg))
    summary = {"config": cfg.name, "trials": trials, "space": [p.describe() for p in space], "groups": groups,
               "results": results, "ranking": [r["trial"] for r in ranked], "best": best,
               "best_config": str(out_dir / "best.yaml"), "columns": fields}
    atomic_write_json(out_dir / "sweep.json", summary)
    return summary


def print_ranking(summary: dict, top: int = 10) -> None:
    from rich.console import Console
    from rich.table import Table

    by_trial = {r["trial"]: r for r in summary["results"]}
    t = Table(title=f"sweep of {summary['config']}: {summary['trials']} trials in {len(summary['groups'])} programs")
    cols = summary["columns"]
    for c in cols:
        t.add_column(c.replace("td3.", "").replace("ppo.", "alice_"))
    for i in summary["ranking"][:top]:
        t.add_row(*[_fmt(by_trial[i][c]) for c in cols])
    Console().print(t)
    print(f"best config: {summary['best_config']}")


def _fmt(v) -> str:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return str(v)
    return f"{f:.4g}"
