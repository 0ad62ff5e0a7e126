# Sourced by the scripts: builds .venv when it is missing or stale, then activates it.
# Stale means requirements.lock or a package's setup.py changed since the last build.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
PACKAGES=(soaring_common esc_controller wind_sensor soaring_sim bio_compare)

_stamp() {
  cat "$ROOT/requirements.lock" "$ROOT"/src/*/setup.py "$ROOT"/src/*/package.xml | sha256sum | cut -d' ' -f1
}

if [ ! -x "$VENV/bin/python" ] || [ "$(cat "$VENV/.stamp" 2>/dev/null)" != "$(_stamp)" ]; then
  echo "setting up $VENV (pinned ROS 2 Jazzy wheels and tools; first run takes a few minutes)" >&2
  PY="${PYTHON:-python3}"
  "$PY" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || {
    echo "error: Python 3.11 is required (found $("$PY" --version 2>&1)); set PYTHON=python3.11" >&2
    exit 1
  }
  [ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV"
  # (grep drops this machine's notices about absent local index folders)
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r "$ROOT/requirements.lock" \
    2> >(grep -v '^WARNING: Location' >&2)
  editable=()
  for pkg in "${PACKAGES[@]}"; do editable+=(-e "$ROOT/src/$pkg"); done
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps "${editable[@]}"
  _stamp > "$VENV/.stamp"
fi

export PATH="$VENV/bin:$PATH"
export VIRTUAL_ENV="$VENV"
# The ament index of the venv (share/ament_index) must be on the prefix path.
export AMENT_PREFIX_PATH="$VENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
# Keep DDS discovery on loopback unless the user has chosen otherwise (a real UAV network).
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export MPLBACKEND=Agg
