"""The run directory: the one module that writes and reads its files (thesis §7.1's outputs, SPEC §4).

Layout (``asp-jax train CONFIG --out DIR``)::

    config.yaml            the resolved config (what ``--resume`` runs)
    versions.json          package versions and the machine
    metrics.csv            one row per seed and evaluation: Bob's ``METRIC_COLUMNS``, then the teacher's
    curriculum/goals_<first episode, 9 digits>.npz   per chunk: episode [E], goal [S, E, goal_dim],
                           success [S, E], from_alice [S, E] (the teacher chose the goal)
    checkpoints/<chunk>/   orbax checkpoints (state and meta, ``asp_jax.checkpoint``)
    sweep_group.json       only in a group of an ``asp-jax sweep`` (per-trial seeds; not resumable)
    summary.json           final results
    plots/                 figures (``asp-jax plot``)
    tensorboard/           event files, with ``train.tensorboard: true``

The trainer's readers (``train --resume``, ``eval``, ``render``, ``policy.load``) go through here, so a
missing or corrupt file is one line (:class:`RunError`) everywhere; the figures' readers, which also take
other versions' files, are ``asp_jax.apps.runfiles``. Seed ids are
``train.seed + arange(train.seeds)`` (``seed_ids``), computed here only.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any

import numpy as np

from asp_jax import checkpoint
from asp_jax import config as C
from asp_jax.errors import RunError, UserError
from asp_jax.files import atomic_save_npz, atomic_write_json, atomic_write_text, read_text

# Bob's columns, in every run; a teacher adds its own (``curricula.base.Teacher.int_columns``, ``.columns``)
METRIC_COLUMNS = [
    "seed", "episode", "env_steps", "wall_time", "eval_success", "train_success", "bob_ep_len",
    "td3_critic_loss", "td3_actor_loss", "td3_q", "eval_time_to_goal", "eval_final_distance", "td3_updates",
    "goal_coverage", "goal_entropy", "alice_goal_success", "td3_bc_loss", "td3_q_filter_kept",
]
# iteration metrics of Bob averaged over a chunk into a row (NaN where a run has none)
ITER_COLUMNS = ("train_success", "bob_ep_len", "td3_critic_loss", "td3_actor_loss", "td3_q", "td3_updates",
                "td3_bc_loss", "td3_q_filter_kept")


# -- config --------------------------------------------------------------------------------------------


def read_config(run_dir: Path, overrides: dict | None = None) -> C.Config:
    """The run's resolved config (validated); one line if it is missing, corrupt or not a curriculum run."""
    path = Path(run_dir) / "config.yaml"
    if not path.is_file():
        raise RunError(f"{run_dir}: no config.yaml; is this a run directory written by 'asp-jax train'?")
    return C.load(path, overrides, old_layout=True)  # a run of before issue 38's config sections still reads


def create(out_dir: Path, cfg: C.Config, versions: dict | None, write: bool = True) -> None:
    """A new run directory with ``config.yaml`` and ``versions.json``; refuses one that holds a run."""
    out_dir = Path(out_dir)
    if (out_dir / "metrics.csv").exists() or (out_dir / "checkpoints").exists():
        raise RunError(f"{out_dir}: already holds a run; use --resume {out_dir} or another --out")
    if write:
        try:
            out_dir.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise RunError(f"{out_dir}: cannot create the run directory: {e.strerror or e}") from None
        write_config(out_dir, cfg)
        atomic_write_json(out_dir / "versions.json", versions or {})


def write_config(run_dir: Path, cfg: C.Config) -> None:
    atomic_write_text(Path(run_dir) / "config.yaml", C.dump(cfg))


def write_json(run_dir: Path, name: str, obj: Any) -> None:
    atomic_write_json(Path(run_dir) / name, obj)


def is_sweep_group(run_dir: Path) -> bool:
    return (Path(run_dir) / "sweep_group.json").exists()


# -- seeds ---------------------------------------------------------------------------------------------


