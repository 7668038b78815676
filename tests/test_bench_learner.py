"""bench/bench_learner.py: the FLOP count by hand, and a smoke run of its update-phase part (numbers are
not checked, only that every row is there and sensible)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests import _bench
from tests._tiny import HANG_GUARD_S

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "bench" / "bench_learner.py"


def _module():
    return _bench.load("bench_learner")


def test_update_flops_by_hand():
    b = _module()
    # obs 3, action 1, one hidden layer of 4, batch 2: actor 2*2*(3*4 + 4*1) = 64, critic 2*2*(4*4 + 4*1) = 80
    f_a, f_c = 64.0, 80.0
    assert b.update_flops(3, 1, 4, 1, 2, policy_delay=1) == pytest.approx(f_a + 8 * f_c + 3 * f_a + 2 * f_c)
    assert b.update_flops(3, 1, 4, 1, 2, policy_delay=2) == pytest.approx(f_a + 8 * f_c + (3 * f_a + 2 * f_c) / 2)
    # the UR3e at Table 7.2's sizes: ~106 MFLOP per update
    assert b.update_flops(19, 5, 256, 2, 64, 2) == pytest.approx(105.8e6, rel=1e-3)


def _quick(tmp_path, part: str) -> list[dict]:
    """The rows of ``bench_learner.py --quick --part PART``, run as a user would."""
    out = tmp_path / f"{part}.json"
    r = subprocess.run([sys.executable, str(SCRIPT), "--quick", "--part", part, "--json", str(out)],
                       capture_output=True, text=True, cwd=ROOT, timeout=HANG_GUARD_S)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(out.read_text())[part]


def test_quick_update_phase_rows(tmp_path):
    rows = _quick(tmp_path, "updates")
    assert [(x["kind"], x["loop"]) for x in rows] == [("bare", "update_many"), ("program", "block"),
                                                     ("program", "general")]
    for x in rows:
        assert x["updates_per_s"] > 0 and x["gflops"] > 0 and x["peak_square_gflops"] > 0
    assert rows[1]["seeds"] == 2 and rows[1]["devices"] == 2


def test_update_cost_counts_the_matmuls_and_the_options():
    """XLA's count of one update (``--part options``) holds the matmuls counted by hand and little else for the
    plain critic; a C51 critic and LayerNorm cost more."""
    from asp_jax.agents import td3
    from asp_jax.config import TD3Config

    b = _module()
    spec = lambda **kw: td3.from_config(TD3Config(hidden=64, batch_size=32, **kw), obs_dim=19, action_dim=5)  # noqa: E731
    plain = b.update_cost(spec())
    by_hand = b.update_flops(19, 5, 64, 2, 32, 2)
    assert by_hand <= plain <= 1.3 * by_hand
    assert b.update_cost(spec(num_atoms=51)) > 1.2 * plain
    assert plain < b.update_cost(spec(critic_layernorm=True)) < 1.3 * plain


def test_quick_options_rows(tmp_path):
    rows = _quick(tmp_path, "options")
    assert len(rows) == 1 and rows[0]["options"] == {} and rows[0]["updates_per_s"] > 0 and rows[0]["gflops"] > 0
