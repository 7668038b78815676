"""Smoke test of bench/bench_gym_vs_sb3.py: a tiny subset of ``--quick`` (which takes ~4-5 min, too long
for a test). Numbers are not checked, only that every part runs and reports what it should."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests import _bench
from tests._tiny import HANG_GUARD_S

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "bench" / "bench_gym_vs_sb3.py"


def _module():
    return _bench.load("bench_gym_vs_sb3")


def test_curve_and_time_to_threshold():
    b = _module()
    rows = [{"seed": s, "episode": e, "env_steps": 100.0 * e + s, "wall_time": e / 10, "eval_success": v}
            for e, vals in ((100, (0.2, 0.4)), (200, (0.5, 0.7)), (300, (0.9, 0.8))) for s, v in enumerate(vals)]
    pts = b.curve(rows)
    assert [p["eval_success"] for p in pts] == pytest.approx([0.3, 0.6, 0.85])
    assert pts[1]["env_steps"] == pytest.approx(20000.5) and pts[1]["seeds"] == 2
    assert b.time_to(pts, 0.5, offset=5.0) == {"wall_s": 25.0, "env_steps_per_seed": 20000.5, "episode": 200}
    assert b.time_to(pts, 0.8)["episode"] == 300 and b.time_to(pts, 0.9) is None


def test_asp_config_is_table_7_2():
    from asp_jax import config as C

    cfg = C.from_dict(_module().asp_config(seeds=5, num_envs=20))
    t = cfg.td3
    assert (cfg.curriculum.name, cfg.env.name, cfg.env.reward, cfg.train.seeds) == ("her", "ur3e", "sparse", 5)
    assert (t.actor_lr, t.critic_lr, t.expl_noise, t.batch_size, t.train_freq, t.train_freq_unit) == (
        1e-3, 1e-3, 0.4, 64, 50.0, "episode")
    assert (cfg.curriculum.her.strategy, cfg.curriculum.her.k, t.hidden, t.layers) == ("future", 4, 256, 2)


def test_throughput_subset_runs(tmp_path):
    out = tmp_path / "r.json"
    cmd = [sys.executable, str(SCRIPT), "--only", "throughput", "--batch", "4", "--steps", "2", "--min-time", "0.2",
           "--gym-steps", "300", "--vec-n", "2", "--json", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=HANG_GUARD_S, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    (row,) = json.loads(out.read_text())["throughput"]
    assert row["B"] == 4 and row["mjx_compile_s"] > 0
    for k in ("gym_env_steps_per_s", "mjx_env_steps_per_s", "rollout_env_steps_per_s", "mjx_over_gym"):
        assert row[k] > 0, (k, row)
    assert "MJX/gym" in proc.stdout


def test_sb3_worker_reports_memory():
    pytest.importorskip("stable_baselines3", reason="SB3 is in the 'bench' extra (pip install -e .[bench])")
    r = _module().run_worker("sb3", budget=14.0)
    assert not r.get("error") and "stderr_tail" not in r, r
    assert r["peak_rss_bytes"] > 100 * 2**20 and r["replay_bytes_per_seed"] > 100 * 2**20
    assert r["env_steps_per_seed"] > 0 and r["startup_s"] > 0
