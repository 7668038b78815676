"""``asp_jax.apps.brax_compat``'s shim (no playground needed): it exists only inside its block and replicates as
jax's own removed function did."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from asp_jax.apps import brax_compat


def test_shims_exist_only_inside_the_block_and_replicate_as_jax_did():
    with pytest.raises(AttributeError, match="deprecated"):
        jax.device_put_replicated  # noqa: B018  (jax 0.10.2 removed it)
    with pytest.raises(RuntimeError):
        with brax_compat.jax_shims():
            with brax_compat.jax_shims():  # nested: the inner block leaves the outer's shim in place
                pass
            assert jax.device_put_replicated is brax_compat.device_put_replicated
            raise RuntimeError
    assert "device_put_replicated" not in vars(jax)
    with pytest.raises(AttributeError, match="deprecated"):
        jax.device_put_replicated  # noqa: B018
    # jax's own implementation (still in jax._src, unexported): same values, shapes, dtypes and devices
    from jax._src.api import device_put_replicated as original

    tree = {"a": jnp.arange(6.0).reshape(2, 3), "b": np.int32(7), "c": (jnp.ones(()),)}
    devices = jax.local_devices()
    ours, theirs = brax_compat.device_put_replicated(tree, devices), original(tree, devices)
    for x, y in zip(jax.tree.leaves(ours), jax.tree.leaves(theirs)):
        assert x.shape == y.shape and x.shape[0] == len(devices) and x.dtype == y.dtype
        np.testing.assert_array_equal(x, y)
        assert x.sharding.device_set == y.sharding.device_set
    with pytest.raises(ValueError, match="non-empty"):
        brax_compat.device_put_replicated(tree, [])
