"""Figures of training runs (SPEC §4 outputs; thesis Figs 6.2, 6.3, 7.1-7.3, 7.7, 7.8).

Reads only a run directory's files (``config.yaml``, ``metrics.csv``, ``curriculum/goals_*.npz``, their
layout from ``asp_jax.rundir``), never the trainer, so it works on finished, running and copied runs alike:

- success curves: evaluation success (20 goals from home, deterministic Bob) against episodes per seed
  and against Bob's env steps per seed; Bob's training success; Alice's episode length (ASP runs).
  Each curve is the mean over seeds of per-seed moving averages over 5 evaluations (centred; the
  thesis smooths over 5), the band ±1 std over seeds (population std, 0 for one seed), the raw
  per-evaluation mean drawn faintly behind.
- the coverage of the target goal space by each evaluation period's training goals (``goal_coverage``,
  ``asp_jax.diversity``) against Bob's env steps, for runs that logged it.
- the curriculum (Figs 6.3, 7.3, 7.7): the goals Alice proposed, green where Bob reached them and red
  where he did not, in frames of 1000 episodes; 1-D goals as goal against episode, 2-D goals one panel
  per frame, 3-D goals a top (x-y) and a side (x-z) view per frame.

Several run directories on one figure compare experiments; each keeps its colour across figures.
"""

from __future__ import annotations

import math
import re
import textwrap
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter

from asp_jax.apps import stats
from asp_jax.apps.runfiles import read_config_dict, read_curriculum, read_metrics_table, table_columns, without_seed_ids

SMOOTH = 5  # evaluations in the moving average (thesis)
REACHED, MISSED = "#1a9641", "#d7191c"
DPI = 120


@dataclass
class Run:
    """One run directory, its metrics pivoted to ``table[column]``: [S seeds, N evaluations]."""

    path: Path
    label: str
    name: str
    env: str
    dim: int | None
    reward: str | None
    curriculum: str
    eval_goals: int | None
    seeds: np.ndarray  # [S] seed ids as written in metrics.csv
    episodes: np.ndarray  # [N] episodes per seed at each evaluation
    table: dict[str, np.ndarray] = field(default_factory=dict)
    config: dict = field(default_factory=dict)  # config.yaml as saved
    parts: list[Path] = field(default_factory=list)  # run directories merged into this one (--seed-ids)

    @property
    def n_seeds(self) -> int:
        return len(self.seeds)

    def legend(self) -> str:
        return f"{self.label} (n={self.n_seeds} seed{'s' if self.n_seeds != 1 else ''})"


# ---------------------------------------------------------------------------------------------------
# Loading


def load_run(path: str | Path, label: str | None = None) -> Run:
    path = Path(path)
    if not path.is_dir():
        raise FileNotFoundError(f"{path}: run directory does not exist")
    cols = read_metrics_table(path)
    cfg = read_config_dict(path)
    seeds = np.unique(cols["seed"][np.isfinite(cols["seed"])])
    episodes = np.unique(cols["episode"][np.isfinite(cols["episode"])])
    si = np.searchsorted(seeds, cols["seed"])
    ei = np.searchsorted(episodes, cols["episode"])
    ok = np.isfinite(cols["seed"]) & np.isfinite(cols["episode"])
    table = {}
    for c, v in cols.items():
        t = np.full((len(seeds), len(episodes)), np.nan)
        t[si[ok], ei[ok]] = v[ok]  # a repeated (seed, episode) row, e.g. after a resume: the last one wins
        table[c] = t
    env, cur, tr = cfg.get("env", {}) or {}, cfg.get("curriculum", {}) or {}, cfg.get("train", {}) or {}
    name = str(cfg.get("name") or path.name)
    return Run(path=path, label=label or name, name=name, env=str(env.get("name", "?")),
               dim=env.get("dim"), reward=env.get("reward"), curriculum=str(cur.get("name", "?")),
               eval_goals=tr.get("eval_goals"), seeds=seeds, episodes=episodes, table=table, config=cfg,
               parts=[path])


