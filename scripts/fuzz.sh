#!/usr/bin/env bash
# Coverage-guided fuzzing (cargo-fuzz, libFuzzer) of fuzz/: its own
# workspace, built with sanitizer coverage and AddressSanitizer on the stable
# toolchain (nightly flags through RUSTC_BOOTSTRAP=1, as the firmware build).
#
#   scripts/fuzz.sh build              build every target
#   scripts/fuzz.sh replay             run every committed seed and
#                                      regression input once (fuzz/seeds/T/)
#   scripts/fuzz.sh run SECONDS [T...] fuzz each target (all by default) for
#                                      SECONDS, growing fuzz/corpus/T/ from
#                                      the seeds; prints each one's stats
#   scripts/fuzz.sh test               build, replay, then each target for
#                                      $RTTF_FUZZ_TEST_SECONDS (default 8) s:
#                                      what the test command runs
#
# A crash stops the run and leaves its input in fuzz/artifacts/T/; the
# command to reproduce it is printed (cargo fuzz run T ARTIFACT). Installs
# cargo-fuzz (cargo install) when it is missing.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CARGO_FUZZ_VERSION=0.13.2
TARGETS=(csv isomme ev5 zip link_decode link_device link_host evaluator ffi_config)
export RUSTC_BOOTSTRAP=1

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "-- installing cargo-fuzz $CARGO_FUZZ_VERSION"
    cargo install --locked --version "$CARGO_FUZZ_VERSION" cargo-fuzz
fi
cd "$ROOT/fuzz"
# The targets that read folders make one scratch folder per process in the
# temp directory; keep them in the build folder, emptied on every run.
export TMPDIR="$ROOT/fuzz/target/scratch"
rm -rf "$TMPDIR"
mkdir -p "$TMPDIR"

build() {
    cargo fuzz build
}

replay() {
    for t in "${TARGETS[@]}"; do
        # -runs=0: every input once, exit status 0 unless one fails.
        if cargo fuzz run "$t" "seeds/$t" -- -runs=0 >"/tmp/rttf-fuzz-replay-$t.log" 2>&1; then
            echo "-- replay $t: $(ls "seeds/$t" | wc -l) inputs ok"
        else
            tail -n 40 "/tmp/rttf-fuzz-replay-$t.log" >&2
            echo "replay $t: FAILED; reproduce with: (cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz run $t seeds/$t -- -runs=0)" >&2
            return 1
        fi
    done
}

run() { # SECONDS TARGET...
    local secs="$1"
    shift
    local targets=("$@")
    [ ${#targets[@]} -gt 0 ] || targets=("${TARGETS[@]}")
    for t in "${targets[@]}"; do
        mkdir -p "corpus/$t"
        echo "-- fuzz $t for $secs s"
        if ! cargo fuzz run "$t" "corpus/$t" "seeds/$t" -- \
            -max_total_time="$secs" -print_final_stats=1 -max_len=65536 \
            >"corpus/$t.log" 2>&1; then
            tail -n 40 "corpus/$t.log" >&2
            echo "fuzz $t: FAILED; reproduce with: (cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz run $t artifacts/$t/<crash file>)" >&2
            return 1
        fi
        # The final stats: executions, coverage (cov: edges, ft: features).
        grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb" "corpus/$t.log" | tr '\n' ' '
        echo
    done
}

case "${1:-}" in
    build) build ;;
    replay) replay ;;
    run)
        [ $# -ge 2 ] || { echo "usage: scripts/fuzz.sh run SECONDS [TARGET...]" >&2; exit 2; }
        secs="$2"
        shift 2
        run "$secs" "$@"
        ;;
    test)
        build
        replay
        run "${RTTF_FUZZ_TEST_SECONDS:-8}"
        ;;
    *)
        echo "usage: scripts/fuzz.sh build|replay|run SECONDS [TARGET...]|test" >&2
        exit 2
        ;;
esac
