#!/usr/bin/env bash
# The test suite, in one process (13 min serial on 2 CPU cores, 2026-12-16; two pytest-xdist workers took
# 36 min with an empty compilation cache, 2026-12-17: JAX already uses both cores). Extra arguments go to pytest.
set -uo pipefail
cd "$(dirname "$0")/.."
[ -x .venv/bin/python ] && . .venv/bin/activate
export JAX_PLATFORMS=cpu
exec python -m pytest -q --durations=15 "$@"
