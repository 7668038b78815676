"""Tolerant readers of run directories for the applications (``asp-jax plot``, ``report``, ``eval``).

The trainer writes and reads its own files through ``asp_jax.rundir``; a figure or a table must also read
runs of other versions (older configs, columns added since) and runs still being written, so these readers
take what a file holds (NaN for a column it lacks, plain YAML for a config that no longer validates) and
still give one line (``RunFileError``) for a file that is corrupt. File layout: ``asp_jax.rundir``.
"""

from __future__ import annotations

import csv
import io
import math
import warnings
from pathlib import Path

import numpy as np
import yaml

from asp_jax import config as C
from asp_jax import curricula, envs
from asp_jax.errors import RunFileError, UserError
from asp_jax.rundir import METRIC_COLUMNS, curriculum_files


def known_columns() -> list[str]:
    """Bob's columns, every registered teacher's and the evaluation columns registered envs declare
    (``eval_columns``: the names of their ``eval_metrics``): what a reader of any run may find."""
    env_cols = [f"eval_{c}" for c in envs.eval_columns()]
    return list(dict.fromkeys(METRIC_COLUMNS + list(curricula.metric_columns()) + env_cols))


def table_columns() -> tuple[str, ...]:
    """What ``asp-jax plot --table --metric`` can tabulate: every known column but a row's keys and clock."""
    return tuple(c for c in known_columns() if c not in ("seed", "episode", "env_steps", "wall_time"))


def read_config_dict(run_dir: Path) -> dict:
    """The config as a plain dict for readers that must survive other versions' schemas (plots): validated
    when it still loads, else plain YAML with a warning; {} when there is none; corrupt files are one line."""
    path = Path(run_dir) / "config.yaml"
    if not path.is_file():
        return {}
    try:
        return C.to_dict(C.load(path, old_layout=True))
    except UserError as err:
        try:
            data = yaml.safe_load(path.read_bytes().decode())
        except (UnicodeDecodeError, yaml.YAMLError):
            data = None
        if not isinstance(data, dict):  # not a schema question: the file is corrupt
            raise RunFileError(str(err)) from None
        warnings.warn(f"{path}: not a valid config for this version ({err}); reading it as plain YAML",
                      stacklevel=3)
        return data


def without_seed_ids(cfg: dict) -> dict:
    """A config dict without ``train.seed_ids``: run directories of one config trained in seed subsets
    (``--seed-ids``) share it."""
    return {**cfg, "train": {k: v for k, v in (cfg.get("train") or {}).items() if k != "seed_ids"}}


def read_metrics_table(run_dir: Path) -> dict[str, np.ndarray]:
    """``metrics.csv`` column by column ([rows] float arrays, NaN for blanks), for readers that must also
    take other versions' files (plots): every ``known_columns`` entry (NaN where absent) and any other."""
    csv_path = Path(run_dir) / "metrics.csv"
    if not csv_path.is_file():
        raise FileNotFoundError(f"{csv_path}: no metrics.csv, so {csv_path.parent} is not a run directory "
                                "written by the trainer (or it has not evaluated yet)")
    try:
        text = csv_path.read_text()
    except UnicodeDecodeError as e:
        raise RunFileError(f"{csv_path}: not a text file (byte {e.start} is not UTF-8)") from None
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    if header is None:
        raise RunFileError(f"{csv_path}: empty file, expected a header row with {', '.join(METRIC_COLUMNS)}")
    header = [h.strip() for h in header]
    missing = [c for c in ("seed", "episode", "env_steps", "eval_success") if c not in header]
    if missing:
        raise RunFileError(f"{csv_path}: missing column(s) {', '.join(missing)}; header is {header}")
    rows = []
    for lineno, row in enumerate(reader, start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise RunFileError(
                f"{csv_path}, line {lineno}: {len(row)} fields, the header has {len(header)}")
        try:
            rows.append([float(v) if v.strip() else math.nan for v in row])
        except ValueError:
            raise RunFileError(f"{csv_path}, line {lineno}: a value is not a number: {row}") from None
    if not rows:
        raise RunFileError(f"{csv_path}: no evaluation rows yet (only a header)")
    data = np.asarray(rows, dtype=np.float64)
    cols = {h: data[:, i] for i, h in enumerate(header)}
    return {c: cols.get(c, np.full(len(data), np.nan)) for c in dict.fromkeys(known_columns() + header)}


def read_curriculum(run_dir: Path) -> dict[str, np.ndarray] | None:
    """All ``curriculum/goals_*.npz`` chunks of a run in episode order; None if there are none."""
    path = Path(run_dir)
    files = curriculum_files(path)
    if not files:
        return None
    parts: dict[str, list[np.ndarray]] = {"episode": [], "goal": [], "success": [], "from_alice": []}
    for f in files:
        with np.load(f) as z:
            missing = [k for k in parts if k not in z.files]
            if missing:
                raise ValueError(f"{f}: missing array(s) {', '.join(missing)}; it has {z.files}")
            ep, goal = z["episode"], z["goal"]
            if goal.ndim == 2:  # [S, E] scalar goals
                goal = goal[..., None]
            if goal.ndim != 3 or goal.shape[1] != ep.shape[0] or z["success"].shape != goal.shape[:2] \
                    or z["from_alice"].shape != goal.shape[:2]:
                raise ValueError(
                    f"{f}: expected episode [E], goal [S, E, D], success and from_alice [S, E]; got "
                    f"{ep.shape}, {goal.shape}, {z['success'].shape}, {z['from_alice'].shape}")
            for k, v in (("episode", ep), ("goal", goal), ("success", z["success"]),
                         ("from_alice", z["from_alice"])):
                parts[k].append(v)
    try:
        out = {"episode": np.concatenate(parts["episode"])}
        out.update({k: np.concatenate(parts[k], axis=1) for k in ("goal", "success", "from_alice")})
    except ValueError as err:
        raise ValueError(f"{path / 'curriculum'}: chunks disagree in seeds or goal size: {err}") from None
    order = np.argsort(out["episode"], kind="stable")
    return {"episode": out["episode"][order],
            **{k: out[k][:, order] for k in ("goal", "success", "from_alice")}}

