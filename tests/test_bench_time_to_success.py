"""bench/bench_time_to_success.py's parent logic: the SB3 settings it derives from our configs, mean
curves over seeds, time to a threshold and run-name validation (the runs themselves are benchmarks)."""

import dataclasses
import json

import pytest

from asp_jax import config as C
from tests._bench import load

tts = load("bench_time_to_success")


def test_sb3_settings_follow_table_7_2_and_the_fast_config():
    t = tts.sb3_settings("thesis")
    assert (t["n_envs"], t["lr_actor"], t["noise"], t["batch_size"], t["gradient_steps"], t["hidden"]) == (
        1, 1e-3, 0.4, 64, 50, [256, 256])
    fast = C.load(tts.CONFIGS["fast"])
    f = tts.sb3_settings("fast")
    assert f["n_envs"] == fast.train.num_envs and f["batch_size"] == fast.td3.batch_size
    assert f["gradient_steps"] == round(fast.td3.train_freq * fast.train.num_envs)
    assert f["hidden"] == [fast.td3.hidden] * fast.td3.layers
    # the fast config is the thesis's task and evaluation
    thesis = C.load(tts.CONFIGS["thesis"])
    assert fast.env == thesis.env
    her = dataclasses.replace(fast.curriculum.her, terminal=thesis.curriculum.her.terminal)
    assert dataclasses.replace(fast.curriculum, her=her) == thesis.curriculum
    assert (fast.td3.max_steps, fast.train.eval_every, fast.train.eval_goals) == (200, 100, 20)


def test_curve_waits_for_every_seed_and_time_to_takes_the_first_crossing():
    rows = [{"seed": s, "episode": e, "env_steps": 100.0 * e + s, "wall_time": 10.0 * e + s, "eval_success": v}
            for s, e, v in [(0, 100, 0.5), (1, 100, 0.6), (0, 200, 0.9), (1, 200, 0.7), (0, 300, 1.0)]]
    pts = tts.curve(rows, seeds=2)
    assert [p["episode"] for p in pts] == [100, 200]  # episode 300: seed 1 has not evaluated yet
    assert pts[1]["eval_success"] == pytest.approx(0.8) and pts[1]["wall_time"] == 2001.0
    assert pts[1]["env_steps"] == pytest.approx(20000.5)
    assert tts.time_to(pts, 0.5)["episode"] == 100
    assert tts.time_to(pts, 0.8) == {"wall_s": 2001.0, "env_steps_per_seed": pytest.approx(20000.5), "episode": 200}
    assert tts.time_to(pts, 0.95) is None


@pytest.mark.parametrize("name", ["sb3-thesis-2", "jax-fast-1", "asp-slow-5", "asp-fast", "asp-fast-5-s1",
                                  "asp-fast-1-2", "asp-fast-1-sx"])
def test_bad_run_names_are_refused(name):
    with pytest.raises(SystemExit, match="expected sb3"):
        tts.main(["--runs", name])


def test_merge_combines_runs_of_separate_invocations_and_refuses_a_bad_file(tmp_path, capsys):
    def result(name, t8):
        return {"name": name, "library": name.split("-")[0], "recipe": name.split("-")[1], "evaluations": 2,
                "final_success": 0.9, "hit_budget": t8 is None, "peak_rss_mib": None,
                "to": {"0.5": None, "0.8": t8 and {"wall_s": t8, "env_steps_per_seed": 1.0, "episode": 100}},
                "curve": [{"episode": 100, "env_steps": 1.0, "wall_time": 5.0, "eval_success": 0.9}]}

    a, b = tmp_path / "a.json", tmp_path / "b.json"
    for path, date, cpu, r in [(a, "2026-12-16T20:00:00", "X", result("asp-fast-5", 181.0)),
                               (b, "2026-12-17T01:00:00", "Y", result("sb3-thesis-1", None))]:
        path.write_text(json.dumps({"info": {"date": date, "cpu": cpu}, "results": [r]}))
    out = tmp_path / "all.json"
    tts.main(["--merge", str(a), str(b), "--json", str(out)])
    d = json.loads(out.read_text())
    assert [(r["name"], r["seeds"], r["machine"]) for r in d["results"]] == [
        ("asp-fast-5", 5, "2026-12-16 X"), ("sb3-thesis-1", 1, "2026-12-17 Y")]
    assert [s["file"] for s in d["merged_from"]] == [str(a), str(b)]
    printed = capsys.readouterr().out
    assert "181" in printed and "hit" in printed
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(SystemExit, match="bad.json: not a bench_time_to_success JSON"):
        tts.main(["--merge", str(tmp_path / "bad.json")])


def test_medians_per_side_count_a_run_that_missed_as_its_budget_and_say_so():
    def result(name, t8, budget=600.0):
        lib, recipe, n, _ = name.split("-")
        return {"name": name, "library": lib, "recipe": recipe, "seeds": int(n), "budget_s": budget,
                "to": {"0.5": {"wall_s": 100.0}, "0.8": t8 and {"wall_s": t8}}}

    rs = [result("asp-fast-1-s0", 200.0), result("asp-fast-1-s1", 300.0), result("asp-fast-1-s2", None),
          result("sb3-fast-1-s0", 500.0), result("sb3-fast-1-s1", None), result("sb3-fast-1-s2", None),
          result("asp-fast-5-s0", 100.0)]
    m = {x["side"]: x for x in tts.medians(rs)}
    assert set(m) == {"asp-fast-1", "sb3-fast-1"}  # one run of a side: no median
    assert m["asp-fast-1"]["to"]["0.8"] == {"wall_s": 300.0, "bound": False, "per_run": [200.0, 300.0, None]}
    assert m["sb3-fast-1"]["to"]["0.8"]["wall_s"] == 600.0 and m["sb3-fast-1"]["to"]["0.8"]["bound"]
    assert m["sb3-fast-1"]["to"]["0.5"] == {"wall_s": 100.0, "bound": False, "per_run": [100.0] * 3}
