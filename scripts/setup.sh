#!/usr/bin/env bash
# Creates .venv and installs asp_jax with its test extra from this checkout's pyproject.toml.
# System packages for offscreen rendering (OSMesa / EGL) are installed when apt-get is available as root.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
# Offscreen OpenGL for `asp-jax render` (EGL, with OSMesa as fallback); skipped without root or apt-get.
GL_PKGS="libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 libosmesa6"
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null && [ -z "${ASP_JAX_NO_APT:-}" ]; then
  if ! dpkg -s $GL_PKGS >/dev/null 2>&1; then
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $GL_PKGS) \
      >/dev/null 2>&1 || echo "setup: could not install $GL_PKGS; video rendering will be unavailable" >&2
  fi
fi
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
. .venv/bin/activate
python -m pip install -q --upgrade pip
# setuptools' "Editable installation" banner (a BuildBackendWarning) is silenced; everything else still prints
PYTHONWARNINGS="ignore:Editable installation" python -m pip install -q -e ".[test${ASP_JAX_EXTRAS:+,$ASP_JAX_EXTRAS}]"
python -c "import asp_jax, jax, mujoco; print('asp_jax', asp_jax.__version__, '| jax', jax.__version__, '| mujoco', mujoco.__version__)"
