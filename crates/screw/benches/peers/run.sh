#!/usr/bin/env bash
# Peer timings for the screw benches (stays out of CI): roboticstoolbox-python's analytic PUMA IK
# (Puma560().ikine_a, once per configuration letter set, all 8) and FK, and Pinocchio's
# forwardKinematics / computeJointJacobians on data/puma560.urdf (the same arm as screw's).
# Usage: crates/screw/benches/peers/run.sh   (makes .venv next to this script)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
  "$venv/bin/pip" install --quiet roboticstoolbox-python pin
fi
exec "$venv/bin/python" "$here/peers.py" "$here/../../data/puma560.urdf"
