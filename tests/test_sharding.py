"""Seeds sharded over devices and processes give the single-device result.

Each test runs in fresh Python processes because the CPU device count (``--devices``, i.e. XLA's
``--xla_force_host_platform_device_count``) and ``jax.distributed`` must be set before jax starts.
"""

import csv
import json
import os
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from asp_jax import config as C
from asp_jax.sharding import seed_devices
from tests._tiny import HANG_GUARD_S, TINY_ASP
from tests._xla import TEST_XLA_FLAGS

TINY = C.apply_overrides(TINY_ASP, {"name": "shard"})
NUMERIC = ("eval_success", "train_success", "alice_ep_len", "td3_critic_loss", "td3_q", "ppo_loss")


def _env(tmp_path: Path) -> dict:
    env = dict(os.environ)  # with the suite's compilation cache (conftest.py)
    env["XLA_FLAGS"] = TEST_XLA_FLAGS  # not the parent's: each child sets its own device count
    return env


def _config(tmp_path: Path, **overrides) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(C.dump(C.from_dict(C.apply_overrides(TINY, overrides))))
    return path


def _train(args: list[str], env: dict) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "asp_jax.apps.cli", "train", *args, "--no-progress", "--no-plots"],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait(procs: list[subprocess.Popen], timeout: int = HANG_GUARD_S) -> list[str]:
    outs = []
    try:
        for p in procs:
            out, err = p.communicate(timeout=timeout)
            assert p.returncode == 0, f"exit {p.returncode}\n{out}\n{err}"
            outs.append(out)
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    return outs


def _rows(run: Path) -> list[dict]:
    with open(run / "metrics.csv") as f:
        return list(csv.DictReader(f))


def _assert_same_metrics(a: Path, b: Path) -> None:
    ra, rb = _rows(a), _rows(b)
    assert [(r["seed"], r["episode"], r["env_steps"]) for r in ra] == \
        [(r["seed"], r["episode"], r["env_steps"]) for r in rb]
    for col in NUMERIC:
        np.testing.assert_allclose([float(r[col]) for r in ra], [float(r[col]) for r in rb], rtol=1e-3, atol=1e-4,
                                   err_msg=col)


def test_seed_devices_divides_the_seeds():
    assert seed_devices(5, 2) == 1 and seed_devices(6, 4) == 3 and seed_devices(2, 8) == 2
    assert seed_devices(8, 8) == 8 and seed_devices(1, 4) == 1


@pytest.fixture(scope="module")
def one_and_two(tmp_path_factory):
    """The tiny ASP run (2 seeds, 3 chunks) on one device and on two, trained side by side."""
    tmp = tmp_path_factory.mktemp("shard")
    cfg, env = _config(tmp, **{"train.episodes": 24}), _env(tmp)
    one, two = tmp / "one", tmp / "two"
    _wait([_train([str(cfg), "--out", str(one), "--devices", "1"], env),
           _train([str(cfg), "--out", str(two), "--devices", "2"], env)])
    return cfg, env, one, two


def test_two_devices_equal_one_and_resume_across_device_counts(one_and_two):
    cfg, env, one, two = one_and_two
    assert json.loads((one / "summary.json").read_text())["devices"] == 1
    assert json.loads((two / "summary.json").read_text())["devices"] == 2
    _assert_same_metrics(one, two)
    # interrupted after chunk 2 on 2 devices, resumed on 1: the same run
    resumed = two.parent / "two_resumed"
    shutil.copytree(two, resumed)
    shutil.rmtree(resumed / "checkpoints" / "3")
    _wait([_train(["--resume", str(resumed), "--devices", "1"], env)])
    _assert_same_metrics(one, resumed)
    assert json.loads((resumed / "summary.json").read_text())["devices"] == 1


def test_one_seed_with_its_episodes_split_over_two_devices_equals_one_device(tmp_path):
    cfg, env = _config(tmp_path, **{"train.seeds": 1}), _env(tmp_path)
    one, split = tmp_path / "one", tmp_path / "split"
    _wait([_train([str(cfg), "--out", str(one), "--devices", "1"], env),
           _train([str(cfg), "--out", str(split), "--devices", "2", "--split-episodes"], env)])
    assert json.loads((split / "summary.json").read_text())["devices"] == 2
    _assert_same_metrics(one, split)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_two_processes_train_one_program(one_and_two, tmp_path):
    cfg, env, ref, _ = one_and_two
    multi = tmp_path / "multi"
    addr = f"127.0.0.1:{_free_port()}"
    procs = [_train([str(cfg), "--out", str(multi), "--devices", "1", "--coordinator", addr,
                     "--num-processes", "2", "--process-id", str(i)], env) for i in range(2)]
    outs = _wait(procs)
    assert "final_eval_success_mean" in outs[0] and "final_eval_success_mean" not in outs[1]
    _assert_same_metrics(ref, multi)  # one metrics file, each (seed, episode) row once
    assert json.loads((multi / "summary.json").read_text())["devices"] == 2
    steps = sorted(int(p.name) for p in (multi / "checkpoints").iterdir() if p.name.isdigit())
    assert steps == [2, 3]  # the last two (orbax keeps 2)
    # the checkpoint written by two processes loads in this (one-device) process
    from asp_jax.apps import policy

    for seed in (0, 1):
        pol = policy.load(multi, seed=seed)
        assert np.all(np.isfinite(pol.act(np.zeros(1, np.float32), np.full(1, 0.5, np.float32))))
