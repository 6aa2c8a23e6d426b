#!/usr/bin/env bash
# The Python package's tests: `pip install ./python` into a fresh virtual
# environment (pip fetches maturin itself, as on a user's machine), the
# test-only dependencies, then the pytest suite of python/tests/.
#
#   scripts/python.sh          build, install, run pytest (exit 1 on any
#                              failure, and when no test ran)
#   scripts/python.sh bench    the same install, then python/benches/bench.py
#                              (release rttf-sim beside it)
#
# Test-only: pytest, numpy, pandas, crashmetrics (agreement), matplotlib (the
# example), mypy (stubtest holds the .pyi stubs to the runtime).
# The venv is target/python-venv, made anew each run; the extension is
# built in target/python (its own workspace's target folder, kept between
# runs so that a rebuild is incremental). The tests compare with the CLI:
# RTTF_SIM names the rttf-sim binary built here.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PYTHON="${PYTHON:-python3}"
VENV="$ROOT/target/python-venv"

mode="${1:-test}"
if [ "$mode" = bench ]; then
    cargo build --release --locked -p rttf-sim --bin rttf-sim
    export RTTF_SIM="$ROOT/target/release/rttf-sim"
else
    cargo build --locked -p rttf-sim --bin rttf-sim
    export RTTF_SIM="$ROOT/target/debug/rttf-sim"
fi

rm -rf "$VENV"
"$PYTHON" -m venv "$VENV"
PY="$VENV/bin/python"
"$PY" -m pip install --quiet --upgrade pip
CARGO_TARGET_DIR="$ROOT/target/python" "$PY" -m pip install --quiet ./python
"$PY" -m pip install --quiet pytest numpy pandas crashmetrics matplotlib mypy

case "$mode" in
    test)
        # From python/tests, so that the installed package is imported,
        # not the source folder python/rttf. pytest exits 5 when it
        # collected no test: that fails here too.
        (cd "$ROOT/python/tests" && "$PY" -m pytest -p no:cacheprovider -q)
        ;;
    bench)
        "$PY" "$ROOT/python/benches/bench.py" "${@:2}"
        ;;
    *)
        echo "usage: scripts/python.sh [test|bench [ARGS]]" >&2
        exit 2
        ;;
esac
