"""The command line as a user runs it: help, train a tiny config, eval, plot, the policy outside JAX."""

import csv
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from asp_jax.apps import cli, policy
from tests._tiny import HANG_GUARD_S

TINY = """
name: tiny_cli
env: {name: pointmass, dim: 2}
ppo: {hidden: 16, max_steps: 8, epochs: 2}
td3: {hidden: 16, max_steps: 10, batch_size: 16, buffer_size: 500, train_freq: 2, train_freq_unit: episode}
curriculum: {name: asp, asp: {alice_reward: time}}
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
    assert "td3.actor_lr" in out and "curriculum.asp.alice_reward" in out
    assert cli.main(["train", str(tmp_path / "missing.yaml")]) == 2
    assert "cannot read config file" in capsys.readouterr().err


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli")
    cfg = d / "tiny.yaml"
    cfg.write_text(TINY)
    assert cli.main(["train", str(cfg), "--out", str(d / "run"), "--no-progress", "--tensorboard",
                     "--set", "td3.expl_noise=0.3"]) == 0
    return d / "run"


def _scalars(event_dir) -> dict[str, list[tuple[int, float]]]:
    """tag -> [(step, value)] of every TFRecord event file in ``event_dir`` (length, crc, Event, crc)."""
    import struct

    from tensorboardX.proto import event_pb2

    out: dict[str, list] = {}
    for f in sorted(event_dir.glob("events.out.tfevents.*")):
        data, i = f.read_bytes(), 0
        while i < len(data):
            (n,) = struct.unpack("<Q", data[i:i + 8])
            event = event_pb2.Event.FromString(data[i + 12:i + 12 + n])
            i += 12 + n + 4
            for v in event.summary.value:
                out.setdefault(v.tag, []).append((event.step, v.simple_value))
    return out


def test_tensorboard_holds_the_metrics(run_dir):
    """``--tensorboard`` writes every chunk's eval success (mean over seeds and per seed) next to metrics.csv."""
    rows = list(csv.DictReader(open(run_dir / "metrics.csv")))
    tags = _scalars(run_dir / "tensorboard")
    for seed in (0, 1):
        got = tags[f"eval_success/seed_{seed}"]
        want = [(int(r["episode"]), float(r["eval_success"])) for r in rows if r["seed"] == str(seed)]
        assert [s for s, _ in got] == [s for s, _ in want] == [8, 16]
        assert [v for _, v in got] == pytest.approx([v for _, v in want])
    mean = [np.mean([float(r["eval_success"]) for r in rows if r["episode"] == str(ep)]) for ep in (8, 16)]
    assert [s for s, _ in tags["eval_success"]] == [8, 16]
    assert [v for _, v in tags["eval_success"]] == pytest.approx(mean)
    assert {"bob_ep_len", "td3_critic_loss", "alice_ep_len"} <= set(tags)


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
    assert a.shape == (2,) and np.all(np.abs(a) <= 1.0)  # policy units (the gym test below pins them)
    batch = pi.act(np.zeros((3, 2)), np.array([1.0, -1.0]))
    np.testing.assert_allclose(batch[0], a, rtol=1e-5)
    with pytest.raises(ValueError, match="goal-conditioned"):
        pi.act(np.zeros(2))
    with pytest.raises(ValueError, match="trailing shape"):
        pi.act(np.zeros(3), np.zeros(2))
    with pytest.raises(Exception, match="no seed 7"):
        policy.load(run_dir, seed=7)



