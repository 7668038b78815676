"""bench/bench_time_to_success.py's parent logic: the SB3 settings it derives from our configs, mean
curves over seeds, time to a threshold and run-name validation (the runs themselves are benchmarks)."""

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
    assert fast.env == thesis.env and fast.curriculum == thesis.curriculum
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


@pytest.mark.parametrize("name", ["sb3-thesis-2", "jax-fast-1", "asp-slow-5", "asp-fast"])
def test_bad_run_names_are_refused(name):
    with pytest.raises(SystemExit, match="expected sb3"):
        tts.main(["--runs", name])