def merge_runs(runs: list[Run]) -> Run:
    """One run from run directories of the same config that trained different seeds (``--seed-ids``):
    their seeds side by side on the union of their evaluation episodes. Refuses overlapping seeds."""
    seeds = np.concatenate([r.seeds for r in runs])
    if len(np.unique(seeds)) != len(seeds):
        raise ValueError(f"runs {[str(r.path) for r in runs]} of one config repeat seeds {seeds.tolist()}")
    episodes = np.unique(np.concatenate([r.episodes for r in runs]))
    table = {}
    for c in sorted({c for r in runs for c in r.table}):
        t = np.full((len(seeds), len(episodes)), np.nan)
        row = 0
        for r in runs:
            if c in r.table:
                t[row:row + r.n_seeds, np.searchsorted(episodes, r.episodes)] = r.table[c]
            row += r.n_seeds
        table[c] = t
    order = np.argsort(seeds)
    first = runs[0]
    return Run(path=first.path, label=first.label, name=first.name, env=first.env, dim=first.dim,
               reward=first.reward, curriculum=first.curriculum, eval_goals=first.eval_goals, seeds=seeds[order],
               episodes=episodes, table={c: t[order] for c, t in table.items()}, config=first.config,
               parts=[p for r in runs for p in r.parts])


def load_runs(run_dirs: list[Path]) -> list[Run]:
    """Loads runs with distinct legend labels: the config name, then the folder when names repeat. Run
    directories of one config that trained different seed subsets (``train.seed_ids``) become one run."""
    loaded = [load_run(p) for p in run_dirs]
    groups: dict[str, list[Run]] = {}
    for r in loaded:
        key = repr(sorted(without_seed_ids(r.config).items())) if (r.config.get("train") or {}).get("seed_ids") \
            else f"#{id(r)}"
        groups.setdefault(key, []).append(r)
    runs = [g[0] if len(g) == 1 else merge_runs(g) for g in groups.values()]
    names = [r.name for r in runs]
    for r in runs:
        if names.count(r.name) > 1:
            r.label = f"{r.name} [{r.path.name}]"
    labels = [r.label for r in runs]
    for i, r in enumerate(runs):
        if labels.count(r.label) > 1:
            r.label = f"{r.label} #{i + 1}"
    return runs


# ---------------------------------------------------------------------------------------------------
# Curves