def test_policy_act_drives_the_gym_env_as_training_did(run_dir):
    """``act``'s output goes straight into our Gymnasium env and moves it as Bob's deterministic in-graph
    episode (``rollout.bob_episode``) moved the JAX env. With ``act`` in the env's units (before) each
    gym step moved 0.05x as far: 0.0025 instead of up to 0.05."""
    import gymnasium
    import jax

    import asp_jax.apps.gym  # noqa: F401  (registers the envs)
    from asp_jax import train
    from asp_jax.agents import td3
    from asp_jax.rollout import bob_episode

    prog, state, _ = train.restore(run_dir)
    bob = jax.tree.map(lambda x: x[1], state.bob)  # seed 1 (train.seed 0)
    init, goal = np.array([0.3, -0.2], np.float32), np.array([-0.6, 0.8], np.float32)  # 1.35 apart
    T = prog.cfg.td3.max_steps  # 10 steps of at most 0.05: the goal stays out of reach
    s0 = prog.env.reset(jax.random.PRNGKey(0), init=init, goal=goal)
    traj, _, _ = bob_episode(prog.env, lambda o, _k: td3.act(prog.bob_spec, bob, o), s0, goal, T,
                             jax.random.PRNGKey(1))
    assert bool(np.all(traj.mask))
    in_graph = np.asarray(traj.next_obs)  # [T, 2]
    assert np.abs(in_graph[-1] - init).max() > 0.05  # the policy moves the point mass
    pi = policy.load(run_dir, seed=1)
    env = gymnasium.make("asp_jax/PointMass2D-v0")
    obs, _ = env.reset(seed=0, options={"init": init, "goal": goal})
    for t in range(T):
        obs, _, terminated, truncated, _ = env.step(pi.act(obs["observation"], obs["desired_goal"]))
        np.testing.assert_allclose(obs["observation"], in_graph[t], rtol=0, atol=1e-5, err_msg=f"step {t}")
        assert not (terminated or truncated)

def test_resume_refuses_overrides(run_dir, capsys):
    assert cli.main(["train", "--resume", str(run_dir), "--set", "td3.actor_lr=1"]) == 2
    assert "give no CONFIG" in capsys.readouterr().err
    assert cli.main(["train", str(run_dir / "config.yaml"), "--episodes", "32"]) == 2
    assert "--episodes extends a run given with --resume" in capsys.readouterr().err
    assert cli.main(["train", "--resume", str(run_dir), "--episodes", "0"]) == 2
    assert "must be >= 1" in capsys.readouterr().err


