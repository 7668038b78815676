"""Config loading and validation: bad input exits with one clear line, no traceback."""

import subprocess
import sys
from pathlib import Path

import pytest

from asp_jax import config as C
from tests._bench import load as load_bench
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
        ("curriculum: {name: none}\n", [], r"single-task learner validation .* bench/validate_learners\.py"),
        ("train: {agent: td3}\n", [], r"train\.agent is now single_task\.agent of bench/single_task\.py"),
        ("ppo: {rollout_steps: 64}\n", [], r"ppo\.rollout_steps is now single_task\.rollout_steps"),
        ("td3: [1, 2]\n", [], r"td3 must be a mapping"),
        ("curriculum: {name: asp, hindsight: true, her: {k: 0}}\n", [],
         r"hindsight = true needs curriculum\.her\.k >= 1 \(got 0\)"),
        ("curriculum: {name: vds}\ntd3: {algo: ddpg}\n", [], r"vds' scores goals .* td3\.algo = 'ddpg' has one"),
        ("curriculum: {name: vds, vds: {candidates: 0}}\n", [], r"curriculum\.vds\.candidates = 0: must be >= 1"),
        ("curriculum: {name: mega, mega: {bandwidth: 0}}\n", [], r"curriculum\.mega\.bandwidth = 0\.0: must be > 0"),
        ("td3: {per_alpha: 1.5}\n", [], r"td3\.per_alpha = 1\.5: must be >= 0\.0 and <= 1\.0"),
        ("curriculum: {name: random, asp: {demo_buffer: true}}\n", [],
         r"curriculum\.asp: options of teacher 'asp', but curriculum\.name is 'random', which ignores them"),
        ("curriculum: {name: asp, asp: {demo_buffer: true, behaviour_cloning: true}}\n", [],
         r"behaviour_cloning false"),
        ("curriculum: {name: asp, asp: {demo_buffer: true, demo_batch: 128}}\n", [], r"demo_batch < td3\.batch_size"),
        ("curriculum: {name: asp, asp: {demo_buffer: true}}\ntd3: {n_step: 3}\n", [], r"td3\.n_step must be 1"),
        ("td3: {n_step: 0}\n", [], r"td3\.n_step = 0: must be >= 1"),
        ("td3: {num_atoms: 1}\n", [], r"td3\.num_atoms = 1: must be 0 .* or >= 2"),
        ("td3: {num_atoms: 51, v_min: 0.0, v_max: 0.0}\n", [], r"td3\.v_min = 0\.0 must be below td3\.v_max"),
        ("td3: {crossq: true, num_atoms: 51}\n", [], r"td3\.crossq = true has no C51 target: td3\.num_atoms must be 0 "
                                                    r"\(got 51\)"),
        ("td3: {crossq: true, crossq_momentum: 1.0}\n", [], r"td3\.crossq_momentum = 1\.0: must be > 0\.0 and < 1\.0"),
        ("", ["td3.crossq_momentum=0"], r"td3\.crossq_momentum = 0\.0: must be > 0\.0 and < 1\.0"),
        ("td3: {crossq_warmup: -1}\n", [], r"td3\.crossq_warmup = -1: must be >= 0"),
        ("curriculum: {name: asp, asp: {alices: svpg, num_alices: 3}}\n", [],
         r"alices = 'svpg' needs .* dividing train"),
        ("curriculum: {name: asp, asp: {alices: svpg, num_alices: 2, alice_updates: episode}}\n", [], r"svpg' needs"),
        ("curriculum: {name: asp}\ntd3: {bc_coef: 0.5}\n", [],
         r"td3\.bc_coef = 0\.5: the imitation loss needs curriculum\.asp\.demo_buffer"),
        ("td3: {bc_coef: 0.5}\n", [], r"td3\.bc_coef = 0\.5: the imitation loss needs demonstrations, which teacher "
                                      r"'random' does not give"),
        # teachers' sections (issue 38): an option the chosen teacher ignores is refused, naming the section
        ("curriculum: {name: her}\n", ["curriculum.asp.stop=head"], r"curriculum\.asp: options of teacher 'asp', but "
                                                                     r"curriculum\.name is 'her'"),
        ("curriculum: {name: asp, her: {k: 2}}\n", [], r"curriculum\.her: HER relabelling options, but teacher 'asp' "
                                                       r"does not relabel"),
        ("curriculum: {name: her, her: {k: 2, bogus: 1}}\n", [], r"unknown field 'curriculum\.her\.bogus'"),
        ("curriculum: {name: random, random: {}}\n", [], r"unknown field 'curriculum\.random'; allowed in "
                                                          r"curriculum with teacher 'random': name, hindsight$"),
        # a flat key of before issue 38 names its new place
        ("curriculum: {name: asp, alice_reward: time}\n", [], r"curriculum\.alice_reward is now "
                                                               r"curriculum\.asp\.alice_reward .*--migrate"),
        ("curriculum: {name: her, her_k: 2}\n", [], r"curriculum\.her_k is now curriculum\.her\.k"),
        ("curriculum: {name: her, stop: head}\n", [], r"curriculum\.stop: an option of teacher 'asp' \(now "
                                                       r"curriculum\.asp\.stop\), which teacher 'her' ignores"),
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
    """configs/ and bench/configs/ load; the single-task ones through bench/single_task.py, and asp-jax
    refuses them in one line."""
    files = sorted((REPO / "configs").glob("*.yaml")) + sorted((REPO / "bench" / "configs").glob("*.yaml"))
    assert len(files) > 20, "configs/ has no experiments"
    single = [f for f in files if "single_task" in C.read(f)]
    assert len(single) == 2
    for f in files:
        if f in single:
            with pytest.raises(C.ConfigError, match="bench/validate_learners.py"):
                C.load(f)
            assert load_bench("single_task").load(f).options.agent in ("td3", "ppo")
        else:
            C.load(f)


