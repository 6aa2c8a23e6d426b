#!/usr/bin/env bash
# Writes docs/scorecard.txt: the standard matrix of the default vehicle,
# each built-in algorithm calibrated on it, nominal and under perturbation,
# under the unbelted requirement (matrix --requirement unbelted: 127 mm,
# 30 ms, free flight for every event), then nominal under the field
# requirement (matrix's default: each event's occupant, docs/scorecard.md).
#   scripts/scorecard.sh           rewrite docs/scorecard.txt
#   scripts/scorecard.sh --check   regenerate it and fail if it differs
#                                  (the test command runs this)
set -eu
check=0
[ "${1:-}" = "--check" ] && check=1
cd "$(dirname "$0")/.."
# SIM=path/to/rttf-sim skips the build (any profile prints the same).
if [ -z "${SIM:-}" ]; then
  cargo build --release -q -p rttf-sim
  SIM=target/release/rttf-sim
fi
sim=$(cd "$(dirname "$SIM")" && pwd)/$(basename "$SIM")
root=$(pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$sim" matrix -o "$dir/standard" --requirement unbelted 2>/dev/null
"$sim" matrix -o "$dir/field/standard" 2>/dev/null
mkdir -p docs
out="$dir/scorecard.txt"
pert='gain=0.9..1.1,noise=0.5g,seeds=3'
{
  echo "Scorecard of the standard matrix (rttf-sim matrix: default vehicle fitted to NHTSA 10146),"
  echo "127 mm, 30 ms, 10 kHz, tolerance 0. Written by scripts/scorecard.sh."
  for a in combined vt-boundary predicted immunity window dv-gate; do
    echo
    echo "=== calibrate --algorithm $a"
    (cd "$dir" && "$sim" calibrate standard/matrix.csv --algorithm $a || true)
  done
  for a in combined vt-boundary predicted immunity; do
    echo
    echo "=== calibrate --algorithm $a --perturb $pert (worst case per event)"
    (cd "$dir" && "$sim" calibrate standard/matrix.csv --algorithm $a --perturb "$pert" || true)
  done
  echo
  echo "=== The field requirement (rttf-sim matrix, its default --requirement field): each event's"
  echo "occupant in the matrix, unbelted to 25 mph and at 30 deg, belted at 30 and 35 mph and the"
  echo "ODB (belted:slack=0m,frequency=7.85Hz,damping=0, an assumption); 127 mm, 30 ms."
  for a in combined vt-boundary predicted immunity window dv-gate; do
    echo
    echo "=== field: calibrate --algorithm $a"
    (cd "$dir/field" && "$sim" calibrate standard/matrix.csv --algorithm $a || true)
  done
} > "$out"
if [ "$check" = 1 ]; then
  if diff -u docs/scorecard.txt "$out"; then
    echo "docs/scorecard.txt is current"
  else
    echo "docs/scorecard.txt is stale: run scripts/scorecard.sh" >&2
    exit 1
  fi
else
  cp "$out" docs/scorecard.txt
  echo "wrote docs/scorecard.txt"
fi