def moving_average(y: np.ndarray, window: int = SMOOTH) -> np.ndarray:
    """Centred NaN-aware moving average along the last axis; windows shrink at the ends."""
    y = np.asarray(y, dtype=np.float64)
    ok = np.isfinite(y)
    pad = [(0, 0)] * (y.ndim - 1) + [(1, 0)]
    csum = np.cumsum(np.pad(np.where(ok, y, 0.0), pad), axis=-1)
    ccnt = np.cumsum(np.pad(ok.astype(np.float64), pad), axis=-1)
    n = y.shape[-1]
    lo = np.clip(np.arange(n) - window // 2, 0, n)
    hi = np.clip(np.arange(n) + (window - 1 - window // 2) + 1, 0, n)
    cnt = ccnt[..., hi] - ccnt[..., lo]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(cnt > 0, (csum[..., hi] - csum[..., lo]) / cnt, np.nan)


def _nanstats(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns stay NaN
        return np.nanmean(t, axis=0), np.nanstd(t, axis=0)


def _human(v: float, _pos=None) -> str:
    for div, suffix in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if abs(v) >= div:
            return f"{v / div:.3g}{suffix}"
    return f"{v:.3g}"


def _colour(i: int) -> str:
    return f"C{i % 10}"


def _dashes(i: int) -> str:
    """Line style of the i-th run: past matplotlib's 10 colours the colours repeat, dash-dotted then dotted
    (never dashed: a dashed line in a run's colour is its ``extra`` column)."""
    return ("-", "-.", ":")[(i // 10) % 3]


def _env_text(runs: list[Run]) -> str:
    envs = sorted({r.env + (f" {r.dim}-D" if r.env == "pointmass" and r.dim else "")
                   + (f", {r.reward} reward" if r.reward else "") for r in runs})
    return "; ".join(envs)


def _curve_figure(runs: list[Run], column: str, out: Path, *, title: str, ylabel: str,
                  x: str = "episode", unit_interval: bool = False, extra: str | None = None,
                  extra_label: str = "") -> Path | None:
    """Mean ± std over seeds of ``column`` for every run with data; None when no run has any."""
    have = [(i, r) for i, r in enumerate(runs) if column in r.table and np.isfinite(r.table[column]).any()]
    if not have:
        return None
    fig = Figure(figsize=(8.5, 5.2), layout="constrained")
    ax = fig.add_subplot()
    for i, r in have:
        c = _colour(i)
        xs = r.episodes if x == "episode" else _nanstats(r.table["env_steps"])[0]
        raw_mean, _ = _nanstats(r.table[column])
        sm_mean, sm_std = _nanstats(moving_average(r.table[column]))
        keep = np.isfinite(xs) & np.isfinite(sm_mean)
        if not keep.any():
            continue
        xs, raw_mean, sm_mean, sm_std = xs[keep], raw_mean[keep], sm_mean[keep], sm_std[keep]
        lo, hi = sm_mean - sm_std, sm_mean + sm_std
        if unit_interval:
            lo, hi = np.clip(lo, 0, 1), np.clip(hi, 0, 1)
        ax.plot(xs, raw_mean, color=c, alpha=0.3, lw=0.8, marker=".", ms=4, zorder=1)
        ax.fill_between(xs, lo, hi, color=c, alpha=0.18, lw=0, zorder=2)
        ax.plot(xs, sm_mean, color=c, ls=_dashes(i), lw=2.2, marker="o" if len(xs) < 3 else None,
                label=r.legend(), zorder=3)
        if extra is not None and np.isfinite(r.table[extra]).any():
            ex = moving_average(r.table[extra])
            ax.plot(xs, _nanstats(ex)[0][keep], color=c, lw=1.5, ls="--", zorder=3)
    handles, _ = ax.get_legend_handles_labels()
    handles += [Line2D([], [], color="0.4", alpha=0.35, lw=0.8, marker=".", label="raw mean per evaluation"),
                Patch(color="0.4", alpha=0.25, label="±1 std over seeds")]
    if extra is not None:
        handles.append(Line2D([], [], color="0.4", lw=1.5, ls="--", label=extra_label))
    if len(have) > 6:  # many runs: the legend goes beside the axes, where it hides no curve
        fig.set_figwidth(12)
        ax.legend(handles=handles, fontsize=8.5, loc="upper left", bbox_to_anchor=(1.01, 1), framealpha=0.85)
    else:
        ax.legend(handles=handles, fontsize=8.5, loc="best", framealpha=0.85)
    fig.suptitle(title, fontsize=13)
    ax.set_title(f"{_env_text(runs)} — mean over seeds of a moving average over {SMOOTH} evaluations",
                 fontsize=9, color="0.3")
    ax.set_xlabel("episodes per seed" if x == "episode"
                  else "Bob's environment steps per seed (mean over seeds)")
    ax.set_ylabel(ylabel)
    ax.xaxis.set_major_formatter(FuncFormatter(_human))
    if unit_interval:
        ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    fig.savefig(out, dpi=DPI)
    return out


# ---------------------------------------------------------------------------------------------------
# Curriculum


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", text).strip("_") or "run"


def _limits(v: np.ndarray) -> tuple[float, float]:
    lo, hi = float(np.min(v)), float(np.max(v))
    pad = 0.06 * max(hi - lo, 1e-3)
    return lo - pad, hi + pad


def _scatter(ax, pts: np.ndarray, ok: np.ndarray, rng: np.random.Generator, max_points: int) -> None:
    if len(pts) > max_points:
        keep = np.sort(rng.choice(len(pts), max_points, replace=False))
        pts, ok = pts[keep], ok[keep]
    ax.scatter(pts[ok, 0], pts[ok, 1], s=9, c=REACHED, marker="o", alpha=0.55, lw=0)
    ax.scatter(pts[~ok, 0], pts[~ok, 1], s=12, c=MISSED, marker="x", alpha=0.7, lw=0.9)


def curriculum_figure(run: Run, out: Path, *, seed_index: int = 0, frame_episodes: int = 1000,
                      max_frames: int = 8, max_points: int = 3000) -> Path | None:
    """Alice's goals of one seed, coloured by Bob's success; None when the run has no Alice goals."""
    cur = read_curriculum(run.path)
    if cur is None:
        return None
    n_seeds = cur["goal"].shape[0]
    s = min(seed_index, n_seeds - 1)
    mask = cur["from_alice"][s].astype(bool)
    if not mask.any():
        return None
    ep, goal, ok = cur["episode"][mask], cur["goal"][s][mask].astype(np.float64), cur["success"][s][mask]
    ok = ok.astype(bool)
    d = goal.shape[-1]
    if d > 3:
        warnings.warn(f"{run.path}: {d}-D goals; drawing the first 3 coordinates", stacklevel=2)
        goal, d = goal[:, :3], 3
    unit = " (m)" if run.env == "ur3e" else ""
    rng = np.random.default_rng(0)
    seed_id = int(run.seeds[s]) if s < run.n_seeds else s
    head = (f"Curriculum of {run.label}: goals proposed by Alice, seed {seed_id} ({s + 1} of {n_seeds})\n"
            f"green o: Bob reached the goal, red x: he did not — {_env_text([run])}")
    legend = [Line2D([], [], color=REACHED, marker="o", ls="", label="reached by Bob"),
              Line2D([], [], color=MISSED, marker="x", ls="", label="not reached")]
    if d == 1:
        fig = Figure(figsize=(9, 4.8), layout="constrained")
        ax = fig.add_subplot()
        _scatter(ax, np.stack([ep, goal[:, 0]], 1), ok, rng, max(max_points, 20000))
        ax.set_xlabel("episode (per seed)")
        ax.set_ylabel(f"goal position{unit}")
        ax.xaxis.set_major_formatter(FuncFormatter(_human))
        ax.grid(alpha=0.3)
        fig.legend(handles=legend, loc="outside lower center", ncol=2, fontsize=9)
        ax.set_title(f"{int(ok.sum())}/{len(ok)} reached ({100 * ok.mean():.0f}%)", fontsize=9, color="0.3")
        fig.suptitle(head, fontsize=11)
        fig.savefig(out, dpi=DPI)
        return out
    frame = ep // frame_episodes
    present = np.unique(frame)
    shown = present[np.unique(np.round(np.linspace(0, len(present) - 1, min(max_frames, len(present))))
                            .astype(int))]
    views = [(0, 1, "top view")] if d == 2 else [(0, 1, "top view (x-y)"), (0, 2, "side view (x-z)")]
    names = "xyz"
    lims = [_limits(goal[:, i]) for i in range(d)]
    span = [hi - lo for lo, hi in lims]
    nblock = math.ceil(len(shown) / 4)
    ncol = math.ceil(len(shown) / nblock)  # balanced rows: 5 frames are 3 + 2, not 4 + 1
    # equal-aspect panels: each row's height follows its view's vertical span, so nothing is squashed
    ratios = [float(np.clip(span[b] / span[a], 0.3, 3.0)) for a, b, _ in views] * nblock
    width = max(3.2 * ncol + 0.4, 7.0)  # wide enough for the title and the legend with one frame
    fig = Figure(figsize=(width, 3.2 * sum(ratios) + 0.6 * len(ratios) + 1.4), layout="constrained")
    axes = fig.subplots(len(ratios), ncol, squeeze=False, gridspec_kw={"height_ratios": ratios})
    for ax in axes.flat:
        ax.set_visible(False)
    for k, f in enumerate(shown):
        sel = frame == f
        e0, e1 = int(f * frame_episodes), int(f * frame_episodes + frame_episodes - 1)
        e1 = min(e1, int(ep[sel].max())) if f == present[-1] else e1
        for v, (a, b, vname) in enumerate(views):
            ax = axes[(k // ncol) * len(views) + v, k % ncol]
            ax.set_visible(True)
            _scatter(ax, goal[sel][:, [a, b]], ok[sel], rng, max_points)
            ax.plot([0], [0], "k+", ms=9, mew=1.5)
            ax.set_xlim(*lims[a])
            ax.set_ylim(*lims[b])
            ax.set_aspect("equal", adjustable="box")
            ax.set_xlabel(names[a] + unit, fontsize=8)
            ax.set_ylabel(names[b] + unit, fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
            if v == 0:
                n, r = int(sel.sum()), int(ok[sel].sum())
                ax.set_title(f"({chr(97 + k)}) episodes {e0}–{e1}\n{r}/{n} reached ({100 * r / n:.0f}%)"
                             + (f" — {vname}" if d == 3 else ""), fontsize=8.5)
            else:
                ax.set_title(vname, fontsize=8)
    legend.append(Line2D([], [], color="k", marker="+", ls="", label="origin"))
    fig.legend(handles=legend, loc="outside lower center", ncol=3, fontsize=9)
    head = "\n".join(textwrap.wrap(head, width=int(width * 11)))
    fig.suptitle(head + f"\nframes of {frame_episodes} episodes: {len(shown)} of {len(present)} shown",
                 fontsize=10.5)
    fig.savefig(out, dpi=DPI)
    return out


# ---------------------------------------------------------------------------------------------------
# Entry points


def plot_runs(run_dirs: list[Path], out_dir: Path, *, curriculum_seed: int = 0,
              frame_episodes: int = 1000, max_frames: int = 8) -> list[Path]:
    """Writes the PNG figures of one or several runs (compared on shared axes) into ``out_dir``.

    Returns the paths written. Figures without data in any run (e.g. Alice's episode length when no
    run is ASP) are not written.
    """
    if not run_dirs:
        raise ValueError("plot_runs: no run directories given")
    runs = load_runs([Path(p) for p in run_dirs])
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    goals = {r.eval_goals for r in runs}
    n_goals = f"{goals.pop()} goals" if len(goals) == 1 and None not in goals else "goals"
    eval_title = (f"Evaluation success rate ({n_goals} from the target goal space, from home, "
                  "deterministic Bob)")
    written = [
        _curve_figure(runs, "eval_success", out_dir / "eval_success_vs_episodes.png", title=eval_title,
                      ylabel="success rate (fraction of goals reached)", unit_interval=True),
        _curve_figure(runs, "eval_success", out_dir / "eval_success_vs_env_steps.png", title=eval_title,
                      ylabel="success rate (fraction of goals reached)", x="env_steps", unit_interval=True),
        _curve_figure(runs, "train_success", out_dir / "train_success.png",
                      title="Bob's training success (goals he trained on since the previous evaluation)",
                      ylabel="success rate on training goals", unit_interval=True),
        _curve_figure([r for r in runs if r.curriculum == "asp"] or [], "alice_ep_len",
                      out_dir / "alice_episode_length.png",
                      title="Alice's episode length (asymmetric self-play runs)",
                      ylabel="Alice's mean episode length (env steps)", extra="alice_window",
                      extra_label="Alice's time limit (window, mean over slots)"),
        _curve_figure(runs, "goal_coverage", out_dir / "goal_coverage.png", x="env_steps", unit_interval=True,
                      title="Coverage of the target goal space by Bob's training goals (each evaluation period)",
                      ylabel="share of the grid's target cells holding a goal"),
        _curve_figure(runs, "goal_entropy", out_dir / "goal_entropy.png", x="env_steps",
                      title="Entropy of Bob's training goals over the target cells (each evaluation period)",
                      ylabel="entropy of the goals' histogram (nats)"),
    ]
    for sub, what in (("hard", "the hard subspace"), ("easy", "the rest of the goal space")):  # tasks with one
        written.append(_curve_figure(runs, f"eval_success_{sub}", out_dir / f"eval_success_{sub}.png",
                                     title=f"Evaluation success on {what} (the task's fixed goals, from home)",
                                     ylabel="success rate (fraction of those goals reached)", unit_interval=True))
    for r in runs:
        written.append(curriculum_figure(r, out_dir / f"curriculum_{_slug(r.label)}.png",
                                         seed_index=curriculum_seed, frame_episodes=frame_episodes,
                                         max_frames=max_frames))
    return [p for p in written if p is not None]


def summary_table(run_dirs: list[Path], at_episodes: tuple[int, ...] = (), column: str = "eval_success") -> list[dict]:
    """Per run (run directories of one config that trained different seeds count as one run): the
    ``metrics.csv`` ``column`` (evaluation success by default) mean/std over seeds at each seed's last row
    with a finite value; and for each ``E`` of ``at_episodes`` the per-seed value at episode ``E``
    (``at[E]``: ``values``, ``mean``, ``std`` over the seeds that reached it, Bob's mean ``env_steps`` per
    seed there), so runs of unequal length compare at equal length."""
    if column not in table_columns():
        raise ValueError(f"{column!r} is not a metrics.csv column; expected one of {', '.join(table_columns())}")
    rows = []
    for r in load_runs([Path(p) for p in run_dirs]):
        row: dict = {"label": r.label, "run_dir": str(r.path), "env": r.env, "curriculum": r.curriculum,
                     "seeds": r.n_seeds, "column": column}
        # each seed's last row with a finite value
        for col in (column, "env_steps", "episode"):
            last = np.full(r.n_seeds, np.nan)
            for s in range(r.n_seeds):
                idx = np.flatnonzero(np.isfinite(r.table[column][s]) & np.isfinite(r.table[col][s]))
                if len(idx):
                    last[s] = r.table[col][s, idx[-1]]
            mean, std = (float(v[0]) for v in _nanstats(last[:, None]))
            if col == column:
                row[f"{col}_mean"], row[f"{col}_std"] = mean, std
                row["last_values"] = [None if not np.isfinite(v) else float(v) for v in last]
            else:
                row[col] = mean
        row["at"] = {}
        for e in at_episodes:
            j = np.flatnonzero(r.episodes == e)
            vals, steps = ((r.table[column][:, j[0]], r.table["env_steps"][:, j[0]]) if len(j)
                           else (np.full(r.n_seeds, np.nan),) * 2)
            mean, std = (float(v[0]) for v in _nanstats(vals[:, None]))
            row["at"][int(e)] = {"values": [None if not np.isfinite(v) else float(v) for v in vals],
                                 "mean": mean, "std": std, "env_steps": float(_nanstats(steps[:, None])[0][0])}
        rows.append(row)
    return rows


def _values(r: dict, episode: int | None) -> np.ndarray:
    vals = r["at"][episode]["values"] if episode is not None else r["last_values"]
    return np.array([np.nan if v is None else v for v in vals], np.float64)


def markdown_table(rows: list[dict], at_episodes: tuple[int, ...] = (), compare: bool = False) -> str:
    """``summary_table`` rows as a Markdown table: the column's mean ± population std over seeds, its BCa
    bootstrap 95 % CI over seeds and the per-seed values at each episode of ``at_episodes`` and at the last
    evaluation, and the interquartile mean at the compared episode (the last of ``at_episodes``, else each
    seed's last evaluation); "–" where no seed got there. ``compare``: a second table, every row against the
    first (``asp_jax.apps.stats.compare``: exact permutation p, Holm-adjusted over the table, P(row > first))."""
    def cell(vals):
        v = stats.finite(vals)
        if not len(v):
            return "–"
        s = stats.summary(v)
        lo, hi = s["ci"]
        short = f", {len(v)} of {len(vals)} seeds" if len(v) < len(vals) else ""
        return f"{s['mean']:.2f} ± {s['std']:.2f}, CI [{lo:.2f}, {hi:.2f}] ({', '.join(f'{x:.2f}' for x in v)}){short}"

    column = rows[0]["column"] if rows else "eval_success"
    name = column.replace("_", " ")
    at = at_episodes[-1] if at_episodes else None
    where = f"at {at:,}" if at is not None else "at the last evaluation"
    head = (["run", "seeds"] + [f"{name} at {e:,}" for e in at_episodes] + ["last evaluation (episode)"]
            + [f"IQM {where}"])
    lines = [f"{name}: mean ± population std over seeds, BCa bootstrap 95 % CI of the mean, per-seed values", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        ats = [cell(_values(r, e)) for e in at_episodes]
        last = cell(_values(r, None))
        ep = f" ({r['episode']:,.0f})" if np.isfinite(r["episode"]) and last != "–" else ""
        q = stats.iqm(_values(r, at))
        lines.append("| " + " | ".join([r["label"], str(r["seeds"]), *ats, last + ep,
                                        f"{q:.2f}" if np.isfinite(q) else "–"]) + " |")
    if compare and len(rows) > 1:
        ref = rows[0]
        res = stats.compare([(r["label"], _values(r, at), ref["label"], _values(ref, at)) for r in rows[1:]])
        lines += ["", f"{name} {where}, each run against {ref['label']}: exact permutation test of the "
                  f"difference of means, Holm-corrected over these {len(res)} comparisons", "",
                  "| run | difference | p | p (Holm) | P(run > reference) | verdict |", "|---|---|---|---|---|---|"]
        fmt = lambda x, f=".3f": format(x, f) if np.isfinite(x) else "–"
        for c in res:
            lines.append(f"| {c['a']} | {c['diff']:+.2f} | {fmt(c['p'])} | {fmt(c['p_holm'])} | "
                         f"{fmt(c['p_improve'], '.2f')} | {c['verdict']} |")
    return "\n".join(lines)


__all__ = ["Run", "curriculum_figure", "load_run", "load_runs", "markdown_table", "moving_average",
           "plot_runs", "summary_table"]
