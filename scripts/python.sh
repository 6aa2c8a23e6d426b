#!/usr/bin/env bash
# The Python package's tests: the abi3 wheel built once from ./python (pip
# fetches maturin itself, as `pip install ./python` does on a user's
# machine), installed into a fresh virtual environment of the main
# interpreter and of the oldest and newest other CPython 3 interpreters found
# (the wheel claims 3.9 and newer: the same file serves them all), the
# test-only dependencies, then the pytest suite of python/tests/ on each.
#
#   scripts/python.sh          build, install, run pytest on every interpreter
#                              (exit 1 on any failure, and when no test ran)
#   scripts/python.sh bench    the main interpreter only, then
#                              python/benches/bench.py (release rttf-sim beside it)
#
# The interpreters: PYTHON (default python3) is the main one; the others are
# python3.N on PATH and pyenv's versions ($PYENV_ROOT, default ~/.pyenv) for
# N from 9 up, each run once to confirm its version. RTTF_OTHER_PYTHONS
# (paths, space-separated) replaces that search; RTTF_OTHER_PYTHONS=none runs
# the main interpreter only. An interpreter that is absent, or that an abi3
# wheel cannot serve (a free-threaded build), is reported as skipped with the
# reason; 3.9, the oldest the wheel claims, is always named when absent.
#
# Test-only: pytest and numpy (required on every interpreter); pandas,
# crashmetrics (agreement), matplotlib (the example), mypy (stubtest holds the
# .pyi stubs to the runtime) where a release installs on that interpreter:
# one that does not is skipped with pip's reason, and its tests skip (pytest
# -rs prints why).
# The venvs are target/python-venv (main) and target/python-venv-3.N, made
# anew each run; the wheel is in target/python-wheel; the extension is built
# in target/python (its own workspace's target folder, kept between runs so
# that a rebuild is incremental). The tests compare with the CLI: RTTF_SIM
# names the rttf-sim binary built here.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PYTHON="${PYTHON:-python3}"
VENV="$ROOT/target/python-venv"
WHEELS="$ROOT/target/python-wheel"
OPTIONAL_DEPS=(pandas crashmetrics matplotlib mypy)

mode="${1:-test}"
case "$mode" in
    test | bench) ;;
    *)
        echo "usage: scripts/python.sh [test|bench [ARGS]]" >&2
        exit 2
        ;;
esac
if [ "$mode" = bench ]; then
    cargo build --release --locked -p rttf-sim --bin rttf-sim
    export RTTF_SIM="$ROOT/target/release/rttf-sim"
else
    cargo build --locked -p rttf-sim --bin rttf-sim
    export RTTF_SIM="$ROOT/target/debug/rttf-sim"
fi

# "3.N" of an interpreter, or nothing when it does not run.
version_of() {
    "$1" -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null || true
}

# A fresh venv at $2 for interpreter $1, with pip upgraded; prints its python.
fresh_venv() {
    rm -rf "$2"
    "$1" -m venv "$2"
    "$2/bin/python" -m pip install --quiet --upgrade pip
    echo "$2/bin/python"
}

# Installs the wheel and the test-only dependencies into venv python $1 and
# runs the suite there; $2 names the interpreter in messages.
install_and_test() {
    local py="$1" name="$2" dep log
    "$py" -m pip install --quiet "$WHEEL"
    "$py" -m pip install --quiet pytest numpy
    for dep in "${OPTIONAL_DEPS[@]}"; do
        log="$(mktemp)"
        if ! "$py" -m pip install --quiet "$dep" >"$log" 2>&1; then
            # pip's reason: the Requires-Python of its releases, or its last line.
            local why
            why="$(grep -o 'Requires-Python [^;]*' "$log" | sort -u | tr '\n' ' ' || true)"
            [ -n "$why" ] || why="$(tail -n 1 "$log")"
            echo "== $name: test-only dependency $dep skipped: no release installs here ($why); its tests skip"
        fi
        rm -f "$log"
    done
    "$py" -c 'import rttf, numpy, sys; print("== %s: rttf %s from %s, numpy %s" % (sys.version.split()[0], rttf.__version__, rttf.__file__, numpy.__version__))'
    if [ "$mode" = test ]; then
        # From python/tests, so that the installed package is imported,
        # not the source folder python/rttf. pytest exits 5 when it
        # collected no test: that fails here too.
        (cd "$ROOT/python/tests" && "$py" -m pytest -p no:cacheprovider -q -rs)
    fi
}

