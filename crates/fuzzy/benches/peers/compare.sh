#!/usr/bin/env bash
# Compare `manip fuzzy --json` with scikit-fuzzy and pyfuzzylite on the slip controllers.
# Creates a venv (test tools only, never dependencies of the project), builds manip, runs
# compare.py. Usage: crates/fuzzy/benches/peers/compare.sh [--quick]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../../.." && pwd)"
venv="${PEERS_VENV:-$root/target/peers/venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install -q --disable-pip-version-check scikit-fuzzy pyfuzzylite numpy scipy networkx packaging
(cd "$root" && cargo build -q --release -p manip)
exec "$venv/bin/python" "$here/compare.py" --manip "$root/target/release/manip" \
  --controllers "$root/crates/fuzzy/controllers" "$@"
