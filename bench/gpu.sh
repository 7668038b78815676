#!/usr/bin/env bash
# Issue 19: every GPU measurement in one command (bench/bench_gpu.py; what it measures: bench/GPU.md).
# Stops by itself in <= ~8 min on an H100-class GPU (the parts' budgets sum to 450 s, + ~20 s for the
# wheels), writes ONE JSON: $OUT/bench_gpu.json (or --json PATH), rewritten after each part so that a kill
# keeps what was done; its console output also goes to $OUT/bench_gpu.log.
#
# The GPU image has jax 0.11 (CUDA), flax, optax, chex, orbax, but no mujoco, mujoco-mjx or brax, and no
# package index. They travel as wheels (Python 3.12, x86-64) in .whl/ at the repository root, ignored by git.
# Prepare them once, on the machine without the GPU (no device time), from the repository root:
#
#   echo /.whl/ >> "$(git rev-parse --git-path info/exclude)"
#   python3 -m pip download --no-deps --only-binary=:all: --python-version 3.12 --implementation cp \
#     --platform manylinux_2_28_x86_64 --platform manylinux_2_27_x86_64 --platform manylinux_2_17_x86_64 \
#     --platform manylinux2014_x86_64 --platform manylinux1_x86_64 -d .whl \
#     mujoco==3.17.0 mujoco-mjx==3.17.0 brax==0.14.2 trimesh==5.2.5 jaxopt==0.8.5 glfw==2.11.1 \
#     pyopengl==4.0.0 websockets==17.4 flask==3.1.3 flask-cors==6.0.5 itsdangerous==2.2.0 blinker==1.9.0 \
#     ml-collections==1.1.0 tensorboardx==2.6.5 gymnasium==1.4.0 farama-notifications==0.0.6
#   du -ch .whl/* | tail -1                 # 38 MiB; + `git ls-files | xargs du -ch | tail -1` (~7 MiB) <= 64
#
# (The image lacks these among the Requires-Dist of mujoco, mujoco-mjx and brax, and asp_jax's gymnasium;
# everything else they need is in it. warp-lang 1.18.0, mujoco-mjx's 'warp' extra, is a 142 MiB wheel and
# cannot travel: the Warp measurement then records a skip.)
#
# Then, with bench/gpu.sh and .whl/ in the checkout that the session's `run` sends, ONE device call:
#
#   run(command="bash bench/gpu.sh", carry=[".whl"], timeout_s=560)
#
# and read $OUT's bench_gpu.json (files_at/bench_gpu.json) and bench_gpu.log. A rerun of some parts only:
#   run(command="bash bench/gpu.sh --parts b_program,d_fast", carry=[".whl"], timeout_s=400)
# Options go to bench/bench_gpu.py (--quick, --parts, --fast-config, --budget-scale, --json, --cache).
# Here, without a GPU: bash bench/gpu.sh --quick --json /tmp/q.json  (what tests/test_bench_gpu.py checks).
set -u
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}

if [ -d .whl ] && ! "$PY" -c "import mujoco, mujoco.mjx, brax" >/dev/null 2>&1; then
  if [ -d /tmp/site/mujoco ]; then
    echo "gpu.sh: using the wheels already installed in /tmp/site"
  else
    echo "gpu.sh: installing the carried wheels into /tmp/site"
    "$PY" -m pip install -q --no-index --no-deps --no-compile --no-cache-dir --upgrade --target /tmp/site \
      .whl/*.whl || { echo "gpu.sh: installing .whl/*.whl failed" >&2; exit 1; }
  fi
  export PYTHONPATH=/tmp/site${PYTHONPATH:+:$PYTHONPATH}
fi
export PYTHONPATH=$PWD${PYTHONPATH:+:$PYTHONPATH}
export PYTHONUNBUFFERED=1
"$PY" -c "import mujoco, mujoco.mjx, brax, jax; print('gpu.sh: jax', jax.__version__, jax.devices(), '| mujoco',
mujoco.__version__)" || { echo "gpu.sh: mujoco/mjx/brax/jax do not import (carry .whl, see the header)" >&2; exit 1; }

if [ -n "${OUT:-}" ] && [ -d "$OUT" ]; then
  set -o pipefail
  "$PY" bench/bench_gpu.py "$@" 2>&1 | tee "$OUT/bench_gpu.log"
else
  exec "$PY" bench/bench_gpu.py "$@"
fi
