#!/usr/bin/env bash
# Prints each built-in algorithm calibrated on three cars' matrices (the
# tables of docs/scorecard.md, "Three cars"): the Camry and the Neon (matrix
# --from each shared NCAP test, scaled by speed) and the stiff model car
# (matrix --v0 35mph --crush 540mm --tm 61ms), each under the unbelted
# requirement (matrix --requirement unbelted) and the field one (matrix's
# default: each event's occupant). Needs the shared recorded tests beside
# the repository (../shared/data/recorded).
#   scripts/scorecard-cars.sh            (SIM=path/to/rttf-sim to skip the build)
set -eu
cd "$(dirname "$0")/.."
if [ -z "${SIM:-}" ]; then
  cargo build --release -q -p rttf-sim
  SIM=target/release/rttf-sim
fi
shared=${SHARED:-../shared/data/recorded}
if [ ! -f "$shared/nhtsa-10146-camry-2018-ncap/v10146.EV5" ]; then
  echo "scorecard-cars.sh: $shared is absent: the Camry and Neon matrices need the shared tests" >&2
  exit 1
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
for req in unbelted field; do
  "$SIM" matrix -o "$dir/$req/camry" --requirement $req --from "$shared/nhtsa-10146-camry-2018-ncap/v10146.EV5" 2>/dev/null
  "$SIM" matrix -o "$dir/$req/neon" --requirement $req --from "$shared/nhtsa-2320-neon-1996-ncap/v02320tsv.078" --from-v0 56.5kmh 2>/dev/null
  "$SIM" matrix -o "$dir/$req/stiff" --requirement $req --v0 35mph --crush 540mm --tm 61ms 2>/dev/null
done
for req in unbelted field; do
  echo
  echo "requirement: $req"
  echo
  printf '| car | algorithm, calibrated | must-fire on time (of 9) | late | missed | false fires (of 7) | worst must-fire margin | smallest misuse margin |\n'
  printf '|---|---|---|---|---|---|---|---|\n'
  for car in camry neon stiff; do
    for a in combined vt-boundary predicted immunity window dv-gate; do
      "$SIM" calibrate "$dir/$req/$car/matrix.csv" --algorithm "$a" --format json 2>/dev/null |
        python3 -c '
import json, sys
car, algo = sys.argv[1], sys.argv[2]
s = [json.loads(l)["summary"] for l in sys.stdin if l.startswith("{\"summary\"")][0]
m = s["worst_margin_s"]["must"]
mm = s["misuse_margin"]
worst = "-" if m is None else "%+.2f ms" % (m * 1e3)
misuse = "-" if mm is None else "x%.2f" % mm
print("| %s | `%s` | %d | %d | %d | %d | %s | %s |" % (car, algo, s["on_time"], s["late"], s["missed"], s["false_fire"], worst, misuse))
' "$car" "$a"
    done
  done
  # Why the stiff car fails: its must-fire dv at each RTTF against the misuse.
  echo
  echo "stiff model car, combined, requirement $req: why, in numbers"
  "$SIM" calibrate "$dir/$req/stiff/matrix.csv" --algorithm combined 2>/dev/null | sed -n '/^why, in numbers/,$p'
done
