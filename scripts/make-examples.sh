#!/usr/bin/env bash
# Writes the example pulses in examples/pulses/ with `rttf-sim synth`.
# The cross-crate tests regenerate them into a temporary folder and compare,
# so the committed files are always exactly what synth writes.
#   scripts/make-examples.sh [OUT_DIR]   (default: examples/pulses)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/examples/pulses}"
sim="${RTTF_SIM:-cargo run --quiet --release -p rttf-sim --}"
mkdir -p "$out"
# docs/method.md worked case: 14 mph barrier test, c = 10 in, spring-mass model.
$sim synth sine --delta-v 14mph --crush 10in -o "$out/barrier_14mph_c10in_sine.csv"
# docs/method.md truck: 35 mph, c = 23 in at tm = 75 ms (TESW fits all three).
$sim synth tesw --delta-v 35mph --crush 23in --duration 75ms -o "$out/truck_35mph_c23in_tm75ms_tesw.csv"
# A 48 km/h (30 mph) halfsine of 90 ms with 10 ms pre-trigger and 0.5 g noise.
$sim synth halfsine --delta-v 48km/h --duration 90ms --pre 10ms --noise 0.5g --seed 7 -o "$out/halfsine_48kmh_90ms_noise.csv"
# The 14 mph case in the other input formats.
$sim synth sine --delta-v 14mph --crush 10in --pre 10ms -o "$out/isomme/BARRIER14/BARRIER14.mme"
$sim synth sine --delta-v 14mph --crush 10in -o "$out/ev5/BARRIER14/BARRIER14.EV5"
# docs/method.md section 7: a Kelvin front identified from its 35 mph barrier test (C 600 mm, tm 75 ms).
$sim synth kelvin --v0 35mph --crush 600mm --tm 75ms -o "$out/kelvin_35mph_c600mm_tm75ms.csv"
