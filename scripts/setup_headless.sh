#!/usr/bin/env bash
# Headless MuJoCo rendering for neurodsl (videos, figures): find an OpenGL backend that works.
#
#   source scripts/setup_headless.sh            # exports MUJOCO_GL (and PYOPENGL_PLATFORM)
#   scripts/setup_headless.sh --install-osmesa  # apt-get install libosmesa6 (root), then test
#
# Backends, in order of preference:
#   egl     GPU or Mesa EGL; needs no extra package on most machines (libEGL ships with Mesa/drivers);
#           on a machine with a GPU and its driver, EGL renders on the GPU
#   osmesa  pure software; needs the Debian/Ubuntu package `libosmesa6`
#   glfw    needs a display (X11/Wayland); not headless
# Python: $PYTHON if set, else the checkout's own interpreter (.venv/bin/python beside scripts/),
# else the active virtual environment's, else python3 on the PATH; it must import mujoco.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ -n "${PYTHON:-}" ]; then
  PY="$PYTHON"
elif [ -x "$ROOT/.venv/bin/python" ]; then
  PY="$ROOT/.venv/bin/python"
elif [ -n "${VIRTUAL_ENV:-}" ] && [ -x "$VIRTUAL_ENV/bin/python" ]; then
  PY="$VIRTUAL_ENV/bin/python"
else
  PY="$(command -v python3 || true)"
fi

if [ "${1:-}" = "--install-osmesa" ]; then
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update && $SUDO apt-get install -y libosmesa6
fi

if [ -z "$PY" ] || ! "$PY" -c "import mujoco" >/dev/null 2>&1; then
  echo "setup_headless: ${PY:-no python3} cannot import mujoco: install the project first" \
    "(python3 -m venv .venv && .venv/bin/pip install -c requirements/lock.txt -e '.[test]')," \
    "or set PYTHON to an interpreter that has it" >&2
  return 1 2>/dev/null || exit 1
fi

try_backend() {
  MUJOCO_GL="$1" PYOPENGL_PLATFORM="$1" "$PY" - <<'PYEOF' 2>&1
import mujoco
m = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='.1'/></worldbody></mujoco>")
r = mujoco.Renderer(m, 32, 32)
r.update_scene(mujoco.MjData(m))
assert r.render().shape == (32, 32, 3)
r.close()
PYEOF
}

found=""
why=""
for gl in ${MUJOCO_GL:-} egl osmesa; do
  if err="$(try_backend "$gl")"; then found="$gl"; break; fi
  why="$why
  $gl: $(printf '%s\n' "$err" | grep -v '^\s*$' | tail -n 1)"
done

if [ -z "$found" ]; then
  echo "setup_headless: no headless OpenGL backend works with $PY:$why" >&2
  echo "  install libosmesa6 (scripts/setup_headless.sh --install-osmesa), or a GPU driver with EGL" >&2
  return 1 2>/dev/null || exit 1
fi
export MUJOCO_GL="$found"
export PYOPENGL_PLATFORM="$found"
echo "MUJOCO_GL=$found works with $PY (exported if this script was sourced)"