# The wheel, once, with the main interpreter (pip builds it in an isolated
# environment with the maturin that pyproject.toml asks for).
PY="$(fresh_venv "$PYTHON" "$VENV")"
rm -rf "$WHEELS"
CARGO_TARGET_DIR="$ROOT/target/python" "$PY" -m pip wheel --quiet --no-deps -w "$WHEELS" ./python
WHEEL="$(ls "$WHEELS"/rttf-*-abi3-*.whl)"
echo "== the wheel: $(basename "$WHEEL")"
MAIN_VERSION="$(version_of "$PY")"
install_and_test "$PY" "Python $MAIN_VERSION (main)"

if [ "$mode" = bench ]; then
    "$PY" "$ROOT/python/benches/bench.py" "${@:2}"
    exit 0
fi

# The other interpreters: "3.N path" lines, sorted by N.
others() {
    local minor cand v
    if [ -n "${RTTF_OTHER_PYTHONS:-}" ]; then
        [ "$RTTF_OTHER_PYTHONS" = none ] && return 0
        for cand in $RTTF_OTHER_PYTHONS; do
            v="$(version_of "$cand")"
            if [ -n "$v" ]; then echo "$v $cand"; else echo "== $cand does not run: skipped" >&2; fi
        done | sort -t. -k2,2n
        return 0
    fi
    local pyenv_root="${PYENV_ROOT:-$HOME/.pyenv}"
    for minor in $(seq 9 30); do
        for cand in "$(command -v "python3.$minor" || true)" \
            $(ls -d "$pyenv_root/versions/3.$minor".*/bin/python 2>/dev/null | sort -V -r); do
            [ -n "$cand" ] || continue
            # A pyenv shim of a version not selected fails: run it to know.
            if [ "$(version_of "$cand")" = "3.$minor" ]; then
                echo "3.$minor $cand"
                break
            fi
        done
    done
}

found="$(others | grep -v "^$MAIN_VERSION " || true)"
chosen="$( (echo "$found" | head -n 1; echo "$found" | tail -n 1) | grep . | sort -u -t. -k2,2n || true)"
if ! echo "$found" | grep -q '^3\.9 ' && [ "$MAIN_VERSION" != 3.9 ]; then
    echo "== Python 3.9 (the oldest the abi3 wheel claims): not found on PATH (python3.9) or under pyenv: skipped"
fi
if [ -z "$chosen" ]; then
    echo "== no CPython 3 interpreter besides the main one ($MAIN_VERSION) found: the wheel is tested on $MAIN_VERSION only"
fi
skipped_between="$(echo "$found" | grep . | sed '1d;$d' | cut -d' ' -f1 | tr '\n' ' ' || true)"
[ -z "$skipped_between" ] || echo "== also found, not tested (only the oldest and the newest are): $skipped_between"
while read -r version path; do
    [ -n "$version" ] || continue
    if [ "$("$path" -c 'import sysconfig; print(bool(sysconfig.get_config_var("Py_GIL_DISABLED")))')" = True ]; then
        echo "== Python $version at $path is a free-threaded build, which abi3 wheels do not serve: skipped"
        continue
    fi
    echo "== Python $version ($path): the same wheel"
    install_and_test "$(fresh_venv "$path" "$ROOT/target/python-venv-$version")" "Python $version" </dev/null
done <<<"$chosen"
