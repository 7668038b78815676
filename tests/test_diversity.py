"""Goal-diversity metrics (asp_jax.diversity) on grids small enough to count by hand."""

from __future__ import annotations

import math

import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax import diversity, envs
from asp_jax.envs.ur3e import task


def _grid(target=(True, True, True, True)) -> diversity.GoalGrid:
    """2 x 2 cells over [0, 1]^2; flat index = 2 * row(x) + column(y)."""
    return diversity.GoalGrid(lo=np.zeros(2, np.float32), hi=np.ones(2, np.float32), cells=2,
                              target=np.asarray(target))


def _metrics(grid, goals, success, from_alice) -> dict:
    out = diversity.goal_metrics(grid, jnp.asarray(goals, jnp.float32), jnp.asarray(success), jnp.asarray(from_alice))
    return {k: float(v) for k, v in out.items()}


def test_coverage_entropy_and_alice_success_by_hand():
    # three goals: two in cell 0 (x < .5, y < .5), one in cell 2 (x >= .5, y < .5); one outside the box
    goals = [[0.1, 0.1], [0.2, 0.3], [0.9, 0.1], [1.5, 0.5]]
    m = _metrics(_grid(), goals, [True, False, True, True], [True, True, False, True])
    assert m["goal_coverage"] == pytest.approx(2 / 4)
    assert m["goal_entropy"] == pytest.approx(-(2 / 3) * math.log(2 / 3) - (1 / 3) * math.log(1 / 3), rel=1e-6)
    assert m["alice_goal_success"] == pytest.approx(2 / 3)  # Alice's goals 0, 1, 3: Bob reached 0 and 3
    # only cells 0 and 1 are target cells: the goal in cell 2 no longer counts for either metric
    m = _metrics(_grid((True, True, False, False)), goals, [True] * 4, [False] * 4)
    assert m["goal_coverage"] == pytest.approx(1 / 2) and m["goal_entropy"] == pytest.approx(0.0, abs=1e-7)
    assert math.isnan(m["alice_goal_success"])  # no goal of Alice's
    # every target cell once: coverage 1, entropy log 4
    m = _metrics(_grid(), [[0.1, 0.1], [0.1, 0.9], [0.9, 0.1], [0.9, 0.9]], [False] * 4, [True] * 4)
    assert m["goal_coverage"] == pytest.approx(1.0) and m["goal_entropy"] == pytest.approx(math.log(4), rel=1e-6)
    assert m["alice_goal_success"] == 0.0


def test_cell_index_is_row_major_and_flags_goals_outside():
    goals = np.asarray([[0.1, 0.9], [0.9, 0.1], [-0.1, 0.5]], np.float32)
    for xp in (jnp, np):  # the program's and the grid's own (NumPy) target cells
        flat, inside = diversity.cell_index(_grid(), xp.asarray(goals), xp=xp)
        assert np.asarray(flat).tolist() == [1, 2, 0] and np.asarray(inside).tolist() == [True, True, False]
    # and the same cells for goals on and next to the cell edges
    g = np.random.default_rng(0).choice(np.linspace(-0.25, 1.25, 13, dtype=np.float32), size=(200, 2))
    g[:50] = np.nextafter(g[:50], np.float32(1))
    a, b = diversity.cell_index(_grid(), jnp.asarray(g)), diversity.cell_index(_grid(), g, xp=np)
    np.testing.assert_array_equal(np.asarray(a[0]), b[0])
    np.testing.assert_array_equal(np.asarray(a[1]), b[1])


def test_target_cells_of_the_envs():
    """The point mass samples its whole box: every cell is a target cell. The UR3e's quarter-sphere shell
    reaches only part of its bounding box, and every cell whose centre lies in the shell is a target cell."""
    pm = diversity.goal_grid(envs.make("pointmass", dim=2), 4)
    assert pm.target.shape == (16,) and pm.target.all()
    np.testing.assert_allclose(pm.lo, [-pm.hi[0]] * 2, rtol=1e-3)
    ur = diversity.goal_grid(envs.make("ur3e"), 5)
    assert 0.2 < ur.target.mean() < 0.9, ur.target.mean()
    axes = [ur.lo[a] + (np.arange(5) + 0.5) * (ur.hi[a] - ur.lo[a]) / 5 for a in range(3)]
    centres = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    assert ur.target[np.asarray(task.in_goal_space(centres))].all()