def seed_ids(cfg: C.Config) -> np.ndarray:
    """[S] int32 seed values of a run: ``train.seed + i`` for i in ``train.seed_ids`` (a chosen subset of
    the config's seeds, issue 18), or every i < ``train.seeds``."""
    idx = cfg.train.seed_ids or range(cfg.train.seeds)
    return np.asarray(idx, dtype=np.int32) + cfg.train.seed


def num_seeds(cfg: C.Config) -> int:
    """Seeds this run trains: ``len(train.seed_ids)`` if set, else ``train.seeds``."""
    return len(cfg.train.seed_ids) or cfg.train.seeds


def seed_index(cfg: C.Config, seed: int, run_dir: Path) -> int:
    """Position of ``seed`` (a seed value, as in ``metrics.csv``) on the run's seed axis."""
    ids = seed_ids(cfg).tolist()
    if seed not in ids:
        raise UserError(f"{run_dir}: no seed {seed} in this run; seeds: {ids}")
    return ids.index(seed)


# -- metrics -------------------------------------------------------------------------------------------


def chunk_rows(out: dict, seeds: np.ndarray, wall: float, teacher_columns: tuple[str, ...] = ()) -> list[dict]:
    """One metrics row per seed from a chunk's outputs: Bob's columns, the env's evaluation metrics
    (``eval_<name>``, ``evaluate.evaluate_bob``), the teacher's counters (integers, ``out["counters"]``), then
    ``teacher_columns`` of the iteration metrics (averaged over the chunk)."""
    it, ev = out["iter"], out["eval"]
    rows = []
    for i, seed in enumerate(seeds):
        row = {"seed": int(seed), "episode": int(out["episodes"][i]), "env_steps": int(out["env_steps"][i]),
               "wall_time": round(wall, 3), "eval_success": float(ev["success"][i]),
               "eval_time_to_goal": float(ev["time_to_goal"][i]),
               "eval_final_distance": float(ev["final_distance"][i])}
        row |= {f"eval_{name}": float(v[i]) for name, v in ev.get("env", {}).items()}  # the env's own
        row |= {name: int(v[i]) for name, v in out.get("counters", {}).items()}
        for name in ITER_COLUMNS + tuple(teacher_columns):
            v = np.asarray(it[name][i], np.float64) if name in it else np.full(0, np.nan)
            v = v[np.isfinite(v)]
            row[name] = float(v.mean()) if v.size else math.nan
        row |= {name: float(v[i]) for name, v in out.get("goals", {}).items()}
        rows.append(row)
    return rows


def write_rows(run_dir: Path, rows: list[dict], columns: list[str] | tuple[str, ...] = ()) -> None:
    """``metrics.csv``: Bob's columns, then ``columns`` (the teacher's) and any other the rows hold."""
    names = list(dict.fromkeys(METRIC_COLUMNS + list(columns) + [k for r in rows for k in r]))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=names, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: r.get(k, math.nan) for k in names})
    atomic_write_text(Path(run_dir) / "metrics.csv", buf.getvalue())


def _number(text: str) -> int | float:
    """A metrics value: an integer where it is written as one (counters), else a float."""
    try:
        return int(text)
    except ValueError:
        return float(text)


def read_rows(run_dir: Path) -> list[dict]:
    """``metrics.csv`` as dicts (ints where written as integers, floats else); [] when there is none yet."""
    path = Path(run_dir) / "metrics.csv"
    if not path.exists():
        return []
    reader = None
    try:
        reader = csv.DictReader(io.StringIO(read_text(path, "metrics")))
        if not {"seed", "episode"} <= set(reader.fieldnames or ()):
            raise ValueError(f"header {reader.fieldnames} lacks seed, episode")
        # a short row gives None, a long one a None key: both fail the conversions (TypeError)
        return [{k: _number(v) for k, v in r.items()} for r in reader]
    except OSError as e:
        raise RunError(str(e)) from None  # read_text names the file and the reason
    except (ValueError, TypeError) as e:
        at = f", line {reader.line_num}" if reader is not None and reader.line_num else ""
        raise RunError(f"{path}{at}: not a metrics file as the trainer writes it ({e})") from None


