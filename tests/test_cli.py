"""The command line as a user runs it: help, train a tiny config, eval, plot, the policy outside JAX."""

import csv
import json
import shutil

import numpy as np
import pytest
from PIL import Image

from asp_jax import cli, policy

TINY = """
name: tiny_cli
env: {name: pointmass, dim: 2}
ppo: {hidden: 16, max_steps: 8, epochs: 2}
td3: {hidden: 16, max_steps: 10, batch_size: 16, buffer_size: 500, train_freq: 2, train_freq_unit: episode}
curriculum: {name: asp, alice_reward: time}
train: {episodes: 16, num_envs: 4, eval_every: 8, eval_goals: 5, seeds: 2}
"""


@pytest.mark.parametrize("cmd", ["train", "eval", "plot", "render", "config", "envs", "bench"])
def test_help(cmd, capsys):
    with pytest.raises(SystemExit) as e:
        cli.main([cmd, "--help"])
    assert e.value.code == 0
    assert "usage: asp-jax" in capsys.readouterr().out


def test_config_fields_and_errors(tmp_path, capsys):
    assert cli.main(["config", "--fields"]) == 0
    out = capsys.readouterr().out
    assert "td3.actor_lr" in out and "curriculum.alice_reward" in out
    assert cli.main(["train", str(tmp_path / "missing.yaml")]) == 2
    assert "cannot read config file" in capsys.readouterr().err


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli")
    cfg = d / "tiny.yaml"
    cfg.write_text(TINY)
    assert cli.main(["train", str(cfg), "--out", str(d / "run"), "--no-progress", "--set", "td3.expl_noise=0.3"]) == 0
    return d / "run"


def test_train_writes_a_complete_run(run_dir):
    for f in ("config.yaml", "versions.json", "metrics.csv", "summary.json"):
        assert (run_dir / f).is_file(), f
    rows = list(csv.DictReader(open(run_dir / "metrics.csv")))
    assert len(rows) == 4
    summary = json.loads((run_dir / "summary.json").read_text())
    last = [float(r["eval_success"]) for r in rows if r["episode"] == "16"]
    assert summary["final_eval_success_mean"] == pytest.approx(np.mean(last))
    pngs = sorted((run_dir / "plots").glob("*.png"))
    assert pngs, "the main job ends with plots"
    for p in pngs:
        im = Image.open(p)
        rgb = np.asarray(im.convert("RGB")).reshape(-1, 3)
        assert im.size[0] > 300 and len(np.unique(rgb, axis=0)) > 20
    saved = (run_dir / "config.yaml").read_text()
    assert "td3:\n" in saved and "expl_noise: 0.3" in saved


def test_eval_reproduces_last_evaluation(run_dir, capsys, tmp_path):
    out = tmp_path / "eval.json"
    assert cli.main(["eval", str(run_dir), "--goals", "6", "--json", str(out)]) == 0
    res = json.loads(out.read_text())
    rows = list(csv.DictReader(open(run_dir / "metrics.csv")))
    trainer = {int(r["seed"]): float(r["eval_success"]) for r in rows if r["episode"] == "16"}
    assert {int(k): v for k, v in res["last_evaluation_reproduced"].items()} == pytest.approx(trainer)
    assert len(res["rows"]) == 2 * 2  # seeds x (home, random)
    assert all(0.0 <= r["action_change"] <= 2.0 for r in res["rows"])  # 1-D actions in [-1, 1]
    printed = capsys.readouterr().out
    assert all(w in printed for w in ("time to", "distance", "change")) and "…" not in printed


def test_eval_loads_a_checkpoint_written_under_another_episode_total(run_dir, tmp_path, capsys):
    # `train --resume DIR --episodes M` rewrites config.yaml before it runs; stopped before its first new
    # checkpoint (or with no chunk left to run), the latest checkpoint still holds the old total.
    run = tmp_path / "run"
    shutil.copytree(run_dir, run)
    assert cli.main(["train", "--resume", str(run), "--episodes", "24", "--no-progress"]) == 0
    shutil.rmtree(run / "checkpoints" / "3")  # as if stopped during chunk 3
    assert "episodes: 24" in (run / "config.yaml").read_text()
    code = cli.main(["eval", str(run), "--goals", "2", "--json", str(tmp_path / "e.json")])
    assert code == 0, capsys.readouterr().err
    assert json.loads((tmp_path / "e.json").read_text())["episodes"] == 16


def test_plot_command_compares_runs(run_dir, tmp_path, capsys):
    assert cli.main(["plot", str(run_dir), str(run_dir), "--out", str(tmp_path / "p")]) == 0
    assert (tmp_path / "p" / "eval_success_vs_episodes.png").is_file()
    assert cli.main(["plot", str(tmp_path)]) == 2
    assert "no metrics.csv" in capsys.readouterr().err


def test_policy_load_acts_outside_jax(run_dir):
    pi = policy.load(run_dir, seed=1)
    a = pi.act(np.zeros(2), np.array([1.0, -1.0]))
    assert a.shape == (2,) and np.all(np.abs(a) <= 0.05 + 1e-7)  # point-mass units
    batch = pi.act(np.zeros((3, 2)), np.array([1.0, -1.0]))
    np.testing.assert_allclose(batch[0], a, rtol=1e-5)
    with pytest.raises(ValueError, match="goal-conditioned"):
        pi.act(np.zeros(2))
    with pytest.raises(ValueError, match="trailing shape"):
        pi.act(np.zeros(3), np.zeros(2))
    with pytest.raises(Exception, match="no seed 7"):
        policy.load(run_dir, seed=7)


def test_resume_refuses_overrides(run_dir, capsys):
    assert cli.main(["train", "--resume", str(run_dir), "--set", "td3.actor_lr=1"]) == 2
    assert "give no CONFIG" in capsys.readouterr().err
    assert cli.main(["train", str(run_dir / "config.yaml"), "--episodes", "32"]) == 2
    assert "--episodes extends a run given with --resume" in capsys.readouterr().err
    assert cli.main(["train", "--resume", str(run_dir), "--episodes", "0"]) == 2
    assert "must be >= 1" in capsys.readouterr().err