def test_every_committed_run_config_migrates_with_its_values():
    """docs/data's configs were written before teachers had sections (issue 38): each loads through the
    migration, and every flat key of the chosen teacher (or of HER where Bob's minibatches are relabelled)
    holds its old value at its new place."""
    files = sorted(f for f in (REPO / "docs" / "data").glob("**/*.yaml") if f.name != "space.yaml")  # sweeps' spaces
    assert len(files) > 40
    moved = 0
    for f in files:
        old = C.read(f)
        cfg = C.load(f, old_layout=True)
        for key, value in (old.get("curriculum") or {}).items():
            owners = {k: t for t, s in C.TEACHER_SCHEMAS.items() for k in s.moved}
            section = {**{k: "her" for k in C.HER_MOVED}, **owners}.get(key)
            if section is None:  # today's keys (and sections, in files written since)
                assert C.to_dict(cfg)["curriculum"][key] == value, (f, key)
            elif section == cfg.curriculum.name or (section == "her" and cfg.curriculum.relabels):
                field = C.HER_MOVED.get(key) or C.TEACHER_SCHEMAS[section].moved[key]
                assert getattr(getattr(cfg.curriculum, section), field) == value, (f, key)
                moved += 1
    assert moved > 100


def test_migrate_moves_the_teachers_keys_and_drops_what_the_run_ignored():
    old = {"curriculum": {"name": "asp", "alice_reward": "time", "hindsight": True, "her_k": 2, "vds_candidates": 64,
                          "mega_bandwidth": 0.3}}
    new, notes = C.migrate(old)
    assert new["curriculum"] == {"name": "asp", "asp": {"alice_reward": "time"}, "hindsight": True, "her": {"k": 2}}
    assert notes == ["curriculum.alice_reward -> curriculum.asp.alice_reward", "curriculum.her_k -> curriculum.her.k",
                     "curriculum.mega_bandwidth = 0.3 dropped: teacher 'asp' ignores it (and the run did)"]
    assert C.migrate(new) == (new, [])  # today's layout comes back unchanged
    assert C.migrate({"curriculum": {"name": "random", "her_k": 4}})[0]["curriculum"] == {"name": "random"}
    # the single-task keys of resolved configs before they left the core (issue 38)
    new, notes = C.migrate({"train": {"agent": "td3", "episodes": 8}, "ppo": {"rollout_steps": 2048, "lr": 0.1}})
    assert new == {"train": {"episodes": 8}, "ppo": {"lr": 0.1}} and len(notes) == 2
    assert "single_task.agent" in notes[0] and "single_task.rollout_steps" in notes[1]