def _one_line_error(code, capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and err.startswith("asp-jax: error: "), (code, err)
    return err


def test_impossible_buffer_is_one_line_and_leaves_no_run_directory(tmp_path, capsys):
    """10^12 transitions (TB of RAM): refused before the run directory is made."""
    config = tmp_path / "tiny.yaml"
    config.write_text(TINY)
    out = tmp_path / "run"
    code = cli.main(["train", str(config), "--out", str(out), "--no-progress", "--set",
                     "td3.buffer_size=1000000000000"])
    assert "replay buffer needs" in _one_line_error(code, capsys)
    assert not out.exists()
    # a demonstration buffer that cannot fit beside a small replay is refused the same way
    code = cli.main(["train", str(config), "--out", str(out), "--no-progress", "--set", "curriculum.name=asp",
                     "--set", "curriculum.asp.demo_buffer=true",
                     "--set", "curriculum.asp.demo_buffer_size=1000000000000"])
    assert "of sum tree and demonstration buffer" in _one_line_error(code, capsys)
    assert not out.exists()


def test_an_out_directory_that_cannot_be_made_is_one_line(tmp_path, capsys):
    config = tmp_path / "tiny.yaml"
    config.write_text(TINY)
    code = cli.main(["train", str(config), "--out", "/proc/nope/run", "--tensorboard", "--no-progress"])
    assert "/proc/nope/run: cannot create the run directory" in _one_line_error(code, capsys)


def test_single_task_configs_are_refused_in_one_line(tmp_path, capsys):
    """Pendulum is learner validation in bench/: ``train`` refuses its config before making a run directory,
    and a single-task run directory of an older version (curriculum none, train.agent) is refused by every
    reader."""
    out = tmp_path / "run"
    code = cli.main(["train", "bench/configs/pendulum_td3.yaml", "--out", str(out), "--no-progress"])
    assert "bench/validate_learners.py" in _one_line_error(code, capsys)
    assert not out.exists()
    old = tmp_path / "old"
    old.mkdir()
    (old / "config.yaml").write_text("env: {name: pendulum}\ncurriculum: {name: none}\ntrain: {agent: td3, "
                                     "episodes: 10, num_envs: 1, eval_every: 10}\nppo: {rollout_steps: 2048}\n")
    (old / "metrics.csv").write_text("seed,episode,env_steps,wall_time,eval_return\n0,10,2000,1.0,-900\n")
    for name, command in COMMANDS.items():
        err = _one_line_error(cli.main(command(old)), capsys)
        assert ("bench/validate_learners.py" if name != "plot" else "eval_success") in err, (name, err)
    with pytest.raises(Exception, match="bench/validate_learners.py"):
        policy.load(old)


CORRUPT = {  # name -> (file, bytes, or a function of the file's text)
    "config not YAML": ("config.yaml", b"td3: [hidden: 16\n"),
    "config binary": ("config.yaml", b"\x00\xff\xfe\x80 not text"),
    "config a list": ("config.yaml", b"- td3\n- ppo\n"),
    "metrics binary": ("metrics.csv", b"\x00\xff\xfe\x80 not text"),
    "metrics truncated row": ("metrics.csv", lambda t: t[: len(t) - len(t.splitlines()[-1]) // 2 - 1]),
    "metrics not a number": ("metrics.csv", lambda t: t.replace("\n1,8,", "\n1,eight,", 1)),
    "metrics no header": ("metrics.csv", lambda t: "\n".join(t.splitlines()[1:]) + "\n"),
}
COMMANDS = {
    "plot": lambda d: ["plot", str(d), "--out", str(d / "p")],
    "eval": lambda d: ["eval", str(d), "--goals", "2"],
    "render": lambda d: ["render", str(d), "--out", str(d / "v.mp4")],
    "resume": lambda d: ["train", "--resume", str(d), "--no-progress", "--no-plots"],
}
# eval and render read config.yaml and the checkpoints, never metrics.csv
CASES = [(c, cmd) for c in CORRUPT for cmd in COMMANDS if CORRUPT[c][0] == "config.yaml" or cmd in ("plot", "resume")]


@pytest.mark.parametrize("case,command", CASES)
def test_corrupt_run_file_is_one_line(case, command, run_dir, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(run_dir, run)
    name, content = CORRUPT[case]
    path = run / name
    if callable(content):
        content = content(path.read_text()).encode()
        assert content != (run_dir / name).read_bytes()
    path.write_bytes(content)
    before = {f: (run / f).read_bytes() for f in ("config.yaml", "metrics.csv")}
    err = _one_line_error(cli.main(COMMANDS[command](run)), capsys)
    assert name in err
    assert {f: (run / f).read_bytes() for f in before} == before  # nothing rewritten


def test_ctrl_c_exits_at_once_while_a_compiled_computation_still_runs():
    """``asp-jax`` (``cli.console``) after Ctrl-C: exit code 130 without waiting for XLA. The process here has
    dispatched a computation that never ends (a loop whose condition stays true), so a normal interpreter
    exit would wait forever and only the hang guard would end the test."""
    code = (
        "import jax, jax.numpy as jnp\n"
        "from asp_jax.apps import cli\n"
        "forever = jax.jit(lambda x: jax.lax.while_loop(lambda v: v[0] > -1.0, lambda v: v + 1.0, x))\n"
        "pending = forever(jnp.zeros(4096))  # dispatched asynchronously (a scalar one would run inline)\n"
        "cli.main = lambda: (print('asp-jax: interrupted', flush=True), 130)[1]\n"
        "cli.console()\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert proc.returncode == 130, proc.stderr[-2000:]
    assert "interrupted" in proc.stdout
