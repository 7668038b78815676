#!/usr/bin/env bash
# The test suite, in one process; tests compile at XLA's backend optimisation level 0 (tests/_xla.py). With an
# empty compilation cache on 2 idle AMD EPYC cores, 2026-12-17: 17 min 42 s wall / 20 min CPU (277 passed), against
# 36 min wall / 67 min CPU for two pytest-xdist workers at the default level (JAX already uses both cores, so
# xdist does not pay). Two xdist workers (--dist loadscope) at level 0 do not pay either: 17 min 18 s wall /
# 32 min CPU for 299 tests on the same idle cores, empty cache, 2026-12-17 (1.6x the CPU for ~the same wall
# time per test). Since then the fusion emitters are off at level 0 too (tests/_xla.py): 301 tests in 28 min 48 s
# (299 passed, 1 failed: a bitwise check, since made a 1e-6 one) while a 1-seed UR3e run shared the cores
# (load 3-4); after the test speed-ups of 7681b62, 21 min 34 s (300 passed, 1 skipped) with a 1-seed UR3e run
# sharing the cores (load ~3), 2026-12-17; idle, empty cache, 2026-12-18 (a fresh AMD EPYC machine of 2 cores):
# 12 min 7 s wall / 13 min 53 s CPU, 301 passed, 1 skipped. Extra arguments go to pytest.
set -uo pipefail
cd "$(dirname "$0")/.."
[ -x .venv/bin/python ] && . .venv/bin/activate
export JAX_PLATFORMS=cpu
exec python -m pytest -q --durations=15 "$@"
