"""Training-quality checks that take too long for the test suite (moved out of tests/, issue 15).

    python bench/check_learning.py        # asp-jax bench learning

- ``pointmass_1d_time``: thesis §6.5.1 in a short run: ASP with Alice's time reward, B = 1 (the thesis's
  sequential algorithm), 200 episodes, 3 seeds. Bob's evaluation success on 50 goals must rise well above
  the untrained policy's (measured when it was a test: untrained 0.08 / 0.14 / 0.16, after 200 episodes
  0.44 / 0.50 / 0.82). Prints both and exits 1 if the rise is missing.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def pointmass_1d_time_learns() -> tuple[float, float]:
    import jax
    import numpy as np

    from asp_jax import config as C
    from asp_jax import train
    from asp_jax.program import Program

    cfg = C.load(ROOT / "configs" / "pointmass_1d_time.yaml", [
        "train.num_envs=1", "train.episodes=200", "train.eval_every=100", "train.seeds=3", "td3.hidden=64",
        "ppo.hidden=64", "train.eval_goals=50"])
    prog = Program.build(cfg)
    seeds = train.seed_array(cfg)
    state = train.init_state(prog, None, seeds)
    untrained = jax.jit(jax.vmap(lambda s, sd: prog.evaluate(s, sd, jax.numpy.int32(0))))(state, seeds)
    before = float(np.mean(untrained["success"]))
    with tempfile.TemporaryDirectory() as d:
        after = train.run(cfg, Path(d) / "pm1d", progress_fn=None)["final_eval_success_mean"]
    return before, after


def main() -> int:
    before, after = pointmass_1d_time_learns()
    ok = before < 0.25 and after >= 0.4 and after >= before + 0.25
    print(f"pointmass_1d_time (ASP, time reward, B = 1, 200 episodes, 3 seeds): eval success untrained "
          f"{before:.2f} -> trained {after:.2f}: {'ok' if ok else 'FAILED (needs < 0.25 -> >= 0.4 and +0.25)'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
