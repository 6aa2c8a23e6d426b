#!/bin/sh
# Writes docs/scorecard.txt: the standard matrix of the default vehicle,
# each built-in algorithm calibrated on it, nominal and under perturbation.
set -eu
cd "$(dirname "$0")/.."
cargo build --release -q -p rttf-sim
sim=target/release/rttf-sim
root=$(pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
$sim matrix -o "$dir/standard" 2>/dev/null
mkdir -p docs
pert='gain=0.9..1.1,noise=0.5g,seeds=3'
{
  echo "Scorecard of the standard matrix (rttf-sim matrix: default vehicle fitted to NHTSA 10146),"
  echo "127 mm, 30 ms, 10 kHz, tolerance 0. Written by scripts/scorecard.sh."
  for a in combined vt-boundary predicted immunity window dv-gate; do
    echo
    echo "=== calibrate --algorithm $a"
    (cd "$dir" && "$root/$sim" calibrate standard/matrix.csv --algorithm $a || true)
  done
  for a in combined vt-boundary predicted immunity; do
    echo
    echo "=== calibrate --algorithm $a --perturb $pert (worst case per event)"
    (cd "$dir" && "$root/$sim" calibrate standard/matrix.csv --algorithm $a --perturb "$pert" || true)
  done
} > docs/scorecard.txt
