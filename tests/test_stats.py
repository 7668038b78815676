"""asp_jax.apps.stats against hand computations, and ``plot --table --compare``'s verdicts."""

import numpy as np
import pytest

from asp_jax.apps import plots, stats
from tests._rundir import write_run_dir


def test_exact_permutation_p_probability_of_improvement_holm_and_iqm_by_hand():
    # 5 vs 5 with no overlap: of the 252 splits only this one and its mirror are as extreme
    assert stats.permutation_p([1, 2, 3, 4, 5], [6, 7, 8, 9, 10]) == pytest.approx(2 / 252)
    assert stats.permutation_p([1, 2, 3], [1, 2, 3]) == pytest.approx(1.0)
    assert np.isnan(stats.permutation_p([1.0], [2.0, 3.0]))
    # pairs: (1,1) tie 0.5, (1,0) 1, (2,1) 1, (2,0) 1
    assert stats.prob_improvement([1, 2], [1, 0]) == pytest.approx(3.5 / 4)
    np.testing.assert_allclose(stats.holm([0.01, 0.04, 0.03]), [0.03, 0.06, 0.06])
    np.testing.assert_allclose(stats.holm([0.5, np.nan, 0.01]), [0.5, np.nan, 0.02])
    assert stats.iqm([0, 1, 2, 3, 100, 5, 6, 7]) == pytest.approx(4.0)  # mean of 2, 3, 5, 6


def test_one_sided_permutation_p_by_hand():
    # pooled (1, 2, 0, 0): the 6 splits' differences of means are 1.5, -0.5, -0.5, 0.5, 0.5, -1.5
    assert stats.permutation_p([1, 2], [0, 0], "greater") == pytest.approx(1 / 6)
    assert stats.permutation_p([1, 2], [0, 0], "less") == pytest.approx(1.0)
    assert stats.permutation_p([0, 0], [1, 2], "less") == pytest.approx(1 / 6)
    assert stats.permutation_p([1, 2], [0, 0]) == pytest.approx(2 / 6)
    # 5 vs 5 with no overlap: one split of 252 is as extreme on one side
    assert stats.permutation_p([6, 7, 8, 9, 10], [1, 2, 3, 4, 5], "greater") == pytest.approx(1 / 252)
    res = stats.compare([("a", np.array([1, 2, 3, 4, 5.0]), "ref", np.array([6, 7, 8, 9, 10.0]))],
                        alternative="greater")
    assert res[0]["p"] == pytest.approx(1.0) and res[0]["verdict"] == "within noise"
    with pytest.raises(ValueError, match="alternative"):
        stats.permutation_p([1, 2], [0, 0], "two")


def test_bootstrap_ci_is_seeded_holds_the_mean_and_is_a_point_for_constant_rows():
    x = [0.1, 0.35, 0.2, 0.9, 0.5]
    lo, hi = stats.bootstrap_ci(x)
    assert min(x) <= lo < np.mean(x) < hi <= max(x)
    assert stats.bootstrap_ci(x) == (lo, hi)
    assert stats.bootstrap_ci([0.8, 0.8, 0.8]) == (0.8, 0.8)
    assert stats.bootstrap_ci([0.3, np.nan]) == (0.3, 0.3)
    s = stats.summary([0.0, 1.0, np.nan])
    assert (s["n"], s["mean"], s["std"], s["values"]) == (2, 0.5, 0.5, [0.0, 1.0])


def test_compare_says_within_noise_unless_the_corrected_p_is_small():
    res = stats.compare([("a", np.array([1, 2, 3, 4, 5.0]), "ref", np.array([6, 7, 8, 9, 10.0])),
                         ("b", np.array([6, 7, 8, 9, 11.0]), "ref", np.array([6, 7, 8, 9, 10.0]))])
    assert res[0]["p_holm"] == pytest.approx(2 * 2 / 252) and res[0]["verdict"] == "a below ref"
    assert res[1]["verdict"] == "within noise" and res[1]["diff"] == pytest.approx(0.2)


def test_table_compare_adds_one_row_per_run_against_the_first(tmp_path):
    a = write_run_dir(tmp_path / "a", name="a", seeds=5, episodes=300, write_curriculum=False)
    b = write_run_dir(tmp_path / "b", name="b", seeds=5, episodes=300, write_curriculum=False, rng=1)
    rows = plots.summary_table([a, b], at_episodes=(300,))
    lines = plots.markdown_table(rows, (300,), compare=True).splitlines()
    assert "Holm-corrected over these 1 comparisons" in lines[-5]
    cells = [c.strip() for c in lines[-1].split("|")[1:-1]]
    va, vb = (np.array(r["at"][300]["values"]) for r in rows)
    assert cells[0] == "b" and cells[1] == f"{np.mean(vb) - np.mean(va):+.2f}"
    assert cells[2] == f"{stats.permutation_p(vb, va):.3f}" and cells[4] == f"{stats.prob_improvement(vb, va):.2f}"


def test_permutation_p_beyond_the_exact_limit_is_a_seeded_monte_carlo_test():
    """15 against 15 seeds (155 million splits) take 10,000 random splits: separated samples give p near its
    floor 1 / 10,001, equal ones p near 1, and the same call gives the same p."""
    rng = np.random.default_rng(0)
    a, b = rng.normal(0, 1, 15), rng.normal(3, 1, 15)
    p = stats.permutation_p(a, b)
    assert p < 1e-3 and p == stats.permutation_p(a, b)
    assert stats.permutation_p(a, a.copy()) > 0.9
    assert 0.05 < stats.permutation_p(a, rng.normal(0, 1, 15)) <= 1.0
