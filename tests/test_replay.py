"""Ring buffer: masking, compaction, contiguity of trajectories, wrap-around, sampling, memory check."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax import replay

EX = {"x": jnp.zeros((2,), jnp.float32), "id": jnp.zeros((), jnp.int32)}


def rows(ids):
    ids = jnp.asarray(ids, jnp.int32)
    return {"x": jnp.stack([ids, -ids], -1).astype(jnp.float32), "id": ids}


add = jax.jit(replay.add)
add_traj = jax.jit(replay.add_trajectories)


def test_add_compacts_valid_rows_in_order():
    s = replay.init(8, EX)
    s = add(s, rows([10, 11, 12, 13]), jnp.array([True, False, True, True]))
    assert int(s.pos) == 3 and int(s.size) == 3
    np.testing.assert_array_equal(s.data["id"][:3], [10, 12, 13])
    np.testing.assert_array_equal(s.data["x"][:3, 1], [-10, -12, -13])
    np.testing.assert_array_equal(s.data["id"][3:], 0)  # nothing else written


def test_wrap_around_overwrites_oldest():
    s = replay.init(5, EX)
    s = add(s, rows([1, 2, 3]), jnp.ones(3, bool))
    s = add(s, rows([4, 5, 6, 7]), jnp.ones(4, bool))
    assert int(s.pos) == 2 and int(s.size) == 5
    np.testing.assert_array_equal(s.data["id"], [6, 7, 3, 4, 5])


def test_more_valid_rows_than_capacity_keeps_the_last():
    s = replay.init(3, EX)
    s = add(s, rows([9]), jnp.ones(1, bool))
    s = add(s, rows([1, 2, 3, 4, 5]), jnp.array([True, True, False, True, True]))
    # 4 valid rows (1, 2, 4, 5) written from pos 1; only the last 3 survive, in ring order.
    assert int(s.size) == 3 and int(s.pos) == (1 + 4) % 3
    order = [int(s.data["id"][(int(s.pos) + i) % 3]) for i in range(3)]
    assert order == [2, 4, 5]


def test_add_trajectories_contiguous_and_in_order_with_wrap():
    s = replay.init(7, EX)
    s = add(s, rows([100, 101, 102, 103]), jnp.ones(4, bool))  # pos 4
    traj = rows(jnp.array([[0, 1, 2, 3], [10, 11, 12, 13]]))
    mask = jnp.array([[True, True, True, False], [True, True, False, False]])
    s = add_traj(s, traj, mask)
    assert int(s.pos) == (4 + 5) % 7 and int(s.size) == 7
    seq = [int(s.data["id"][(4 + i) % 7]) for i in range(5)]
    assert seq == [0, 1, 2, 10, 11]  # "future" steps of an episode follow at p+1, p+2 (mod capacity)


def test_sample_only_valid_rows():
    s = replay.init(100, EX)
    s = add(s, rows([7, 8, 9]), jnp.ones(3, bool))
    idx = replay.sample_indices(s, jax.random.PRNGKey(0), 1000)
    assert int(idx.min()) >= 0 and int(idx.max()) <= 2
    assert set(np.asarray(idx).tolist()) == {0, 1, 2}
    b = replay.sample(s, jax.random.PRNGKey(0), 1000)
    assert set(np.asarray(b["id"]).tolist()) == {7, 8, 9}
    np.testing.assert_array_equal(b["x"][:, 0], b["id"])


def test_vmapped_buffers_per_seed():
    s = jax.vmap(lambda _: replay.init(4, EX))(jnp.arange(3))
    batch = jax.tree_util.tree_map(lambda x: jnp.stack([x, x + 1, x + 2]), rows([1, 2]))
    mask = jnp.array([[True, True], [True, False], [False, False]])
    s = jax.jit(jax.vmap(replay.add))(s, batch, mask)
    np.testing.assert_array_equal(s.size, [2, 1, 0])
    np.testing.assert_array_equal(s.data["id"][1, :1], [2])


def test_shape_mismatch_raises():
    s = replay.init(4, EX)
    with pytest.raises(ValueError, match="shape"):
        replay.add(s, {"x": jnp.zeros((2, 3)), "id": jnp.zeros((2,), jnp.int32)}, jnp.ones(2, bool))


def test_memory_bytes_and_refusal():
    assert replay.memory_bytes(10, EX, seeds=3) == 10 * 3 * (2 * 4 + 4)
    with pytest.raises(MemoryError, match=r"needs .* GiB .* available"):
        replay.check_memory(10**13, EX, seeds=5)
    with pytest.raises(MemoryError):
        replay.init(10**13, EX)


# -- prioritized replay with a recency bias (issue 20) -------------------------------------------------


def _leaves(s):
    return np.asarray(s.priority.nodes[2**s.priority.tree_depth - 1:])


def test_prioritized_new_rows_get_the_largest_priority_and_masked_rows_none():
    s = replay.init(6, EX, prioritized=True)
    s = add(s, rows([1, 2, 3, 4]), jnp.array([True, False, True, True]))
    np.testing.assert_allclose(_leaves(s), [1, 1, 1, 0, 0, 0, 0, 0])  # padding leaves of the tree stay 0
    s = jax.jit(replay.set_priorities, static_argnums=(3, 4))(s, jnp.array([0, 2, 0]), jnp.array([9.0, 3.0, 2.0]),
                                                              0.5, 0.25)
    # (|td| + eps)^alpha; a repeated row keeps its last value
    np.testing.assert_allclose(_leaves(s)[:3], [1.5, 1.0, 3.25 ** 0.5], rtol=1e-6)
    assert float(s.priority.nodes[0]) == pytest.approx(1.5 + 1.0 + 3.25 ** 0.5, rel=1e-6)
    # rows 3, 4, 5, then 0 overwritten, all at the largest value recorded so far (9.25^0.5, as Dopamine)
    s = add(s, rows([5, 6, 7, 8]), jnp.ones(4, bool))
    top = 9.25 ** 0.5
    np.testing.assert_allclose(_leaves(s)[:6], [top, 1.0, 3.25 ** 0.5, top, top, top], rtol=1e-6)
    nodes = np.asarray(s.priority.nodes)
    inner = np.arange(2**s.priority.tree_depth - 1)  # every inner node holds the sum of its two children
    np.testing.assert_allclose(nodes[inner], nodes[2 * inner + 1] + nodes[2 * inner + 2], rtol=1e-6)


def test_prioritized_sampling_frequencies_and_importance_weights():
    """Rows with leaf values 1, 2, 3, 4 (alpha = 1) and a recency share 0.5 over the newest 2 rows: P(i) =
    0.5 p_i / 10 + 0.5 [i in {2, 3}] / 2 = 0.05, 0.10, 0.40, 0.45; weights (4 P)^-beta over the batch max."""
    s = replay.init(4, EX, prioritized=True)
    s = add(s, rows([0, 1, 2, 3]), jnp.ones(4, bool))
    s = replay.set_priorities(s, jnp.arange(4), jnp.array([1.0, 2.0, 3.0, 4.0]), 1.0, 1e-9)
    draw = jax.jit(lambda k: replay.sample_prioritized(s, k, 512, 0.5, 0.5, 2))
    idx, w = jax.vmap(draw)(jax.random.split(jax.random.PRNGKey(0), 200))
    p = np.array([0.05, 0.10, 0.40, 0.45])
    freq = np.bincount(np.asarray(idx).ravel(), minlength=4) / idx.size
    np.testing.assert_allclose(freq, p, atol=0.005)
    want = (4 * p) ** -0.5
    got = np.asarray(w[0]) * want[np.asarray(idx[0])].max()  # undo the batch-max normalisation
    np.testing.assert_allclose(got, want[np.asarray(idx[0])], rtol=1e-5)
    assert float(jnp.max(w)) == pytest.approx(1.0)
    # without priorities and recency the rows come out uniformly with weight 1 (alpha 0: every leaf 1)
    u = replay.init(4, EX, prioritized=True)
    u = add(u, rows([0, 1, 2, 3]), jnp.ones(4, bool))
    idx_u, w_u = replay.sample_prioritized(u, jax.random.PRNGKey(1), 4000, 0.4)
    np.testing.assert_allclose(np.bincount(np.asarray(idx_u), minlength=4) / 4000, 0.25, atol=0.03)
    np.testing.assert_allclose(w_u, 1.0, rtol=1e-6)


def test_prioritized_sampling_never_draws_an_unwritten_row():
    s = replay.init(100, EX, prioritized=True)
    s = add(s, rows([7, 8, 9]), jnp.ones(3, bool))
    idx, _ = replay.sample_prioritized(s, jax.random.PRNGKey(0), 4096, 0.4, 0.3, 50)
    assert set(np.asarray(idx).tolist()) == {0, 1, 2}


def test_uniform_replay_keeps_the_fields_its_checkpoints_hold():
    """Prioritized replay is a subclass, so a uniform replay's state (and every checkpoint written before
    prioritized replay existed) keeps exactly these fields."""
    assert type(replay.init(4, EX)) is replay.ReplayState
    assert [f.name for f in dataclasses.fields(replay.ReplayState)] == ["data", "pos", "size"]
    assert isinstance(replay.init(4, EX, prioritized=True), replay.PrioritizedReplayState)
