"""``asp-jax report``: RESULTS.md's tables generated from docs/results.yaml and the data (issue 41)."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from asp_jax.apps import cli, plots, report
from asp_jax.errors import UserError
from tests._rundir import write_run_dir

REPO = Path(__file__).resolve().parent.parent


def test_the_committed_results_match_their_data():
    """``asp-jax report --check`` on the repository: every generated table of RESULTS.md equals what
    docs/data give, every required row is there or dropped with a reason, every row has its seeds."""
    assert report.run(REPO / "docs" / "results.yaml", REPO / "docs" / "RESULTS.md", check=True, root=REPO) == []


REGISTRY = """
required: [figA, figB]
dropped: {}
tables:
  main:
    rows: [a, b]
    compare: [[b, a]]
experiments:
  a: {figure: "Fig. A", label: "slow", config: c.yaml, data: [data/slow], episode: 400, seeds: 5,
      covers: [figA], thesis: {reading: "~0.2", value: 0.2}}
  b: {figure: "Fig. B", label: "fast", config: c.yaml, data: [data/fast], episode: 400, seeds: 5,
      covers: [figB], thesis: {reading: "learns"}, verdict: "learns"}
"""


def _setup(tmp_path, registry=REGISTRY):
    write_run_dir(tmp_path / "data" / "slow", name="slow", seeds=5, episodes=400, skill=0.3, write_curriculum=False)
    write_run_dir(tmp_path / "data" / "fast", name="fast", seeds=5, episodes=400, skill=2.0, write_curriculum=False,
                  rng=1)
    (tmp_path / "results.yaml").write_text(registry)
    (tmp_path / "RESULTS.md").write_text("# R\n\nintro\n\n<!-- report:main -->\nold\n<!-- /report:main -->\n\nend\n")
    return tmp_path / "results.yaml", tmp_path / "RESULTS.md"


def test_report_writes_the_tables_and_check_fails_where_text_or_data_disagree(tmp_path):
    reg, res = _setup(tmp_path)
    assert report.run(reg, res, check=True, root=tmp_path) == [f"{res}: table 'main' differs from what the data "
                                                               "give (run asp-jax report)"]
    assert report.run(reg, res, root=tmp_path) == []
    text = res.read_text()
    assert text.startswith("# R\n\nintro\n\n<!-- report:main -->\n") and text.endswith("<!-- /report:main -->\n\nend\n")
    assert "| Fig. A | slow | ~0.2 |" in text and "CI" in text and "| fast | slow |" in text
    assert report.run(reg, res, check=True, root=tmp_path) == []
    # a hand-edited number is found
    res.write_text(text.replace("| Fig. A | slow | ~0.2 | 0.", "| Fig. A | slow | ~0.2 | 9."))
    assert any("differs" in p for p in report.run(reg, res, check=True, root=tmp_path))
    # a row whose data lack seeds, or a required row without an experiment
    reg.write_text(REGISTRY.replace("episode: 400, seeds: 5,\n      covers: [figB]", "episode: 400, seeds: 6,\n"
                                    "      covers: []"))
    found = report.run(reg, res, check=True, root=tmp_path)
    assert any("b: 5 seeds in data/fast, the registry says 6" in p for p in found)
    assert any("required row 'figB'" in p for p in found)


def test_the_verdict_against_a_numeric_reading_comes_from_the_ci():
    e = report.Entry(id="x", figure="F", label="x", config="c", data=(), episode=1, seeds=5, thesis={"value": 0.5})
    assert report.verdict(e, (0.4, 0.6)) == "within noise of the thesis's reading"
    assert report.verdict(e, (0.55, 0.7)) == "above the thesis's reading"
    assert report.verdict(e, (0.1, 0.45)) == "below the thesis's reading"


@pytest.mark.parametrize("text, match", [
    ("experiments: {a: {figure: F}}", "experiment 'a': missing field 'label'"),
    ("experiments: {a: {figure: F, label: l, config: c, data: d, episode: 1, seeds: 5, colour: red}}",
     "unknown field 'colour'"),
    ("experiments: {a: {figure: F, label: l, config: c, data: d, episode: 1, seeds: 5}}", "needs a 'verdict'"),
    ("experiments: {}\ntables: {t: {rows: [nope]}}", "row 'nope' is not an experiment"),
    ("[1, 2", "not valid YAML"),
])
def test_a_malformed_registry_is_one_line(tmp_path, text, match):
    (tmp_path / "r.yaml").write_text(text)
    with pytest.raises(UserError, match=match):
        report.load(tmp_path / "r.yaml")


def test_the_command_exits_non_zero_on_a_difference(tmp_path, capsys, monkeypatch):
    reg, res = _setup(tmp_path)
    monkeypatch.chdir(tmp_path)  # the registry's paths are relative to where the command runs
    assert cli.main(["report", "--registry", str(reg), "--results", str(res), "--check"]) == 1
    assert "differs" in capsys.readouterr().err
    assert cli.main(["report", "--registry", str(reg), "--results", str(res)]) == 0
    assert cli.main(["report", "--registry", str(reg), "--results", str(res), "--check"]) == 0


def test_an_entry_can_average_its_last_evaluations_or_read_another_column(tmp_path):
    _setup(tmp_path)
    run = plots.load_run(tmp_path / "data" / "slow")
    ep, ev = list(run.episodes), run.table["eval_success"]
    e = report.Entry(id="x", figure="F", label="x", config="c", data=("data/slow",), episode=400, seeds=5,
                     verdict="v")
    np.testing.assert_allclose(report.values(e, tmp_path), ev[:, ep.index(400)])
    np.testing.assert_allclose(report.values(replace(e, episode=300, last=2), tmp_path),
                               ev[:, [ep.index(200), ep.index(300)]].mean(axis=1))
    np.testing.assert_allclose(report.values(replace(e, column="train_success"), tmp_path),
                               run.table["train_success"][:, ep.index(400)])
    # more evaluations than the run has, or an episode it never reached: NaN, which --check reports
    assert np.isnan(report.values(replace(e, last=5), tmp_path)).all()
    assert np.isnan(report.values(replace(e, episode=450), tmp_path)).all()


BEYOND = """
tables:
  beyond:
    thesis: false
    rows: [a, c]
    compare: [[c, a]]
