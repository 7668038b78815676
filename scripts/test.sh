#!/usr/bin/env bash
# The test suite (about 13 minutes on 2 CPU cores). Extra arguments go to pytest.
set -uo pipefail
cd "$(dirname "$0")/.."
[ -x .venv/bin/python ] && . .venv/bin/activate
export JAX_PLATFORMS=cpu
exec python -m pytest -q --durations=15 "$@"
