#!/usr/bin/env bash
# The test suite on two pytest-xdist workers, one test file per worker at a time (--dist loadfile keeps a file's
# module fixtures and its shared compiled programs in one process); tests compile at XLA's backend optimisation
# level 0 (tests/_xla.py). Same 302 tests, empty compilation cache, 2 AMD EPYC cores shared with two niced UR3e
# training runs, 2026-12-18: one process 14 min 1 s wall / 847 s CPU, two workers 9 min 42 s wall / 844 s CPU
# (the same CPU: the second core, mostly idle in one process, is used); on the same 2 cores idle, two workers
# 6 min 59 s wall / 815 s CPU, against 12 min 7 s in one process (2026-12-18, 301 tests). Earlier two-worker
# trials (2026-12-17, an older suite, --dist loadscope) had not paid. A clean clone on 2 idle AMD EPYC cores,
# empty cache, 2026-12-19 (302 tests): two workers 9 min 34 s wall / 1,110 s CPU. ASP_TEST_WORKERS=N sets the
# number of workers, 0 runs the suite in one process. Extra arguments go to pytest.
set -uo pipefail
cd "$(dirname "$0")/.."
[ -x .venv/bin/python ] && . .venv/bin/activate
export JAX_PLATFORMS=cpu
WORKERS=${ASP_TEST_WORKERS:-2}
XDIST=()
[ "$WORKERS" = 0 ] || XDIST=(-n "$WORKERS" --dist loadfile)
exec python -m pytest -q --durations=15 "${XDIST[@]}" "$@"