experiments:
  a: {figure: "Fig. A", label: "slow", config: c.yaml, data: [data/slow], episode: 400, seeds: 5, verdict: "v"}
  c: {figure: "–", label: "fast, training success", config: c.yaml, data: [data/fast], episode: 400, seeds: 5,
      column: train_success, last: 2, verdict: "not in the thesis"}
"""


def test_a_table_beyond_the_thesis_drops_its_columns_and_names_each_rows_metric(tmp_path):
    reg, res = _setup(tmp_path, BEYOND)
    res.write_text("<!-- report:beyond -->\n<!-- /report:beyond -->\n")
    assert report.run(reg, res, root=tmp_path) == []
    text = res.read_text()
    assert "| experiment | asp_jax: mean [BCa 95 % CI] (per seed) | IQM | episode | loop | data |" in text
    assert "| 400, eval success | – | `slow` |" in text and "| last 2 to 400, train success | – | `fast` |" in text
    assert "thesis's reading" not in text and "| fast, training success | slow |" in text


@pytest.mark.parametrize("extra, match", [("column: nope", "column 'nope' is not a metrics.csv column"),
                                          ("last: 0", "last = 0: expected a whole number")])
def test_a_bad_column_or_window_is_one_line(tmp_path, extra, match):
    (tmp_path / "r.yaml").write_text("experiments: {a: {figure: F, label: l, config: c, data: d, episode: 1, "
                                     f"seeds: 5, verdict: v, {extra}}}}}\n")
    with pytest.raises(UserError, match=match):
        report.load(tmp_path / "r.yaml")


ONE_SIDED = """
required: []
dropped: {}
tables:
  hard:
    thesis: false
    column: train_success
    alternative: greater
    rows: [a, b]
    compare: [[b, a]]
  below:
    thesis: false
    only_compare: true
    alternative: less
    rows: [a, b]
    compare: [[b, a]]
experiments:
  a: {figure: "–", label: "slow", config: c.yaml, data: [data/slow], episode: 400, seeds: 5, verdict: "v"}
  b: {figure: "–", label: "fast", config: c.yaml, data: [data/fast], episode: 400, seeds: 5, verdict: "v"}
"""


def test_a_table_can_name_its_column_test_one_sided_and_show_only_its_comparisons(tmp_path):
    reg, res = _setup(tmp_path, ONE_SIDED)
    res.write_text("<!-- report:hard -->\n<!-- /report:hard -->\n<!-- report:below -->\n<!-- /report:below -->\n")
    assert report.run(reg, res, root=tmp_path) == []
    text = res.read_text()
    hard, below = text.split("<!-- report:below -->")
    assert "400, train success" in hard and "one-sided (H1: a above b" in hard
    assert "| experiment |" not in below and "one-sided (H1: a below b" in below
    fast, slow = (report.values(replace(report.load(reg).experiments[k], column="train_success"), tmp_path)
                  for k in ("b", "a"))
    from asp_jax.apps import stats
    p_up, p_down = stats.permutation_p(fast, slow, "greater"), stats.permutation_p(fast, slow, "less")
    assert f"| {p_up:.3f} |" in hard and f"| {p_down:.3f} |" in below and p_up + p_down >= 1.0


@pytest.mark.parametrize("extra, match", [("alternative: up", "alternative 'up'"), ("colour: red", "unknown field"),
                                          ("column: nope", "column 'nope'")])
def test_a_bad_table_field_is_one_line(tmp_path, extra, match):
    (tmp_path / "r.yaml").write_text("experiments: {a: {figure: F, label: l, config: c, data: d, episode: 1, "
                                     f"seeds: 5, verdict: v}}}}\ntables: {{t: {{rows: [a], {extra}}}}}\n")
    with pytest.raises(UserError, match=match):
        report.load(tmp_path / "r.yaml")
