#!/usr/bin/env bash
# The benchmarks whose figures docs/performance.md quotes. Medians of repeated runs
# in one go (the machines are shared and noisy: compare ratios, not runs).
#   scripts/bench.sh            all
#   scripts/bench.sh sim        only the rttf-sim wall-clock figures
#   scripts/bench.sh stages     only where rttf-sim's evaluation spends its time
#   scripts/bench.sh memory     batch's peak memory over 200 and 2000 files
#                               (GNU time's maximum resident set size)
#   scripts/bench.sh report     the HTML review report of 100 files: time and
#                               page size (docs/report.md quotes them)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
what="${1:-all}"
cargo build --release --quiet -p rttf-sim
sim="$root/target/release/rttf-sim"
data="${BENCH_DATA:-$root/target/bench-data}"
if [ ! -f "$data/pulse_1999.csv" ]; then
    echo "bench: writing 2000 pulse files into $data"
    python3 scripts/bench-data.py "$data" 2000
fi
bytes=$(du -cb "$data"/pulse_*.csv | tail -1 | cut -f1)

median() { sort -n | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
# Times are bash 5's EPOCHREALTIME with its decimal point taken out
# (microseconds), read without starting a process: a `date` on either side
# of a 3 ms run added more than the run.

if [ "$what" = "all" ] || [ "$what" = "sim" ]; then
    echo "== rttf-sim evaluate on one 6000-sample 10 kHz CSV, process start included (median of 21)"
    for _ in $(seq 21); do
        t0=${EPOCHREALTIME/[.,]/}; "$sim" evaluate "$data/pulse_0000.csv" --cfc 180 > /dev/null; t1=${EPOCHREALTIME/[.,]/}
        echo $(( t1 - t0 ))
    done | median | awk '{printf "evaluate: %.2f ms wall\n", $1/1000}'

    echo "== rttf-sim batch over 2000 files ($((bytes / 1000000)) MB), 2 jobs (7 pairs, medians)"
    # One run of each kind a pair, back to back, so that the two of a pair
    # share the machine's load of the moment: the share is the median of
    # the pairs' ratios. Wall time, and the CPU time of the process (user +
    # system, bash's `time`), which counts the waits for a core much less.
    one_batch() {
        local c t0 t1
        t0=${EPOCHREALTIME/[.,]/}
        c=$( { TIMEFORMAT='%3U %3S'; time "$sim" batch "$data" --jobs 2 "$@" --out "$root/target/bench-summary.csv" > /dev/null 2>&1; } 2>&1 )
        t1=${EPOCHREALTIME/[.,]/}
        echo "$(( t1 - t0 )) $(awk -v u="${c% *}" -v s="${c#* }" 'BEGIN {printf "%d", (u + s) * 1e6}')"
    }
    # A line a pair: parse-only wall and CPU, then --cfc 180 wall and CPU (us).
    pairs=$(for _ in 1 2 3 4 5 6 7; do
        echo "$(one_batch --parse-only) $(one_batch --cfc 180)"
    done)
    column() { awk -v k="$1" '{print $k}' <<< "$pairs" | median; }
    # The median of the pairs' shares, % (column $2 over column $1).
    share() { awk -v a="$1" -v b="$2" '{printf "%.6f\n", ($b - $a) / $a * 100}' <<< "$pairs" | median; }
    awk -v b="$bytes" -v p="$(column 1)" -v pc="$(column 2)" -v e="$(column 3)" -v ec="$(column 4)" \
        -v r="$(share 1 3)" -v rc="$(share 2 4)" 'BEGIN {
        printf "batch --parse-only: %.3f s, %.0f MB/s (CPU %.3f s)\n", p / 1e6, b / p, pc / 1e6
        printf "batch --cfc 180:    %.3f s, %.0f MB/s (CPU %.3f s)\n", e / 1e6, b / e, ec / 1e6
        printf "evaluation (CFC 180 filter, summary, quality measures, core) adds %.1f %% to parsing (CPU time: %.1f %%), medians of the pairs\n", r, rc
    }'
fi

if [ "$what" = "all" ] || [ "$what" = "report" ]; then
    echo "== rttf-sim report over 100 files (6000 samples each, 10 kHz), CFC 180 (median of 3)"
    files=()
    for i in $(seq 0 99); do files+=("$data/$(printf 'pulse_%04d.csv' "$i")"); done
    page="$root/target/bench-report.html"
    for _ in 1 2 3; do
        t0=${EPOCHREALTIME/[.,]/}; "$sim" report "${files[@]}" --cfc 180 -o "$page" 2> /dev/null; t1=${EPOCHREALTIME/[.,]/}
        echo $(( t1 - t0 ))
    done | median | awk '{printf "report, 100 files: %.2f s wall\n", $1/1e6}'
    size=$(stat -c %s "$page")
    echo "page: $((size / 1000)) kB, $((size / 100 / 1000)) kB a test"
fi

if [ "$what" = "all" ] || [ "$what" = "memory" ]; then
    echo "== rttf-sim batch peak memory (maximum resident set size), 2 jobs, CSV and JSON summaries"
    few="$root/target/bench-data-200"
    mkdir -p "$few"
    for k in $(seq 0 199); do ln -sf "$data/$(printf pulse_%04d.csv "$k")" "$few/"; done
    for dir in "$few" "$data"; do
        for ext in csv json; do
            kb=$(/usr/bin/time -f %M "$sim" batch "$dir" --jobs 2 --out "$root/target/bench-summary.$ext" 2>&1 >/dev/null | tail -1)
            echo "batch $(ls "$dir" | wc -l) files, .$ext summary: max RSS $kb kB"
        done
    done
fi

if [ "$what" = "all" ] || [ "$what" = "stages" ]; then
    echo "== rttf-sim evaluation, stage by stage, one noisy 6000-sample record (criterion)"
    cargo bench --quiet -p rttf-sim --bench evaluate_stages -- --warm-up-time 1 --measurement-time 3 2>&1 \
        | grep -E "^stages|time:" || true
    echo "(per sample: divide by 6000; the summary and core from time zero, 5001 samples)"
fi

if [ "$what" = "all" ]; then
    echo "== rttf-core streaming step (criterion)"
    cargo bench --quiet -p rttf-core --bench step -- --warm-up-time 1 --measurement-time 5 2>&1 \
        | grep -E "^evaluator|time:" || true
    echo "(per sample: divide the time per iteration by 6000)"
    cargo test --quiet -p rttf-core --test state_size -- --nocapture 2>&1 | grep size_of
fi
