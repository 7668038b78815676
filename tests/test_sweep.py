"""Random search: sampling in Table 7.1's ranges, grouping by static shape, one vmapped program per group
whose trial i equals a plain run of that trial's config, and the best config written out."""

import csv
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from asp_jax import config as C
from asp_jax import rundir, train
from asp_jax.apps import sweep
from asp_jax.apps.cli import main
from asp_jax.errors import UserError
from tests._tiny import TINY_ASP

# expl_noise is searched (traced space), so the shared base's value is overwritten in every trial
TINY = C.apply_overrides(TINY_ASP, {"name": "sw", "train.seeds": 5})


def tiny(**kw) -> C.Config:
    return C.from_dict(C.apply_overrides(TINY, kw))


def test_samples_lie_in_table_7_1_and_group_by_static_values():
    cfg = tiny(**{"ppo.max_steps": 100, "td3.max_steps": 150})
    space = sweep.space_for(cfg, "thesis")
    trials = sweep.sample_trials(cfg, space, 40, rng_seed=1)
    by = {p.field: p for p in space}
    for t in trials:
        assert 5e-5 <= t["td3.actor_lr"] <= 1e-3 and 0.1 <= t["td3.expl_noise"] <= 0.4
        assert 1 <= t["td3.train_freq"] <= 100 and isinstance(t["td3.train_freq"], int)
        assert 0.0 <= t["ppo.ent_coef"] <= 0.001
        assert t["td3.batch_size"] in (32, 64, 128) and t["td3.hidden"] in (128, 256, 512)
        assert t["ppo.max_steps"] in (100, 150, 200) and t["td3.max_steps"] in (150, 200)
    lr = np.log([t["td3.actor_lr"] for t in trials])
    assert lr.min() < np.log(1.5e-4) and lr.max() > np.log(5e-4)  # log-uniform over the range, not one value
    groups = sweep.group_trials(space, trials)
    assert sorted(i for g in groups for i in g) == list(range(40))
    static = [f for f, p in by.items() if not p.traced]
    for g in groups:
        assert len({tuple(trials[i][f] for f in static) for i in g}) == 1
    assert len(sweep.group_trials(sweep.space_for(cfg, "traced"), trials)) == 1
    # Alice's ranges are only searched for ASP
    assert "ppo.ent_coef" not in {p.field for p in sweep.space_for(tiny(**{"curriculum": {"name": "her"}}), "thesis")}


def test_sweep_trials_equal_single_runs_and_best_config(tmp_path, capsys):
    cfg_path = tmp_path / "tiny.yaml"
    cfg_path.write_text(C.dump(tiny()))
    out = tmp_path / "sweep"
    assert main(["sweep", str(cfg_path), "--trials", "2", "--space", "traced", "--out", str(out),
                 "--no-progress"]) == 0
    assert "best config" in capsys.readouterr().out
    with open(out / "trials.csv") as f:
        trials = list(csv.DictReader(f))
    assert [int(t["trial"]) for t in trials] == [0, 1] and {t["group"] for t in trials} == {"0"}
    assert len({t["td3.actor_lr"] for t in trials}) == 2
    group_rows = rundir.read_rows(out / "group_0")
    base = tiny()
    for t in trials:
        values = {k: float(t[k]) for k in ("td3.actor_lr", "td3.expl_noise", "ppo.ent_coef")}
        values["td3.train_freq"] = int(t["td3.train_freq"])
        single = base.replace(**values, **{"train.seeds": 1, "train.seed": int(t["seed"])})
        train.run(single, tmp_path / f"single{t['trial']}", progress_fn=None)
        mine = rundir.read_rows(tmp_path / f"single{t['trial']}")
        theirs = [r for r in group_rows if r["seed"] == int(t["seed"])]
        assert [r["env_steps"] for r in mine] == [r["env_steps"] for r in theirs]
        for col in ("td3_critic_loss", "td3_q", "ppo_loss", "alice_ep_len", "td3_updates"):
            np.testing.assert_allclose([r[col] for r in mine], [r[col] for r in theirs], rtol=1e-3, atol=1e-4,
                                       err_msg=col)
    best = max(trials, key=lambda t: (float(t["rank_score"]), float(t["mean_eval_success"]), -int(t["trial"])))
    text = (out / "best.yaml").read_text()
    best_cfg = C.from_dict(yaml.safe_load(text))
    assert best_cfg.train.seed == int(best["seed"]) and best_cfg.train.seeds == 5
    assert best_cfg.td3.actor_lr == pytest.approx(float(best["td3.actor_lr"]))
    with pytest.raises(train.RunError, match="cannot be resumed"):
        train.resume(out / "group_0", None)


def test_sweep_rejects_bad_input(tmp_path, capsys):
    cfg_path = tmp_path / "tiny.yaml"
    cfg_path.write_text(C.dump(tiny()))
    assert main(["sweep", str(cfg_path), "--trials", "0"]) == 2
    assert "--trials 0" in capsys.readouterr().err


