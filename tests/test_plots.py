"""Figures from run directories in the trainer's layout (tests/_rundir.py writes synthetic ones)."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from asp_jax import rundir
from asp_jax.apps import plots, runfiles, stats
from tests._rundir import write_run_dir
from tests._tiny import HANG_GUARD_S

C0, C1 = (31, 119, 180), (255, 127, 14)  # matplotlib's first two cycle colours: runs 1 and 2


def _rgb(path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def _pixels(path, rgb, tol=40) -> int:
    return int((np.abs(_rgb(path) - np.array(rgb)).max(axis=-1) < tol).sum())


def _green_red(path) -> tuple[int, int]:
    """Pixels of clearly green and clearly red hue (the curriculum's points are drawn half transparent)."""
    r, g, b = np.moveaxis(_rgb(path), -1, 0)
    return int(((g - r > 40) & (g - b > 30)).sum()), int(((r - g > 60) & (r - b > 60)).sum())


def _check_png(path) -> None:
    with Image.open(path) as img:
        img.verify()
    img = np.asarray(Image.open(path).convert("RGB"))
    assert img.shape[0] > 300 and img.shape[1] > 400, path
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 20, f"{path} looks blank"
    assert (img < 100).all(axis=-1).mean() > 0.002, f"{path} has almost no dark (text/axes) pixels"


def test_compare_two_runs_writes_readable_figures(tmp_path):
    a = write_run_dir(tmp_path / "a", name="asp_dw", env="ur3e", curriculum="asp", seeds=3, episodes=2000)
    b = write_run_dir(tmp_path / "b", name="her", env="ur3e", curriculum="her", seeds=2, episodes=2000,
                      skill=1.5, rng=1)
    out = plots.plot_runs([a, b], tmp_path / "fig")
    names = sorted(p.name for p in out)
    assert names == sorted(["eval_success_vs_episodes.png", "eval_success_vs_env_steps.png",
                            "train_success.png", "alice_episode_length.png", "goal_coverage.png",
                            "curriculum_asp_dw.png"])
    for p in out:
        assert p.parent == tmp_path / "fig"
        _check_png(p)
    for name in ("eval_success_vs_episodes.png", "eval_success_vs_env_steps.png", "train_success.png"):
        assert _pixels(tmp_path / "fig" / name, C0) > 500, f"{name}: first run not drawn"
        assert _pixels(tmp_path / "fig" / name, C1) > 500, f"{name}: second run not drawn"
    # Alice's episode length: only the ASP run (colour of run 1), HER has no Alice
    assert _pixels(tmp_path / "fig" / "alice_episode_length.png", C0) > 500
    assert _pixels(tmp_path / "fig" / "alice_episode_length.png", C1) < 50
    # goal coverage: only the run that logged it (the synthetic ASP run; HER's column is empty)
    assert _pixels(tmp_path / "fig" / "goal_coverage.png", C0) > 500
    assert _pixels(tmp_path / "fig" / "goal_coverage.png", C1) < 50
    cur = tmp_path / "fig" / "curriculum_asp_dw.png"
    green, red = _green_red(cur)
    assert green > 2000 and red > 300, (green, red)


@pytest.mark.parametrize("dim", [1, 2])
def test_pointmass_curriculum(tmp_path, dim):
    run = write_run_dir(tmp_path / "pm", name="pm", env="pointmass", dim=dim, curriculum="asp", seeds=1,
                        episodes=400 if dim == 1 else 2000, eval_every=20, chunk_episodes=100)
    out = {p.name: p for p in plots.plot_runs([run], tmp_path / "fig")}
    cur = out["curriculum_pm.png"]
    _check_png(cur)
    green, red = _green_red(cur)
    assert green > 1000 and red > 20, (green, red)


def test_curriculum_uses_only_alice_goals_and_caps_frames(tmp_path):
    run = write_run_dir(tmp_path / "r", env="pointmass", dim=2, curriculum="asp", seeds=2, episodes=1000,
                        eval_every=100, chunk_episodes=300)
    cur = runfiles.read_curriculum(run)
    assert cur["goal"].shape == (2, 1000, 2) and (np.diff(cur["episode"]) == 1).all()
    fig = plots.curriculum_figure(plots.load_run(run), tmp_path / "c.png", frame_episodes=100, max_frames=3)
    _check_png(fig)
    rnd = write_run_dir(tmp_path / "rnd", env="pointmass", dim=2, curriculum="random", seeds=1, episodes=200)
    assert plots.curriculum_figure(plots.load_run(rnd), tmp_path / "none.png") is None
    assert not (tmp_path / "none.png").exists()


def test_one_row_one_seed_nan_columns_no_curriculum(tmp_path):
    run = write_run_dir(tmp_path / "tiny", name="tiny", curriculum="random", seeds=1, episodes=100,
                        eval_every=100, write_curriculum=False)
    out = plots.plot_runs([run], tmp_path / "fig")
    assert {p.name for p in out} == {"eval_success_vs_episodes.png", "eval_success_vs_env_steps.png",
                                     "train_success.png"}
    for p in out:
        _check_png(p)
    assert _pixels(tmp_path / "fig" / "eval_success_vs_episodes.png", C0) > 30  # the single point
    (row,) = plots.summary_table([run])
    assert row["seeds"] == 1 and row["eval_success_std"] == 0.0 and "eval_return_mean" not in row


def test_summary_table_matches_last_evaluation(tmp_path):
    run = write_run_dir(tmp_path / "r", seeds=3, episodes=500, write_curriculum=False)
    with (run / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    last = [float(r["eval_success"]) for r in rows if r["episode"] == "500"]
    (row,) = plots.summary_table([run])
    assert row["eval_success_mean"] == pytest.approx(np.mean(last))
    assert row["eval_success_std"] == pytest.approx(np.std(last))
    assert row["seeds"] == 3 and row["episode"] == 500 and row["label"] == "exp"


def test_table_at_equal_episodes_compares_runs_of_unequal_length(tmp_path):
    """``--table --at``: each run's per-seed success at episode E, read from its metrics.csv; a run that
    ended before E shows "–" there, and the command prints the same numbers."""
    long = write_run_dir(tmp_path / "long", name="long", seeds=3, episodes=600, write_curriculum=False)
    short = write_run_dir(tmp_path / "short", name="short", seeds=2, episodes=300, write_curriculum=False,
                          rng=1)
    with (long / "metrics.csv").open() as f:
        at300 = [float(r["eval_success"]) for r in csv.DictReader(f) if r["episode"] == "300"]
    rows = plots.summary_table([long, short], at_episodes=(300, 600))
    assert rows[0]["at"][300]["values"] == pytest.approx(at300)
    assert rows[0]["at"][300]["mean"] == pytest.approx(np.mean(at300))
    assert rows[0]["at"][300]["std"] == pytest.approx(np.std(at300))
    assert rows[0]["at"][600]["mean"] == pytest.approx(rows[0]["eval_success_mean"])  # its last evaluation
    assert rows[1]["at"][600]["values"] == [None, None] and np.isnan(rows[1]["at"][600]["mean"])
    table = plots.markdown_table(rows, (300, 600)).splitlines()
    assert table[0].startswith("eval success: mean ± population std over seeds, BCa bootstrap 95 % CI")
    assert table[2] == ("| run | seeds | eval success at 300 | eval success at 600 | last evaluation (episode) "
                        "| IQM at 600 |")
    cells = [c.strip() for c in table[4].split("|")[1:-1]]
    assert cells[:2] == ["long", "3"]
    lo, hi = stats.bootstrap_ci(at300)
    assert cells[2].startswith(f"{np.mean(at300):.2f} ± {np.std(at300):.2f}, CI [{lo:.2f}, {hi:.2f}] (")
    assert [c.strip() for c in table[5].split("|")[1:-1]][3] == "–"
    out = subprocess.run([sys.executable, "-m", "asp_jax.apps.cli", "plot", str(long), str(short), "--table",
                          "--at", "300,600"], capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines() == table
    bad = subprocess.run([sys.executable, "-m", "asp_jax.apps.cli", "plot", str(long), "--table", "--at", "x"],
                         capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert bad.returncode == 2 and "expected episode counts like 4000,10000" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_table_of_another_metrics_column(tmp_path, capsys):
    """``--table --metric goal_coverage``: the same table over that column (NaN rows, here the random-goal
    run's, are "–"); an unknown column, or --metric / --at without --table, is one line."""
    from asp_jax.apps import cli

    asp = write_run_dir(tmp_path / "asp", name="asp", seeds=3, episodes=600, write_curriculum=False)
    rnd = write_run_dir(tmp_path / "rnd", name="rnd", curriculum="random", seeds=2, episodes=600,
                        write_curriculum=False, rng=1)
    with (asp / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    at300 = [float(r["goal_coverage"]) for r in rows if r["episode"] == "300"]
    last = [float(r["goal_coverage"]) for r in rows if r["episode"] == "600"]
    a, r = plots.summary_table([asp, rnd], at_episodes=(300,), column="goal_coverage")
    assert a["at"][300]["values"] == pytest.approx(at300) and a["goal_coverage_mean"] == pytest.approx(np.mean(last))
    assert r["at"][300]["values"] == [None, None] and np.isnan(r["goal_coverage_mean"])
    assert cli.main(["plot", str(asp), str(rnd), "--table", "--at", "300", "--metric", "goal_coverage"]) == 0
    table = capsys.readouterr().out.strip().splitlines()
    assert table == plots.markdown_table([a, r], (300,)).splitlines()
    assert table[2] == "| run | seeds | goal coverage at 300 | last evaluation (episode) | IQM at 300 |"
    assert table[5].split("|")[3].strip() == "–"
    for argv, msg in ((["--table", "--metric", "goal_cover"], "not a metrics.csv column"),
                      (["--metric", "goal_coverage"], "add --table"), (["--at", "300"], "add --table")):
        assert cli.main(["plot", str(asp), *argv]) == 2
        err = capsys.readouterr().err
        assert msg in err and len(err.strip().splitlines()) == 1, err


def test_duplicate_names_get_distinct_labels(tmp_path):
    a = write_run_dir(tmp_path / "x" / "run", name="same", seeds=1, episodes=200, write_curriculum=False)
    b = write_run_dir(tmp_path / "y" / "run", name="same", seeds=1, episodes=200, write_curriculum=False)
    c = write_run_dir(tmp_path / "other", name="same", seeds=1, episodes=200, write_curriculum=False)
    labels = [r.label for r in plots.load_runs([a, b, c])]
    assert len(set(labels)) == 3 and all(lbl.startswith("same") for lbl in labels)
    assert "n=1 seed)" in plots.load_run(a).legend()


def test_missing_metrics_names_the_file(tmp_path):
    (tmp_path / "empty_run").mkdir()
    with pytest.raises(FileNotFoundError, match=r"empty_run/metrics\.csv"):
        plots.plot_runs([tmp_path / "empty_run"], tmp_path / "fig")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        plots.summary_table([tmp_path / "nope"])


def test_bad_metrics_are_clear_errors(tmp_path):
    run = write_run_dir(tmp_path / "r", seeds=1, episodes=200, write_curriculum=False)
    (run / "metrics.csv").write_text("seed,episode\n0,100\n")
    with pytest.raises(ValueError, match="missing column.*env_steps"):
        plots.load_run(run)
    (run / "metrics.csv").write_text(",".join(rundir.METRIC_COLUMNS) + "\n")
    with pytest.raises(ValueError, match="no evaluation rows"):
        plots.load_run(run)


def test_moving_average_centred_nan_aware():
    y = np.array([0.0, 0.0, 0.0, 0.0, 10.0])
    np.testing.assert_allclose(plots.moving_average(y), [0, 0, 2, 2.5, 10 / 3])
    np.testing.assert_allclose(plots.moving_average(np.array([4.0])), [4.0])
    out = plots.moving_average(np.array([[1.0, np.nan, 3.0], [np.nan, np.nan, np.nan]]), window=3)
    np.testing.assert_allclose(out[0], [1.0, 2.0, 3.0])
    assert np.isnan(out[1]).all()
