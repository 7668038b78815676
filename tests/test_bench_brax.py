"""bench/bench_brax.py: its run names, and a --quick row of Brax's SAC on the UR3e (tiny sizes: the row
machinery, the shims, the §7.1 evaluation from SAC's replaced evaluator), skipped without playground. The
PPO row (``policy_params_fn``) costs twice as much to compile and is left to ``--quick`` by hand."""

import json

import pytest

from tests._bench import load

pytest.importorskip("mujoco_playground")
bb = load("bench_brax")


@pytest.mark.parametrize("name", ["brax-td3-5", "asp-ppo-5", "brax-sac", "asp-her-5", "brax-ppo-0"])
def test_bad_run_names_are_refused(name):
    with pytest.raises(SystemExit, match="expected brax-ppo"):
        bb.main(["--task", "dense", "--runs", name])  # asp-her: sparse only


def test_quick_race_evaluates_brax_rows_on_the_thesis_goals(tmp_path):
    out = tmp_path / "brax.json"
    bb.main(["--quick", "--runs", "brax-sac-1", "--json", str(out)])
    d = json.loads(out.read_text())
    assert d["info"]["task"] == "dense" and "no HER" in d["info"]["note"]
    assert [r["name"] for r in d["results"]] == ["brax-sac-1"]
    for r in d["results"]:
        assert not r["errors"], r["errors"]
        # the untrained policy, then one epoch of 2 actor steps of 4 envs
        assert [p["env_steps"] for p in r["curve"]] == [0, 8]
        assert all(0.0 <= p["eval_success"] <= 1.0 and p["wall_time"] > 0 for p in r["curve"])
        assert not r["hit_budget"] and r["workers"][0]["stopped_early"] is False
