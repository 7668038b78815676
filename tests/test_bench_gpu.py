"""bench/gpu.sh --quick (bench/bench_gpu.py) on the CPU: every part of issue 19's GPU measurement runs at
tiny sizes and reports numbers or a stated skip. Numbers are checked for being there and sane, not for speed."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests import _bench
from tests._tiny import HANG_GUARD_S

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "bench" / "bench_gpu.py"
PARTS = ("a_env", "b_program", "c_sweep", "d_fast", "e_correctness")


def _env() -> dict:
    env = dict(os.environ, PYTHON=sys.executable, PYTHONUNBUFFERED="1")
    env.pop("OUT", None)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    return env


def _pos(x) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x) and x > 0


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("gpu") / "q.json"
    proc = subprocess.run(["bash", str(ROOT / "bench" / "gpu.sh"), "--quick", "--json", str(out)], cwd=ROOT,
                          env=_env(), capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert proc.returncode == 0, (proc.stdout[-3000:], proc.stderr[-3000:])
    return json.loads(out.read_text())


def test_quick_has_every_part_with_numbers(quick):
    d = quick
    assert d["quick"] is True and d["total_s"] > 0
    assert d["info"]["versions"]["jax"] and d["info"]["versions"]["mujoco"]
    assert "nvidia_smi" in d["info"]
    assert set(d["parts"]) == set(PARTS)
    for name, rec in d["parts"].items():
        assert rec["status"] in ("ok", "partial"), (name, rec)  # --quick skips nothing and fails nothing
        assert rec["budget_s"] > 0 and rec["wall_s"] > 0 and isinstance(rec["hit_budget"], bool), name
        assert rec["result"]["backend"]["backend"] == "cpu", name

    a = d["parts"]["a_env"]["result"]
    assert a["c_rollout"]["status"] == "ok" and a["c_rollout"]["rows"]
    assert all(_pos(r["env_steps_per_s"]) for r in a["c_rollout"]["rows"])
    physics = ("fast", "chain", "mjx")
    for ph in physics:
        rows = [r for r in a["jax_rows"] if r["physics"] == ph]
        assert rows and all(_pos(r["env_steps_per_s"]) and _pos(r["compile_s"]) and _pos(r["vs_c"]) for r in rows)
        assert _pos(a["summary"][ph]["best_env_steps_per_s"])
    assert set(a["summary"]["faster_physics_by_B"].values()) <= set(physics)
    warp = a["warp"]
    assert warp.get("skipped") or (warp["rows"] and all(_pos(r.get("env_steps_per_s")) for r in warp["rows"]))

    b = d["parts"]["b_program"]["result"]
    assert [r["seeds"] for r in b["rows"]] == [2, 4]
    for r in b["rows"]:
        for k in ("compile_s", "chunk_s_median", "episodes_per_s", "env_steps_per_s", "projected_full_run_s"):
            assert _pos(r[k]), (k, r)
    assert _pos(b["cost_ratio"]["chunk_cost_ratio"])

    c = d["parts"]["c_sweep"]["result"]["run"]
    assert c["programs"] == 1 and _pos(c["trial_episodes_per_s"]) and _pos(c["compile_s"]) and _pos(c["wall_s"])
    assert c["trial_episodes"] == 4 * 16

    dd = d["parts"]["d_fast"]["result"]
    assert "--quick" in dd["stand_in"]
    run = dd["run"]
    assert run["curve"] and all(0.0 <= p["eval_success_mean"] <= 1.0 and _pos(p["wall_s"]) for p in run["curve"])
    assert _pos(run["compile_s"]) and isinstance(run["reached"], bool)
    assert (run["time_to_threshold_s"] is not None) == run["reached"]

    e = d["parts"]["e_correctness"]["result"]["runs"]["default"]
    assert e["accelerator"]["backend"] == "cpu" and e["cpu"]["backend"] == "cpu"
    assert set(e["max_abs_diff"]) == {"eval_success", "eval_final_distance", "eval_time_to_goal", "td3_critic_loss"}
    for k, v in e["max_abs_diff"].items():
        assert len(v["per_chunk"]) == 2, k
        assert v["max_abs"] is not None and v["max_abs"] <= 1e-6, (k, v)  # CPU against CPU: the same numbers
    assert len(e["curves_cpu"]["eval_success"]) == 2

    t = d["targets"]
    assert "note" in t and all(v["met"] is None for k, v in t.items() if k != "note")
    assert t["env_steps_per_s_ge_1e6"]["value"] == max(a["summary"][p]["best_env_steps_per_s"] for p in physics)


def test_missing_fast_config_is_a_stated_skip(tmp_path):
    out = tmp_path / "d.json"
    proc = subprocess.run([sys.executable, str(SCRIPT), "--parts", "d_fast", "--fast-config", "configs/no_such.yaml",
                           "--json", str(out)], cwd=ROOT, env=_env(), capture_output=True, text=True,
                          timeout=HANG_GUARD_S)
    assert proc.returncode == 0, proc.stderr[-3000:]
    rec = json.loads(out.read_text())["parts"]["d_fast"]
    assert rec["status"] == "skipped" and "configs/no_such.yaml" in rec["skipped"] and rec["result"] == {}
    assert json.loads(out.read_text())["targets"]["fast_config_to_0.8_le_60_s"]["value"] is None


def test_a_part_past_its_budget_is_killed_and_marked(tmp_path):
    """A part that overruns is killed GRACE_S after its budget; the other parts still run."""
    out = tmp_path / "k.json"
    proc = subprocess.run([sys.executable, str(SCRIPT), "--parts", "b_program,d_fast", "--budget-scale",
                           "0.001", "--fast-config", "configs/no_such.yaml", "--json", str(out)], cwd=ROOT,
                          env=_env(), capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert proc.returncode == 0, proc.stderr[-3000:]
    parts = json.loads(out.read_text())["parts"]
    b = parts["b_program"]
    assert b["hit_budget"] is True and b["status"] in ("killed", "partial"), b
    assert b["wall_s"] < 60
    assert parts["d_fast"]["status"] == "skipped"  # ran after b was stopped


def _module():
    return _bench.load("bench_gpu")


def test_diff_and_targets_by_hand():
    g = _module()
    nan = float("nan")
    d = g._diff([[1.0, nan], [0.5, 2.0]], [[1.5, nan], [0.5, nan]])
    assert d["per_chunk"] == [0.5, None] and d["max_abs"] is None  # NaN on one side only: inf, written as null
    assert g._diff([[nan]], [[nan]])["max_abs"] == 0.0
    parts = {
        "a_env": {"result": {"summary": {"fast": {"best_env_steps_per_s": 2e6, "at_B": 65536},
                                         "mjx": {"best_env_steps_per_s": 5e5, "at_B": 65536}}}},
        "b_program": {"result": {"rows": [{"seeds": 5, "projected_full_run_s": 700.0}, {"seeds": 100}],
                                 "cost_ratio": {"seeds": [5, 100], "chunk_cost_ratio": 4.0}}},
        "d_fast": {"result": {"run": {"time_to_threshold_s": 42.0, "reached": True}}},
    }
    t = g._targets(parts)
    assert t["env_steps_per_s_ge_1e6"] == {"value": 2e6, "met": True}
    assert t["full_config_5_seeds_le_600_s"]["met"] is False
    assert t["seeds_100_le_10x_seeds_5"] == {"value": 4.0, "met": True}
    assert t["fast_config_to_0.8_le_60_s"] == {"value": 42.0, "met": True}
    parts["d_fast"]["result"]["run"] = {"time_to_threshold_s": None, "reached": False}
    assert g._targets(parts)["fast_config_to_0.8_le_60_s"]["met"] is False  # ran, never reached 0.8
    assert all(v["met"] is None for k, v in g._targets(parts, quick=True).items() if k != "note")
