"""Orbax checkpoints of the whole (vmapped) training state, written atomically.

A checkpoint at ``RUN/checkpoints/<chunk>`` holds the state pytree and a JSON ``meta`` with the chunk
index and the resolved config. Orbax writes to a temporary directory and renames it when complete, so an
interrupted save leaves the previous checkpoint intact. ``restore`` refuses a checkpoint whose config
differs from the run's ``config.yaml``. A field added to the state since a checkpoint was written and None
in the run restoring it (an option it leaves off: ``TD3State.critic_stats``, ``obs_stats``) does not stop the
restore: orbax records a None node as an entry of the tree, so the two trees differ there alone; the arrays
are the same, and restore by their paths (``_restore_by_leaves``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import jax
import orbax.checkpoint as ocp


class CheckpointMismatch(ValueError):
    pass


def _manager(run_dir: Path, create: bool = True) -> ocp.CheckpointManager:
    options = ocp.CheckpointManagerOptions(max_to_keep=2, create=create, enable_async_checkpointing=False)
    return ocp.CheckpointManager(Path(run_dir).absolute() / "checkpoints", options=options)


def save(run_dir: Path, step: int, state: Any, meta: dict) -> None:
    with _manager(run_dir) as mngr:
        mngr.save(step, args=ocp.args.Composite(state=ocp.args.StandardSave(state), meta=ocp.args.JsonSave(meta)))
        mngr.wait_until_finished()


def latest_step(run_dir: Path) -> int | None:
    if not (Path(run_dir) / "checkpoints").is_dir():
        return None
    with _manager(run_dir, create=False) as mngr:
        return mngr.latest_step()


def restore(run_dir: Path, like: Any, expect_config: dict | None = None, step: int | None = None,
            ignore: tuple[str, ...] = (), normalize=None, check_meta=None):
    """Restores (state, meta) of ``step`` (default: latest) into the structure of ``like``. ``ignore``
    names dotted config fields (e.g. ``train.episodes``) that may differ from ``expect_config``;
    ``normalize(saved_config_dict)`` completes a saved config before the comparison (e.g. with the
    defaults of fields added after it was written); ``check_meta(meta)`` returns a reason to refuse
    (e.g. another layout of the state), or None."""
    run_dir = Path(run_dir)
    step = latest_step(run_dir) if step is None else step
    if step is None:
        raise FileNotFoundError(f"{run_dir / 'checkpoints'}: no checkpoint to restore")
    abstract = jax.tree.map(_abstract, like)
    with _manager(run_dir, create=False) as mngr:
        meta = mngr.restore(step, args=ocp.args.Composite(meta=ocp.args.JsonRestore()))["meta"]
        reason = None if check_meta is None else check_meta(meta)
        if reason:
            raise CheckpointMismatch(f"{run_dir}: checkpoint {step} {reason}; refusing to resume")
        if expect_config is not None:
            saved = meta.get("config") or {}
            if normalize is not None:
                saved = normalize(saved)
            saved, want = _without(saved, ignore), _without(expect_config, ignore)
            if saved != want:
                raise CheckpointMismatch(
                    f"{run_dir}: checkpoint {step} was written with a different config "
                    f"({_first_difference(saved, want)}); refusing to resume"
                )
        try:
            out = mngr.restore(step, args=ocp.args.Composite(state=ocp.args.StandardRestore(abstract)))["state"]
        except (ValueError, KeyError) as e:
            out = _restore_by_leaves(mngr, step, abstract)
            if out is None:
                lines = [ln.strip() for ln in str(e).splitlines() if ln.strip()]  # orbax lists every differing leaf
                raise CheckpointMismatch(
                    f"{run_dir}: checkpoint {step} does not match this program's state: {' '.join(lines[:2])}"
                ) from None
    return out, meta


def _names(path) -> tuple[str, ...]:
    """A tree path as the checkpoint's metadata names it: dataclass fields, dict keys and indices alike."""
    return tuple(str(getattr(k, "name", getattr(k, "key", getattr(k, "idx", k)))) for k in path)


def _restore_by_leaves(mngr: ocp.CheckpointManager, step: int, abstract: Any):
    """The state of checkpoint ``step`` whose tree differs from ``abstract``'s only where one of them has a
    None node (a field added since, off here): restored into the checkpoint's own tree, then placed leaf by
    leaf (by path) into ``abstract``'s; None where the arrays' paths differ."""
    saved = mngr.item_metadata(step)["state"].tree  # nested dicts (and lists) as written
    want = {_names(p): x for p, x in jax.tree_util.tree_flatten_with_path(abstract)[0]}
    if sorted(_names(p) for p, _ in jax.tree_util.tree_flatten_with_path(saved)[0]) != sorted(want):
        return None
    target = jax.tree_util.tree_map_with_path(lambda p, _: want[_names(p)], saved)
    got = mngr.restore(step, args=ocp.args.Composite(state=ocp.args.StandardRestore(target)))["state"]
    got = {_names(p): x for p, x in jax.tree_util.tree_flatten_with_path(got)[0]}
    return jax.tree_util.tree_map_with_path(lambda p, _: got[_names(p)], abstract)


def _abstract(x):
    """Shape, dtype and target sharding of a leaf; leaves without one go to the default device, so a
    checkpoint written on several devices (or processes) restores on one."""
    sh = getattr(x, "sharding", None)
    if sh is None:
        sh = jax.sharding.SingleDeviceSharding(jax.devices()[0])
    return jax.ShapeDtypeStruct(x.shape, x.dtype, sharding=sh)


def _without(cfg: dict, fields: tuple[str, ...]) -> dict:
    """A copy of a nested config dict without the dotted ``fields``."""
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in cfg.items()}
    for f in fields:
        section, _, key = f.rpartition(".")
        d = out.get(section) if section else out
        if isinstance(d, dict):
            d.pop(key, None)
    return out


def _first_difference(a: dict, b: dict, prefix: str = "") -> str:
    for k in sorted(set(a) | set(b)):
        va, vb = a.get(k), b.get(k)
        if isinstance(va, dict) and isinstance(vb, dict):
            d = _first_difference(va, vb, f"{prefix}{k}.")
            if d:
                return d
        elif va != vb:
            return f"{prefix}{k}: checkpoint {va!r}, config {vb!r}"
    return ""
