"""Ring buffer: masking, compaction, contiguity of trajectories, wrap-around, sampling, memory check."""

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
