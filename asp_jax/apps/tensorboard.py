"""TensorBoard scalars of a run (``asp-jax train --tensorboard``), written through the host loop's
``progress_fn`` into ``RUN/tensorboard/`` next to ``metrics.csv``, with tensorboardX (installed with brax).

After every chunk, each metrics column (``asp_jax.rundir``: evaluation success as in thesis §7.1, Bob's
episode lengths and losses, and the teacher's columns) as ``<column>`` (mean over seeds) and
``<column>/seed_<seed>``, at step = episodes per seed. ``tensorboard --logdir RUN`` shows them.
"""

from __future__ import annotations

import math
from pathlib import Path

import jax
from tensorboardX import SummaryWriter

KEYS = ("seed", "episode")


class TensorBoard:
    """A ``progress_fn`` for ``train.run`` / ``train.resume``; only process 0 writes."""

    def __init__(self, run_dir: Path):
        self.path, self.writer = Path(run_dir) / "tensorboard", None

    def __call__(self, info: dict) -> None:
        if jax.process_index() != 0:
            return
        if self.writer is None:  # at the first chunk: a run refused before it leaves no directory
            self.writer = SummaryWriter(str(self.path))
        step = int(info["episodes"])
        for col in dict.fromkeys(k for r in info["rows"] for k in r if k not in KEYS):
            values = {r["seed"]: float(r[col]) for r in info["rows"] if math.isfinite(r.get(col, math.nan))}
            if values:
                self.writer.add_scalar(col, sum(values.values()) / len(values), step)
            for seed, v in values.items():
                self.writer.add_scalar(f"{col}/seed_{seed}", v, step)
        self.writer.flush()

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()
