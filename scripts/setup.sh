#!/usr/bin/env bash
# Set up mjctl on a fresh Debian machine: system packages (when missing), a virtual
# environment in .venv, and the package with its dev extra.  Idempotent and quick when done.
set -euo pipefail
cd "$(dirname "$0")/.."

PY=${PYTHON:-python3}
need_apt=()
# --with-browser: Debian's Chromium for the viewer's browser test (make test passes it)
if [ "${1:-}" = "--with-browser" ] && ! command -v chromium >/dev/null 2>&1; then
  need_apt+=(chromium)
fi
$PY -c "import venv, ensurepip" 2>/dev/null || need_apt+=(python3-venv python3-pip)
# Mesa's EGL (llvmpipe) for headless rendering; MuJoCo's bindings need libGL to import.
for lib in libEGL.so.1 libGL.so.1 libOpenGL.so.0; do
  ldconfig -p 2>/dev/null | grep -q "$lib" || { need_apt+=(libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri libopengl0); break; }
done
if [ ${#need_apt[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
  echo "installing Debian packages: ${need_apt[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need_apt[@]}" >/dev/null
fi

if [ ! -x .venv/bin/python ]; then
  $PY -m venv .venv
fi
stamp=.venv/.mjctl-installed
if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ]; then
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -e ".[dev,dask]"
  touch "$stamp"
fi
