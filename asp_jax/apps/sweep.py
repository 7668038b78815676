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

Ranking (``objective="final"``): mean evaluation success over the last ``rank_last`` evaluations (default 3),
ties broken by the mean over all evaluations.

Time to success (``objective="time"``, issue 17): each trial trains ``seeds_per_trial`` seeds (the same seeds
``train.seed ...`` for every trial, so trials differ only in their values) as its own program, and is ranked
by the wall-clock seconds, compilation included, until the mean evaluation success over its seeds first
reaches ``target``; trials that never reach it follow, ranked by their best mean. A trial stops at the
target (``stop_at_target``) or after ``budget_s`` seconds, through the host loop's ``progress_fn``.

Search spaces: ``thesis`` (Table 7.1), ``traced``, or a YAML file mapping config fields to ``{choice: [...]}``,
``{log: [low, high]}``, ``{uniform: [low, high]}`` or ``{int: [low, high]}`` (e.g.
``configs/sweeps/ur3e_fast_stage1.yaml``). ``grid=True`` runs every combination of a space of choices, in
order, instead of ``trials`` random samples. A YAML *list* of mappings names the trials one by one (fields a
trial leaves out keep the base config's value), e.g. one factor at a time against the base config.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import itertools
import math
import time
from dataclasses import dataclass
from pathlib import Path

import jax.numpy as jnp
import numpy as np

from asp_jax import config as C
from asp_jax import rundir, train
from asp_jax.apps import configs
from asp_jax.errors import RunError, UserError
from asp_jax.files import atomic_write_json, atomic_write_text, read_text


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


# what ``_set_traced`` can write into a trial's state (one program can vary these across trials)
TRACED_FIELDS = ("td3.actor_lr", "td3.expl_noise", "td3.train_freq", "ppo.ent_coef")
_KINDS = ("choice", "log", "uniform", "int")


def load_space(path: Path) -> tuple[Param, ...]:
    """A search space from YAML: ``field: {choice: [...]}`` or ``field: {log|uniform|int: [low, high]}``."""
    try:
        raw = C.yaml_load(read_text(path, "search space"))
    except Exception as e:  # noqa: BLE001  (yaml errors and unreadable files: one line)
        raise UserError(f"{path}: cannot read the search space: {str(e).splitlines()[0]}") from None
    if not isinstance(raw, dict) or not raw:
        raise UserError(f"{path}: a search space is a mapping of config fields to {{choice: [...]}} or "
                        f"{{log|uniform|int: [low, high]}}")
    known = {name for name, *_ in configs.field_docs()}
    out = []
    for field, spec in raw.items():
        if field not in known:
            raise UserError(f"{path}: {field!r} is not a config field (see 'asp-jax config --fields')")
        if not isinstance(spec, dict) or len(spec) != 1 or next(iter(spec)) not in _KINDS:
            raise UserError(f"{path}: {field}: expected one of {', '.join(f'{{{k}: ...}}' for k in _KINDS)}, "
                            f"got {spec!r}")
        kind, arg = next(iter(spec.items()))
        traced = field in TRACED_FIELDS
        if kind == "choice":
            if not isinstance(arg, list) or not arg:
                raise UserError(f"{path}: {field}: choice needs a non-empty list, got {arg!r}")
            out.append(Param(field, "choice", choices=tuple(arg), traced=traced))
        else:
            if not (isinstance(arg, list) and len(arg) == 2 and all(isinstance(a, (int, float)) for a in arg)
                    and arg[0] <= arg[1] and (kind != "log" or arg[0] > 0)):
                raise UserError(f"{path}: {field}: {kind} needs [low, high] with low <= high"
                                f"{' and low > 0' if kind == 'log' else ''}, got {arg!r}")
            out.append(Param(field, kind, float(arg[0]), float(arg[1]), traced=traced))
    return tuple(out)


def load_trial_list(path: Path) -> list[dict] | None:
    """A space file that is a YAML list of mappings (``- {td3.hidden: 128}``) names its trials explicitly
    (e.g. one factor at a time against a baseline); None for a space of ranges."""
    try:
        raw = C.yaml_load(read_text(path, "search space"))
    except Exception:  # noqa: BLE001  (load_space reports it)
        return None
    if not isinstance(raw, list):
        return None
    if not raw or not all(isinstance(t, dict) for t in raw):
        raise UserError(f"{path}: a list of trials must hold mappings of config fields to values")
    known = {name for name, *_ in configs.field_docs()}
    for i, t in enumerate(raw):
        bad = [f for f in t if f not in known]
        if bad:
            raise UserError(f"{path}: trial {i}: {bad[0]!r} is not a config field (see 'asp-jax config --fields')")
    return raw


def space_for(cfg: C.Config, name: str) -> tuple[Param, ...]:
    if name not in SPACES:
        if name.endswith((".yaml", ".yml")) or Path(name).is_file():
            return load_space(Path(name))
        raise UserError(f"--space {name!r}: expected one of {', '.join(SPACES)} or a YAML file")
    return tuple(p for p in SPACES[name] if not p.asp_only or cfg.curriculum.name == "asp")


def grid_trials(cfg: C.Config, space: tuple[Param, ...]) -> list[dict]:
    """Every combination of a space of choices (first field varies slowest), validated."""
    if any(p.kind != "choice" for p in space):
        raise UserError("--grid needs a space of choices only; "
                        f"not: {', '.join(p.field for p in space if p.kind != 'choice')}")
    out = [dict(zip([p.field for p in space], combo)) for combo in itertools.product(*[p.choices for p in space])]
    return _validated(cfg, out, "grid trial")


def _validated(cfg: C.Config, trials: list[dict], label: str) -> list[dict]:
    """``trials`` unchanged if each makes a valid config of ``cfg``; else one line naming the first that does not."""
    for i, values in enumerate(trials):
        try:
            cfg.replace(**values)
        except C.ConfigError as e:
            raise UserError(f"{label} {i}: {values} make an invalid config: {e}") from None
    return trials


def time_to(rows: list[dict], seeds: list[int], target: float, compile_s: float) -> tuple[float, int, int] | None:
    """(wall seconds incl. compilation, episode, mean env steps) at the first evaluation whose mean success over
    ``seeds`` reaches ``target``, or None."""
    by_ep: dict[int, list[dict]] = {}
    for r in rows:
        if r["seed"] in seeds:
            by_ep.setdefault(r["episode"], []).append(r)
    for ep in sorted(by_ep):
        rs = by_ep[ep]
        if len(rs) == len(seeds) and np.mean([r["eval_success"] for r in rs]) >= target:
            return round(compile_s + rs[0]["wall_time"], 2), ep, int(np.mean([r["env_steps"] for r in rs]))
    return None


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
    # the teacher's traced values (ASP: ppo.ent_coef into every Alice), one per trial
    teacher = prog.teacher.with_hyper(state.teacher, {"ppo.ent_coef": col("ppo.ent_coef", cfg.ppo.ent_coef)})
    return state.replace(teacher=teacher)


def run(cfg: C.Config, out_dir: Path, trials: int, space_name: str = "thesis", rng_seed: int = 0,
        rank_last: int = 3, progress: bool = True, grid: bool = False, seeds_per_trial: int = 1,
        objective: str = "final", target: float = 0.8, budget_s: float | None = None,
        stop_at_target: bool = False) -> dict:
    out_dir = Path(out_dir)
    if (out_dir / "trials.csv").exists():
        raise RunError(f"{out_dir}: already holds a sweep; use another --out")
    if objective not in ("final", "time"):
        raise UserError(f"--objective {objective!r}: expected final or time")
    if seeds_per_trial < 1:
        raise UserError(f"--seeds-per-trial {seeds_per_trial}: must be >= 1")
    if not 0.0 < target <= 1.0:
        raise UserError(f"--target {target}: must be in (0, 1]")
    if budget_s is not None and budget_s <= 0:
        raise UserError(f"--budget-s {budget_s}: must be > 0")
    listed = load_trial_list(Path(space_name)) if space_name not in SPACES else None
    space = () if listed is not None else space_for(cfg, space_name)
    if space_name == "thesis" and any(p.field == "td3.train_freq" for p in space):
        cfg = cfg.replace(**{"td3.train_freq_unit": "episode"})  # Table 7.1: [1-100] updates per episode
    if listed is not None:  # explicit trials: every field any trial sets, the base config's value elsewhere
        fields = list(dict.fromkeys(f for t in listed for f in t))
        base = C.to_dict(cfg)
        default = {f: base[f.split(".")[0]][f.split(".")[1]] if "." in f else base[f] for f in fields}
        values = _validated(cfg, [{f: t.get(f, default[f]) for f in fields} for t in listed], "trial")
        space = tuple(Param(f, "choice", choices=tuple(dict.fromkeys(v[f] for v in values))) for f in fields)
    else:
        values = grid_trials(cfg, space) if grid else sample_trials(cfg, space, trials, rng_seed)
    trials = len(values)
    own_program = objective == "time" or seeds_per_trial > 1
    if own_program:  # one program per trial: its wall-clock is its own, and its seeds are train.seed + j
        space = tuple(dataclasses.replace(p, traced=False) for p in space)
        groups = [[i] for i in range(trials)]
    else:
        groups = group_trials(space, values)
    out_dir.mkdir(parents=True, exist_ok=True)
    static = [p.field for p in space if not p.traced]
    def publish(results: list[dict], complete: bool) -> dict:
        """trials.csv, best.yaml and sweep.json of the trials done so far (after every group, so a
        stopped sweep keeps its finished trials)."""
        results = sorted(results, key=lambda r: r["trial"])
        if objective == "time":
            key = lambda r: (math.isnan(r["time_to_target_s"]), r["time_to_target_s"] if not math.isnan(
                r["time_to_target_s"]) else -r["best_eval_success"], r["trial"])
        else:
            key = lambda r: (-r["rank_score"], -r["mean_eval_success"], r["trial"])
        ranked = sorted(results, key=key)
        best = ranked[0]
        best_cfg = cfg.replace(**{p.field: best[p.field] for p in space}, **{"train.seed": best["seed"]})
        fields = ["trial", "seed", "group", *[p.field for p in space], "final_eval_success", "best_eval_success",
                  "rank_score", "mean_eval_success", "episodes", "compile_seconds", "time_to_target_s",
                  "episodes_to_target", "env_steps_to_target"]
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(results)
        atomic_write_text(out_dir / "trials.csv", buf.getvalue())
        if objective == "time":
            t_best = best["time_to_target_s"]
            score = (f"{t_best:.0f} s to mean eval success {target}" if not math.isnan(t_best)
                     else f"never reached {target}; best {best['best_eval_success']:.3f}")
        else:
            score = f"eval success {best['rank_score']:.3f} (mean of the last {rank_last} evaluations)"
        header = f"# best of {trials} trials ({space_name} space) of {cfg.name}: trial {best['trial']}, {score}\n"
        atomic_write_text(out_dir / "best.yaml", header + C.dump(best_cfg))
        summary = {"config": cfg.name, "trials": trials, "space": [p.describe() for p in space], "groups": groups,
                   "objective": objective, "target": target, "seeds_per_trial": seeds_per_trial, "budget_s": budget_s,
                   "grid": grid, "complete": complete, "trials_done": len(results), "results": results,
                   "ranking": [r["trial"] for r in ranked], "best": best,
                   "best_config": str(out_dir / "best.yaml"), "columns": fields}
        atomic_write_json(out_dir / "sweep.json", summary)
        return summary

    results = []
    for g, idx in enumerate(groups):
        first = values[idx[0]]
        n_seeds = seeds_per_trial if own_program else len(idx)
        gcfg = cfg.replace(**{f: first[f] for f in static}, **{"train.seeds": n_seeds, "name": f"{cfg.name}-g{g}"})
        seeds = [cfg.train.seed + j for j in range(n_seeds)] if own_program else [cfg.train.seed + i for i in idx]
        if progress:
            print(f"sweep: group {g + 1}/{len(groups)}: trials {idx} ({', '.join(f'{f}={first[f]}' for f in static)})")
        t0 = time.perf_counter()

        def stop(info, t0=t0):
            if budget_s is not None and time.perf_counter() - t0 >= budget_s:
                return False
            if stop_at_target and float(np.mean(info["eval_success"])) >= target:
                return False
            return None

        summary = train.run_group(gcfg, out_dir / f"group_{g}", seeds,
                                  init_hook=None if own_program else
                                  (lambda st, prog, idx=idx: _set_traced(st, prog, [values[i] for i in idx])),
                                  traced_train_freq=any(p.field == "td3.train_freq" and p.traced for p in space),
                                  progress_fn=train.chain(train.BAR if progress else None, stop))
        atomic_write_json(out_dir / f"group_{g}" / "trials.json",
                          [{"trial": i, "seeds": seeds if own_program else [cfg.train.seed + i], **values[i]}
                           for i in idx])
        rows = rundir.read_rows(out_dir / f"group_{g}")
        for i in idx:
            mine = seeds if own_program else [cfg.train.seed + i]
            by_ep: dict[int, list[float]] = {}
            for r in rows:
                if r["seed"] in mine:
                    by_ep.setdefault(r["episode"], []).append(r["eval_success"])
            ev = [float(np.mean(by_ep[e])) for e in sorted(by_ep)]
            reached = time_to(rows, mine, target, summary["compile_seconds"])
            results.append({"trial": i, "seed": mine[0], "group": g, **values[i],
                            "final_eval_success": ev[-1], "best_eval_success": max(ev),
                            "rank_score": float(np.mean(ev[-rank_last:])), "mean_eval_success": float(np.mean(ev)),
                            "episodes": sorted(by_ep)[-1], "compile_seconds": summary["compile_seconds"],
                            "time_to_target_s": reached[0] if reached else math.nan,
                            "episodes_to_target": reached[1] if reached else math.nan,
                            "env_steps_to_target": reached[2] if reached else math.nan})
        if g + 1 < len(groups):
            publish(results, complete=False)
    return publish(results, complete=True)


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
