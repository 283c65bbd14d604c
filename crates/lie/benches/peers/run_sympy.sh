#!/bin/sh
# Create a throw-away venv with SymPy and run the Eq 5.3 cross-check.
set -e
D="${TMPDIR:-/tmp}/lie-peers-venv"
[ -x "$D/bin/python" ] || python3 -m venv "$D"
"$D/bin/pip" install -q sympy
"$D/bin/python" "$(dirname "$0")/eq_5_3_sympy.py"
