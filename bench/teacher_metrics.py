"""The metrics of every teacher's tiny config, for the check that a refactor keeps results (issue 38).

Trains each variant of ``tests/test_train.py``'s ``VARIANTS`` (the tiny point-mass config of
``tests/_tiny.py``, every teacher and ASP option; 16 episodes of 2 seeds) as the test suite does (XLA
backend optimisation level 0, ``tests/_xla.py``) and writes their metrics.csv rows with the machine's CPU
model to ``--json``. ``tests/test_train.py::test_every_curriculum_variant_runs`` compares its own runs
with the committed file (``tests/data/teacher_metrics.json``, rtol 1e-5) where the CPU model is the same.

    python bench/teacher_metrics.py --json tests/data/teacher_metrics.json [--only random her] [--seeds 5]
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tests._xla import TEST_XLA_FLAGS, cpu_model  # noqa: E402


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", type=Path, required=True)
    p.add_argument("--only", nargs="*", help="variant names (default: all)")
    p.add_argument("--seeds", type=int, help="train.seeds (default: the tiny config's 2)")
    a = p.parse_args(argv)
    os.environ.setdefault("JAX_PLATFORMS", "cpu")  # before jax starts, as tests/conftest.py
    os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " " + TEST_XLA_FLAGS).strip()
    from asp_jax import train
    from tests.test_train import VARIANTS, tiny

    out = {"cpu": cpu_model(), "xla_flags": os.environ["XLA_FLAGS"], "variants": {}}
    for name in a.only or VARIANTS:
        with tempfile.TemporaryDirectory() as tmp:
            extra = {} if a.seeds is None else {"train.seeds": a.seeds}
            train.run(tiny(**VARIANTS[name], **extra), Path(tmp) / name, progress_fn=None)
            with open(Path(tmp) / name / "metrics.csv") as f:
                rows = list(csv.DictReader(f))
        out["variants"][name] = [{k: v for k, v in r.items() if k != "wall_time"} for r in rows]
        print(name, "eval_success", [r["eval_success"] for r in rows], flush=True)
    a.json.parent.mkdir(parents=True, exist_ok=True)
    a.json.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
