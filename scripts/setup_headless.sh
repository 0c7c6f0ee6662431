#!/usr/bin/env bash
# Headless MuJoCo rendering for neurodsl (videos, figures): find an OpenGL backend that works.
#
#   source scripts/setup_headless.sh            # exports MUJOCO_GL (and PYOPENGL_PLATFORM)
#   scripts/setup_headless.sh --install-osmesa  # apt-get install libosmesa6 (root), then test
#
# Backends, in order of preference:
#   egl     GPU or Mesa EGL; needs no extra package on this machine (libEGL ships with Mesa/drivers)
#   osmesa  pure software; needs the Debian/Ubuntu package `libosmesa6`
#   glfw    needs a display (X11/Wayland); not headless
# Python: ${PYTHON:-/work/venv/bin/python} (set PYTHON to use another interpreter).
PY="${PYTHON:-/work/venv/bin/python}"
[ -x "$PY" ] || PY="$(command -v python3)"

if [ "${1:-}" = "--install-osmesa" ]; then
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update && $SUDO apt-get install -y libosmesa6
fi

try_backend() {
  MUJOCO_GL="$1" PYOPENGL_PLATFORM="$1" "$PY" - <<'PYEOF' >/dev/null 2>&1
import mujoco
m = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='.1'/></worldbody></mujoco>")
r = mujoco.Renderer(m, 32, 32)
r.update_scene(mujoco.MjData(m))
assert r.render().shape == (32, 32, 3)
r.close()
PYEOF
}

found=""
for gl in ${MUJOCO_GL:-} egl osmesa; do
  if try_backend "$gl"; then found="$gl"; break; fi
done

if [ -z "$found" ]; then
  echo "no headless OpenGL backend works: install libosmesa6 (scripts/setup_headless.sh --install-osmesa)" >&2
  return 1 2>/dev/null || exit 1
fi
export MUJOCO_GL="$found"
export PYOPENGL_PLATFORM="$found"
echo "MUJOCO_GL=$found works (exported if this script was sourced)"