def test_config_migrate_rewrites_an_old_file_keeping_its_comments(tmp_path):
    p = write(tmp_path, "# ASP, windowed; the other loop: --set curriculum.window_per=slot\n"
                        "name: old\nenv: {name: pointmass, dim: 2}\n"
                        "curriculum: {name: asp, dynamic_window: true,\n             window_per: seed}\n"
                        "train: {episodes: 100}  # short\n")
    cli = [sys.executable, "-m", "asp_jax.apps.cli", "config", str(p), "--migrate"]
    r = subprocess.run(cli, capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert r.returncode == 0, r.stderr
    assert "curriculum.dynamic_window -> curriculum.asp.dynamic_window" in r.stdout
    text = p.read_text()
    assert text.startswith("# ASP, windowed; the other loop: --set curriculum.asp.window_per=slot\nname: old\n")
    assert "train: {episodes: 100}  # short" in text  # lines outside curriculum stay as they were
    cfg = C.load(p)
    assert (cfg.curriculum.asp.dynamic_window, cfg.curriculum.asp.window_per) == (True, "seed")
    r = subprocess.run(cli, capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert r.returncode == 0 and "already in today's layout" in r.stdout and p.read_text() == text


def test_config_migrate_writes_a_file_that_loads_for_every_committed_run_config(tmp_path):
    """``migrate_file`` on a copy of each docs/data config: the file it writes loads as it is (no in-memory
    migration) and holds the values the run directory reads; it once dropped train.agent and
    ppo.rollout_steps only from its notes, and the file it wrote was refused."""
    from asp_jax.apps import configs

    files = sorted(f for f in (REPO / "docs" / "data").glob("**/config.yaml"))
    assert len(files) > 40
    for i, f in enumerate(files):
        copy = tmp_path / f"c{i}.yaml"
        copy.write_text(f.read_text())
        configs.migrate_file(copy)
        assert C.to_dict(C.load(copy)) == C.to_dict(C.load(f, old_layout=True)), f


def test_curriculum_sections_round_trip_and_read_as_attributes():
    cfg = C.from_dict({"curriculum": {"name": "asp", "hindsight": True, "asp": {"stop": "head"}}})
    assert cfg.curriculum.asp.stop == "head" and cfg.curriculum.her.k == 4
    assert C.from_dict(C.to_dict(cfg)) == cfg
    assert C.to_dict(C.from_dict({"curriculum": {"name": "vds"}}))["curriculum"] == {
        "name": "vds", "hindsight": False, "vds": {"candidates": 64}}
    with pytest.raises(AttributeError, match="holds no options of teacher 'mega'"):
        _ = cfg.curriculum.mega
    assert cfg.replace(**{"curriculum.asp.stop": "norm"}).curriculum.asp.stop == "norm"


def test_asp_window_her_config_is_b7_plus_hindsight():
    # RESULTS.md reads ur3e_sparse_asp_window_her as "B.7 with HER"; no other value may drift
    b7, her = (C.to_dict(C.load(REPO / "configs" / f)) for f in ("ur3e_sparse_asp_window.yaml",
                                                                 "ur3e_sparse_asp_window_her.yaml"))
    assert her["curriculum"].pop("hindsight") is True and b7["curriculum"].pop("hindsight") is False
    assert her["curriculum"].pop("her") == {"strategy": "future", "k": 4, "terminal": "success"}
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
    bc_asp, demo_asp = bc["curriculum"]["asp"], demo["curriculum"]["asp"]
    assert bc_asp.pop("behaviour_cloning") and not demo_asp.pop("behaviour_cloning")
    for k in ("demo_buffer", "demo_buffer_size", "demo_batch"):
        bc_asp.pop(k), demo_asp.pop(k)
    bc["td3"].pop("bc_coef"), demo["td3"].pop("bc_coef")
    bc.pop("name"), demo.pop("name")
    assert demo == bc


def test_svpg_configs_differ_from_their_baselines_only_in_the_alices():
    load = lambda f: C.to_dict(C.load(REPO / "configs" / f))
    for base, svpg in (("pointmass_2d_two_alices.yaml", "pointmass_2d_svpg.yaml"),
                       ("ur3e_sparse_asp.yaml", "ur3e_sparse_asp_svpg.yaml")):
        a, b = load(base), load(svpg)
        sa, sb = a["curriculum"]["asp"], b["curriculum"]["asp"]
        assert sb.pop("alices") == "svpg" and sa.pop("alices") == "turns"
        assert sb.pop("alice_updates") == "iteration"
        sa.pop("alice_updates")
        for k in ("num_alices", "svpg_temperature"):
            sa.pop(k), sb.pop(k)
        a.pop("name"), b.pop("name")
        assert a == b


def test_cli_bad_config_exits_with_one_line(tmp_path):
    p = write(tmp_path, "td3: {actor_lr: -1}\n")
    r = subprocess.run(
        [sys.executable, "-m", "asp_jax.apps.cli", "config", str(p)], capture_output=True, text=True,
        timeout=HANG_GUARD_S)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "td3.actor_lr = -1.0: must be > 0" in lines[0] and "Traceback" not in r.stderr
