"""Config loading and validation: bad input exits with one clear line, no traceback."""

import subprocess
import sys
from pathlib import Path

import pytest

from asp_jax import config as C
from tests._tiny import HANG_GUARD_S

REPO = Path(__file__).resolve().parents[1]


def write(tmp_path, text, name="exp.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_defaults_and_name(tmp_path):
    cfg = C.load(write(tmp_path, "train: {episodes: 200}\n"))
    assert cfg.train.episodes == 200 and cfg.name == "exp"
    assert cfg.ppo.lr == 1e-3 and cfg.td3.actor_lr == 1e-4  # Table 6.1


def test_roundtrip_dump_load(tmp_path):
    cfg = C.load(write(tmp_path, "env: {name: pointmass, dim: 1}\ncurriculum: {name: asp}\n"))
    again = C.load(write(tmp_path, C.dump(cfg), "again.yaml"))
    assert again == cfg


def test_overrides(tmp_path):
    p = write(tmp_path, "td3: {actor_lr: 0.001}\n")
    cfg = C.load(p, ["td3.actor_lr=3e-4", "curriculum.name=her", "td3.buffer_size=1e5"])
    assert cfg.td3.actor_lr == 3e-4 and cfg.curriculum.name == "her" and cfg.td3.buffer_size == 100000
    assert cfg.replace(**{"train.seeds": 3}).train.seeds == 3


@pytest.mark.parametrize(
    "text, overrides, expect",
    [
        ("td3: {actor_lr: -0.1}\n", [], r"td3\.actor_lr = -0\.1: must be > 0"),
        ("td3: {batch_size: 0}\n", [], r"td3\.batch_size = 0: must be >= 1"),
        ("td3: {batch_size: 12.5}\n", [], r"td3\.batch_size = 12\.5: expected an integer"),
        ("td3: {lr: 0.1}\n", [], r"unknown field 'td3\.lr'"),
        ("bogus: 1\n", [], r"unknown field 'bogus'"),
        ("env: {name: cartpole}\n", [], r"env\.name = 'cartpole': must be one of"),
        ("curriculum: {name: magic}\n", [], r"curriculum\.name = 'magic': must be one of"),
        ("ppo: {gamma: 1.5}\n", [], r"ppo\.gamma = 1\.5: must be >= 0\.0 and <= 1\.0"),
        ("ppo: {lr: fast}\n", [], r"ppo\.lr = 'fast': expected a number"),
        ("", ["td3.gamma"], r"expected KEY=VALUE"),
        ("", ["train.num_envs=7"], r"train\.eval_every = 100: must be a multiple of train\.num_envs"),
        ("env: {name: pendulum}\n", [], r"pendulum is not goal-conditioned"),
        ("td3: [1, 2]\n", [], r"td3 must be a mapping"),
        ("curriculum: {name: asp, hindsight: true, her_k: 0}\n", [], r"hindsight = true needs .* her_k 0"),
        ("curriculum: {name: vds}\ntd3: {algo: ddpg}\n", [], r"vds' scores goals .* td3\.algo = 'ddpg' has one"),
        ("curriculum: {name: vds, vds_candidates: 0}\n", [], r"curriculum\.vds_candidates = 0: must be >= 1"),
        ("curriculum: {name: mega, mega_bandwidth: 0}\n", [], r"curriculum\.mega_bandwidth = 0\.0: must be > 0"),
        ("td3: {per_alpha: 1.5}\n", [], r"td3\.per_alpha = 1\.5: must be >= 0\.0 and <= 1\.0"),
        ("curriculum: {name: random, demo_buffer: true}\n", [], r"demo_buffer = true needs curriculum\.name 'asp'"),
        ("curriculum: {name: asp, demo_buffer: true, behaviour_cloning: true}\n", [], r"behaviour_cloning false"),
        ("curriculum: {name: asp, demo_buffer: true, demo_batch: 128}\n", [], r"demo_batch < td3\.batch_size"),
        ("curriculum: {name: asp, alices: svpg, num_alices: 3}\n", [], r"alices = 'svpg' needs .* dividing train"),
        ("curriculum: {name: asp, alices: svpg, num_alices: 2, alice_updates: episode}\n", [], r"svpg' needs"),
        ("td3: {bc_coef: 0.5}\n", [], r"td3\.bc_coef = 0\.5: the imitation loss needs curriculum\.demo_buffer"),
        # a repeated key is refused (PyYAML would keep the last), at any depth
        ("td3: {actor_lr: 0.1}\ntd3: {critic_lr: 0.1}\n", [],
         r"not valid YAML \(line 2.*duplicate key 'td3' \(first at line 1\)"),
        ("td3:\n  hidden: 8\n  hidden: 16\n", [], r"duplicate key 'hidden'"),
        # a name names the run's folder: it may not climb out of runs/
        ("name: ../../../escape\n", [], r"name = '\.\./\.\./\.\./escape': must be a plain name"),
        ("", ["name=a/b"], r"name = 'a/b': must be a plain name"),
    ],
)
def test_validation_errors(tmp_path, text, overrides, expect):
    p = write(tmp_path, text)
    with pytest.raises(C.ConfigError, match=expect) as err:
        C.load(p, overrides)
    msg = str(err.value)
    assert "\n" not in msg  # one line, also for --set errors (the old `and ... or overrides` skipped them)
    assert str(p) in msg or (overrides and f"--set {overrides[0]!r}" in msg)  # names the file or the --set


def test_unreadable_and_invalid_yaml(tmp_path):
    with pytest.raises(C.ConfigError, match="cannot read config file"):
        C.load(tmp_path / "missing.yaml")
    with pytest.raises(C.ConfigError, match=r"not valid YAML \(line 2"):
        C.load(write(tmp_path, "a: 1\n b: [\n"))


def test_every_shipped_config_is_valid():
    files = sorted((REPO / "configs").glob("*.yaml"))
    assert files, "configs/ has no experiments"
    for f in files:
        C.load(f)


def test_asp_window_her_config_is_b7_plus_hindsight():
    # RESULTS.md reads ur3e_sparse_asp_window_her as "B.7 with HER"; no other value may drift
    b7, her = (C.to_dict(C.load(REPO / "configs" / f)) for f in ("ur3e_sparse_asp_window.yaml",
                                                                 "ur3e_sparse_asp_window_her.yaml"))
    assert her["curriculum"].pop("hindsight") is True and b7["curriculum"].pop("hindsight") is False
    assert (her.pop("name"), b7.pop("name")) == ("ur3e_sparse_asp_window_her", "ur3e_sparse_asp_window")
    assert her == b7


def test_issue_20_replay_configs_differ_from_their_asp_configs_only_in_the_replay():
    """RESULTS reads ur3e_sparse_asp_per as B.5 with prioritized replay and ur3e_sparse_asp_demo as B.6 with the
    demonstration buffer in place of behavioural cloning; no other value may drift."""
    load = lambda f: C.to_dict(C.load(REPO / "configs" / f))
    asp, per = load("ur3e_sparse_asp.yaml"), load("ur3e_sparse_asp_per.yaml")
    for k in ("per_alpha", "per_beta", "per_recent", "per_recent_window"):
        asp["td3"].pop(k), per["td3"].pop(k)
    asp.pop("name"), per.pop("name")
    assert per == asp
    bc, demo = load("ur3e_sparse_asp_bc.yaml"), load("ur3e_sparse_asp_demo.yaml")
    assert bc["curriculum"].pop("behaviour_cloning") and not demo["curriculum"].pop("behaviour_cloning")
    for section, keys in (("curriculum", ("demo_buffer", "demo_buffer_size", "demo_batch")), ("td3", ("bc_coef",))):
        for k in keys:
            bc[section].pop(k), demo[section].pop(k)
    bc.pop("name"), demo.pop("name")
    assert demo == bc


def test_svpg_configs_differ_from_their_baselines_only_in_the_alices():
    load = lambda f: C.to_dict(C.load(REPO / "configs" / f))
    for base, svpg in (("pointmass_2d_two_alices.yaml", "pointmass_2d_svpg.yaml"),
                       ("ur3e_sparse_asp.yaml", "ur3e_sparse_asp_svpg.yaml")):
        a, b = load(base), load(svpg)
        assert b["curriculum"].pop("alices") == "svpg" and a["curriculum"].pop("alices") == "turns"
        assert b["curriculum"].pop("alice_updates") == "iteration"
        a["curriculum"].pop("alice_updates")
        for k in ("num_alices", "svpg_temperature"):
            a["curriculum"].pop(k), b["curriculum"].pop(k)
        a.pop("name"), b.pop("name")
        assert a == b


def test_cli_bad_config_exits_with_one_line(tmp_path):
    p = write(tmp_path, "td3: {actor_lr: -1}\n")
    r = subprocess.run(
        [sys.executable, "-m", "asp_jax.cli", "config", str(p)], capture_output=True, text=True, timeout=HANG_GUARD_S
    )
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "td3.actor_lr = -1.0: must be > 0" in lines[0] and "Traceback" not in r.stderr
