#!/usr/bin/env bash
# Creates (once) the Python virtualenv the rerun tests use, and prints its path.
#
#   tests/rerun/setup_venv.sh [VENV_DIR]
#
# VENV_DIR defaults to ${CARGO_TARGET_DIR:-target}/rerun-venv. Idempotent: an existing venv
# with the right rerun-sdk is reused without touching the network. Needs python3 (>= 3.10)
# with the venv module (Debian: python3-venv) and access to PyPI on first run.
#
# Installs rerun-sdk[datafusion]==0.36.3: the SDK's dataframe reader needs datafusion (and
# pandas); the wheel also ships the `rerun` viewer/CLI used for `rerun rrd verify` and for
# the headless screenshot.
set -euo pipefail

RERUN_VERSION=0.36.3
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
target="${CARGO_TARGET_DIR:-$repo/target}"
venv="${1:-$target/rerun-venv}"
stamp="$venv/.quadlab-rerun-sdk-$RERUN_VERSION"

if [[ -f "$stamp" && -x "$venv/bin/python" && -x "$venv/bin/rerun" ]]; then
    echo "$venv"
    exit 0
fi

mkdir -p "$(dirname "$venv")"
# Two test processes may race here; serialise on a lock next to the venv.
exec 9>"$venv.lock"
flock 9
if [[ ! -f "$stamp" ]]; then
    [[ -x "$venv/bin/python" ]] || python3 -m venv "$venv" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
        "rerun-sdk[datafusion]==$RERUN_VERSION" >&2
    "$venv/bin/python" -c "import rerun, datafusion, pandas; assert rerun.__version__ == '$RERUN_VERSION', rerun.__version__" >&2
    touch "$stamp"
fi
echo "$venv"