# -- curriculum ----------------------------------------------------------------------------------------


def write_curriculum(run_dir: Path, out: dict, episodes_per_chunk: int) -> None:
    """The chunk's goals: every goal Bob got, whether he reached it, whether Alice proposed it."""
    it = out["iter"]
    ep_end = int(out["episodes"][0])
    first = ep_end - episodes_per_chunk
    goal = np.asarray(it["goal"])  # [S, I, B, goal_dim]
    S = goal.shape[0]
    atomic_save_npz(
        Path(run_dir) / "curriculum" / f"goals_{first:09d}.npz",
        episode=np.arange(first, ep_end, dtype=np.int64),
        goal=goal.reshape(S, -1, goal.shape[-1]).astype(np.float32),
        success=np.asarray(it["success"]).reshape(S, -1),
        from_alice=np.asarray(it["from_alice"]).reshape(S, -1),
    )


def curriculum_files(run_dir: Path) -> list[Path]:
    """The curriculum chunks in episode order."""
    return sorted((Path(run_dir) / "curriculum").glob("goals_*.npz"), key=lambda f: int(f.stem.split("_")[1]))


def truncate(run_dir: Path, episodes_done: int) -> None:
    """Drops the metric rows and curriculum files written after ``episodes_done`` (resume)."""
    write_rows(run_dir, [r for r in read_rows(run_dir) if r["episode"] <= episodes_done])
    for f in curriculum_files(run_dir):
        if int(f.stem.split("_")[1]) >= episodes_done:
            f.unlink()


# -- checkpoints ---------------------------------------------------------------------------------------


def save_checkpoint(run_dir: Path, chunk: int, state: Any, cfg: C.Config, wall: float, layout: int) -> None:
    """Checkpoint ``chunk``; ``layout`` is the state's (``program.STATE_LAYOUT``)."""
    checkpoint.save(run_dir, chunk, state, {"chunk": chunk, "config": C.to_dict(cfg), "wall_time": wall,
                                            "state_layout": layout})


def _layout_check(layout: int):
    """Why a checkpoint's state is not in ``layout`` (None if it is): layout 1 (no ``state_layout``) held
    ASP's state in the program's own fields, before teachers held their own (issue 38)."""
    def check(meta: dict) -> str | None:
        got = meta.get("state_layout", 1)
        if got == layout:
            return None
        return (f"holds the training state in layout {got} (written by an asp_jax before teachers held their "
                f"own state), this version reads layout {layout}; train it again, or resume it with that version")
    return check


def _with_defaults(saved: dict) -> dict:
    """A checkpoint's config with the defaults of fields added since (so e.g. ``train.seed_ids``, added
    later, does not make older runs refuse to resume) and in today's layout (``config.migrate``); a config
    that no longer loads stays as saved."""
    try:
        return C.to_dict(C.from_dict(C.migrate(saved)[0], source="<checkpoint>"))
    except C.ConfigError:
        return saved


def restore_checkpoint(run_dir: Path, like: Any, cfg: C.Config, layout: int,
                       any_episodes: bool = True) -> tuple[Any, dict]:
    """(state, meta) of the latest checkpoint in the structure of ``like``; one line if it is missing, was
    written with another config or holds another ``layout`` of the state. The episode total does not shape
    a checkpoint's state, and ``train --resume DIR --episodes M`` leaves checkpoints written under the old
    total, so ``any_episodes`` ignores ``train.episodes``."""
    try:
        return checkpoint.restore(run_dir, like, expect_config=C.to_dict(cfg),
                                  ignore=("train.episodes",) if any_episodes else (), normalize=_with_defaults,
                                  check_meta=_layout_check(layout))
    except (checkpoint.CheckpointMismatch, FileNotFoundError) as e:
        raise RunError(str(e)) from None