def test_time_objective_grid_of_a_space_file(tmp_path):
    """A YAML space, its grid, N seeds per trial as one program each, ranked by time to the target (computed
    here from the written rows), a budget that stops trials through the host loop's progress_fn."""
    space = tmp_path / "space.yaml"
    space.write_text("td3.batch_size: {choice: [8, 16]}\ntd3.actor_lr: {choice: [0.001, 0.0001]}\n")
    base = C.from_dict(C.apply_overrides(TINY, {"curriculum": {"name": "her"}, "train.episodes": 24}))
    s = sweep.run(base, tmp_path / "sw", trials=1, space_name=str(space), grid=True, seeds_per_trial=2,
                  objective="time", target=0.2, progress=False)
    assert [(r["td3.batch_size"], r["td3.actor_lr"]) for r in s["results"]] == [
        (8, 0.001), (8, 0.0001), (16, 0.001), (16, 0.0001)]
    assert s["groups"] == [[0], [1], [2], [3]]
    for r in s["results"]:
        rows = rundir.read_rows(tmp_path / "sw" / f"group_{r['group']}")
        assert sorted({x["seed"] for x in rows}) == [0, 1]
        means = {}
        for x in rows:
            means.setdefault(x["episode"], []).append(x["eval_success"])
        hit = [e for e in sorted(means) if np.mean(means[e]) >= 0.2]
        if hit:
            wall = next(x["wall_time"] for x in rows if x["episode"] == hit[0])
            assert r["episodes_to_target"] == hit[0]
            assert r["time_to_target_s"] == pytest.approx(r["compile_seconds"] + wall, abs=0.01)
        else:
            assert np.isnan(r["time_to_target_s"])
    reached = [r for r in s["results"] if not np.isnan(r["time_to_target_s"])]
    if reached:
        assert s["best"]["time_to_target_s"] == min(r["time_to_target_s"] for r in reached)
    # trial 2 of the grid equals a plain 2-seed run of its config
    plain = base.replace(**{"td3.batch_size": 16, "td3.actor_lr": 0.001, "train.seeds": 2})
    train.run(plain, tmp_path / "plain", progress_fn=None)
    a = _strip(rundir.read_rows(tmp_path / "plain"))
    b = _strip(rundir.read_rows(tmp_path / "sw" / "group_2"))
    np.testing.assert_equal(a, b)  # NaN columns (no Alice) compare equal here

    # a budget stops each trial after its first chunk (the programs above again: compilation cache hits)
    s = sweep.run(base, tmp_path / "sw2", trials=1, space_name=str(space), grid=True, seeds_per_trial=2,
                  objective="time", target=1.0, budget_s=1e-6, progress=False)
    assert {r["episodes"] for r in s["results"]} == {8}


def _strip(rows):
    return [{k: v for k, v in r.items() if k != "wall_time"} for r in rows]


@pytest.mark.parametrize("text, msg", [
    ("td3.batch: {choice: [8]}\n", "not a config field"),
    ("td3.batch_size: [8, 16]\n", "expected one of"),
    ("td3.actor_lr: {log: [0.0, 1.0]}\n", "low > 0"),
    ("td3.batch_size: {choice: []}\n", "non-empty list"),
    ("td3.batch_size: {choice: [0]}\n", "invalid config"),
    (": :\n", "cannot read the search space"),
])
def test_space_file_errors_are_one_line(tmp_path, capsys, text, msg):
    space = tmp_path / "space.yaml"
    space.write_text(text)
    cfg_path = tmp_path / "tiny.yaml"
    cfg_path.write_text(C.dump(tiny()))
    assert main(["sweep", str(cfg_path), "--space", str(space), "--grid", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert msg in err and len(err.splitlines()) == 1


def test_a_list_of_trials_runs_each_as_written(tmp_path):
    space = tmp_path / "trials.yaml"
    space.write_text("- {}\n- {td3.batch_size: 8}\n- {td3.gamma: 0.9, td3.batch_size: 8}\n")
    base = C.from_dict(C.apply_overrides(TINY, {"curriculum": {"name": "her"}, "train.episodes": 8, "train.seeds": 1}))
    s = sweep.run(base, tmp_path / "sw", trials=1, space_name=str(space), progress=False)
    got = [(r["td3.batch_size"], r["td3.gamma"]) for r in s["results"]]
    assert got == [(16, 0.99), (8, 0.99), (8, 0.9)] and s["complete"] and s["trials_done"] == 3
    for r in s["results"]:
        cfg = C.load(tmp_path / "sw" / f"group_{r['group']}" / "config.yaml")
        assert (cfg.td3.batch_size, cfg.td3.gamma) == (r["td3.batch_size"], r["td3.gamma"])
    space.write_text("- {td3.batchsize: 8}\n")
    with pytest.raises(UserError, match="not a config field"):
        sweep.run(base, tmp_path / "sw2", trials=1, space_name=str(space), progress=False)


def test_every_shipped_space_file_loads_and_makes_valid_configs_of_the_base_its_command_names():
    """configs/sweeps/*.yaml: each header's command names its base config; its trials (a list, or the grid or
    samples of its space) make valid configs of that base, as 'asp-jax sweep' checks before it runs any."""
    files = sorted((Path(__file__).parents[1] / "configs" / "sweeps").glob("*.yaml"))
    assert len(files) >= 10
    for f in files:
        cfg = C.load(Path(__file__).parents[1] / re.search(r"asp-jax sweep (\S+\.yaml)", f.read_text()).group(1))
        listed = sweep.load_trial_list(f)
        if listed is not None:
            for t in listed:
                cfg.replace(**t)
            continue
        space = sweep.load_space(f)
        assert sweep.grid_trials(cfg, space) if all(p.kind == "choice" for p in space) else \
            sweep.sample_trials(cfg, space, 4, rng_seed=0)
