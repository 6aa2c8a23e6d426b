#!/usr/bin/env bash
# The same checks on every workspace of the repository: the host workspace
# (root) and the five built on their own (firmware-example/, ffi/,
# freestanding/, fuzz/, python/), whose lint tables (unsafe_code, undocumented_unsafe_blocks,
# pedantic clippy) are enforced here.
#
#   scripts/lint.sh fmt      cargo fmt --check
#   scripts/lint.sh clippy   cargo clippy -D warnings (all targets; the
#                            freestanding binary without a test harness,
#                            which cannot link beside its panic handler)
#   scripts/lint.sh doc      cargo doc, warnings and broken intra-doc links
#                            denied
#   scripts/lint.sh deps     unused dependencies (cargo machete, installed
#                            with cargo install when missing)
#
# Each prints the workspaces that failed and exits 1 if any did.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORKSPACES=(. firmware-example ffi freestanding fuzz python)
# fuzz/ is checked (not fuzzed) in the host workspace's target folder: its
# dependencies are the host's, already built there.
# python/ (the extension module) in target/python, where scripts/python.sh
# builds it.
fuzz_env() {
    if [ "$1" = fuzz ]; then echo "CARGO_TARGET_DIR=$ROOT/target"; fi
    if [ "$1" = python ]; then echo "CARGO_TARGET_DIR=$ROOT/target/python"; fi
}
MACHETE_VERSION=0.9.2
failed=()

run_in() { # DIR CMD...
    local dir="$1"
    shift
    echo "-- $dir: $*"
    (cd "$ROOT/$dir" && env $(fuzz_env "$dir") "$@") || failed+=("$dir")
}

case "${1:-}" in
    fmt)
        for w in "${WORKSPACES[@]}"; do run_in "$w" cargo fmt --all -- --check; done
        ;;
    clippy)
        for w in "${WORKSPACES[@]}"; do
            if [ "$w" = freestanding ]; then
                run_in "$w" cargo clippy --locked --bins -- -D warnings
            elif [ "$w" = fuzz ]; then
                # The targets; the library is rttf-ffi's source, linted
                # (tests included) in ffi/.
                run_in "$w" cargo clippy --locked --bins -- -D warnings
            else
                run_in "$w" cargo clippy --locked --workspace --all-targets -- -D warnings
            fi
        done
        ;;
    doc)
        export RUSTDOCFLAGS="-D warnings -D rustdoc::broken_intra_doc_links"
        for w in "${WORKSPACES[@]}"; do run_in "$w" cargo doc --locked --workspace --no-deps; done
        ;;
    deps)
        # Called as a program with the folder to scan, not as a cargo
        # subcommand: under `cargo xtask` the subcommand form took its own
        # name for the folder.
        machete="${CARGO_HOME:-$HOME/.cargo}/bin/cargo-machete"
        if ! "$machete" --version >/dev/null 2>&1; then
            echo "-- installing cargo-machete $MACHETE_VERSION"
            cargo install --locked --version "$MACHETE_VERSION" cargo-machete || exit 1
        fi
        # One run covers every Cargo.toml below the root (all workspaces).
        run_in . "$machete" .
        ;;
    *)
        echo "usage: scripts/lint.sh fmt|clippy|doc|deps" >&2
        exit 2
        ;;
esac
if [ ${#failed[@]} -gt 0 ]; then
    echo "lint $1: failed in ${failed[*]}" >&2
    exit 1
fi
echo "lint $1: ok in every workspace"
