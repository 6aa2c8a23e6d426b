#!/usr/bin/env bash
# Cross toolchain for the Cortex-M firmware (firmware-example/) and its runs
# in QEMU's mps2-an386. Idempotent.
#
#   scripts/firmware-toolchain.sh [check]   check the toolchain; install what is
#                                           missing when root (apt-get), else
#                                           print what is missing and exit 1
#   scripts/firmware-toolchain.sh build     build both firmware binaries (release),
#                                           the panic-freedom proof of `replay`, and
#                                           `selftest-defmt` (`--features defmt`)
#   scripts/firmware-toolchain.sh selftest  run the built-in self-test in QEMU
#                                           (exit status from semihosting)
#   scripts/firmware-toolchain.sh selftest-defmt  the defmt self-test in QEMU, its
#                                           frames decoded by `defmt-print` (installed
#                                           when missing) and the log checked
#   scripts/firmware-toolchain.sh replay    replay a pulse to the `replay` firmware
#                                           over QEMU's UART0 on a loopback TCP port
#   scripts/firmware-toolchain.sh measure   flash/RAM (llvm-size), evaluator size,
#                                           longest per-sample instruction paths
#   scripts/firmware-toolchain.sh all       all of the above, in order
#   scripts/firmware-toolchain.sh host-tests       the firmware crates' host tests
#   scripts/firmware-toolchain.sh replay-examples  every example pulse through QEMU
#                                           with `rttf-sim replay --qemu`
#   scripts/firmware-toolchain.sh score-qemu  a matrix scored by the firmware in
#                                           QEMU equals the host's scorecard
#   scripts/firmware-toolchain.sh soak [SECONDS]  the replay firmware under a link
#                                           fault campaign (1 in 10^4 bytes flipped,
#                                           dropped or duplicated each way), every
#                                           status checked; default 1800 s
#                                           (`cargo xtask soak --firmware`)
#   scripts/firmware-toolchain.sh test      check, host tests, build, self-test (plain
#                                           and defmt), replays, score --qemu, a
#                                           20 s soak and measurements
#
# The firmware builds with Debian's Rust (rustc-web/cargo-web, 1.96, with the
# standard library's source for -Zbuild-std), not the rustup toolchain: it is
# called with /usr/bin first on PATH for those commands only.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FW="$ROOT/firmware-example"
BOARD="$FW/board"
ELF_DIR="$FW/target/thumbv7em-none-eabihf/release"
QEMU_TIMEOUT="${QEMU_TIMEOUT:-60}"
# The defmt decoder (`cargo install --locked`), the version of the
# `defmt` 1.x wire format the firmware's `defmt` 1.2 writes.
DEFMT_PRINT_VERSION=1.2.0
QEMU=(qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -semihosting-config enable=on,target=native)

# tool-or-path:debian-package
REQUIRED=(
    "/usr/bin/cargo:cargo-web"
    "/usr/bin/rustc:rustc-web"
    "/usr/lib/rustlib/src/rust/library/Cargo.lock:rust-web-src"
    "ld.lld:lld"
    "qemu-system-arm:qemu-system-arm"
    "arm-none-eabi-gcc:gcc-arm-none-eabi"
    "/usr/lib/arm-none-eabi/newlib/libc.a:libnewlib-arm-none-eabi"
    "llvm-objdump:llvm"
    "llvm-size:llvm"
    "llvm-nm:llvm"
    "python3:python3"
)

have() {
    case "$1" in
        /*) [ -e "$1" ] ;;
        *) command -v "$1" >/dev/null 2>&1 ;;
    esac
}

missing_packages() {
    local entry tool pkg out=()
    for entry in "${REQUIRED[@]}"; do
        tool="${entry%%:*}"
        pkg="${entry##*:}"
        if ! have "$tool"; then
            case " ${out[*]-} " in *" $pkg "*) ;; *) out+=("$pkg") ;; esac
        fi
    done
    echo "${out[@]-}"
}

check() {
    local missing
    missing="$(missing_packages)"
    if [ -z "$missing" ]; then
        echo "firmware toolchain: complete"
        return 0
    fi
    if [ "$(id -u)" -eq 0 ]; then
        echo "firmware toolchain: installing $missing"
        export DEBIAN_FRONTEND=noninteractive
        # shellcheck disable=SC2086
        apt-get update && apt-get install -y $missing
        missing="$(missing_packages)"
        if [ -n "$missing" ]; then
            echo "firmware toolchain: still missing after install: $missing" >&2
            return 1
        fi
        echo "firmware toolchain: complete"
        return 0
    fi
    echo "firmware toolchain: missing Debian packages: $missing" >&2
    echo "install them as root with:" >&2
    echo "  apt-get update && apt-get install -y $missing" >&2
    return 1
}

debian_cargo() {
    (cd "$BOARD" && PATH="/usr/bin:$PATH" RUSTC_BOOTSTRAP=1 cargo "$@")
}

build() {
    check
    # The panic-freedom proof first (its panic handler calls an undefined
    # symbol: the link fails if any panic path survives), then the normal
    # binaries, which are the ones run and measured.
    debian_cargo build --release --features panic-proof --bin replay
    echo "panic-proof: the replay firmware links with no reachable panic path"
    # The self-test logging through defmt alone, kept apart as
    # `selftest-defmt` (the plain build below puts the plain `selftest` back,
    # which is the one run and measured).
    debian_cargo build --release --features defmt --bin selftest
    cp "$ELF_DIR/selftest" "$ELF_DIR/selftest-defmt"
    debian_cargo build --release
    echo "built: $ELF_DIR/selftest $ELF_DIR/replay $ELF_DIR/selftest-defmt"
}

selftest() {
    [ -x "$ELF_DIR/selftest" ] || build
    echo "running the self-test in QEMU (timeout ${QEMU_TIMEOUT}s)"
    timeout "$QEMU_TIMEOUT" "${QEMU[@]}" -nographic -kernel "$ELF_DIR/selftest"
}

# defmt-print, the host decoder of the defmt frames, by cargo install (with the
# machine's normal cargo) when missing or of another version.
defmt_print() {
    local bin="${CARGO_HOME:-$HOME/.cargo}/bin/defmt-print"
    if ! "$bin" --version 2>/dev/null | grep -qF "$DEFMT_PRINT_VERSION"; then
        echo "installing defmt-print $DEFMT_PRINT_VERSION" >&2
        cargo install --locked --version "$DEFMT_PRINT_VERSION" defmt-print >&2
    fi
    echo "$bin"
}

# The self-test built with `--features defmt`: its report goes out as defmt
# frames on semihosting's stdout (QEMU's own stdout with target=native, so
# nothing else may print there: no -nographic), captured to a file, decoded
# with `defmt-print -e ELF`, and checked: QEMU's exit status, the PASS line,
# no error line, both RTTFs within 0.1 ms of their closed forms, the fire
# algorithm's step equal to the host's, and the firmware library's own
# `fire at step` line (rttf-firmware's `info!`) at that step.
selftest_defmt() {
    [ -x "$ELF_DIR/selftest-defmt" ] || build
    local decoder dir status=0
    decoder="$(defmt_print)"
    dir="$(mktemp -d)"
    echo "running the defmt self-test in QEMU (timeout ${QEMU_TIMEOUT}s), frames decoded by defmt-print"
    timeout "$QEMU_TIMEOUT" "${QEMU[@]}" -display none -monitor none -serial null \
        -kernel "$ELF_DIR/selftest-defmt" > "$dir/frames.bin" || status=$?
    "$decoder" -e "$ELF_DIR/selftest-defmt" --log-format "{L} {s}" < "$dir/frames.bin" \
        > "$dir/log.txt" || status=1
    echo "-- decoded ($(wc -c < "$dir/frames.bin") bytes of frames, QEMU exit status $status):"
    cat "$dir/log.txt"
    python3 - "$dir/log.txt" <<'PY' || status=1
import re, sys
# One space between the fields (defmt-print pads the level to five).
log = [" ".join(l.split()) for l in open(sys.argv[1])]
def one(pattern):
    hits = [m for m in map(re.compile(pattern).fullmatch, log) if m]
    assert len(hits) == 1, f"{pattern!r}: {len(hits)} matching lines in {log}"
    return hits[0]
assert not [l for l in log if l.startswith(("ERROR", "WARN"))], log
for i in range(2):
    m = one(rf"INFO selftest: clearance {i}: RTTF Some\(([0-9.e-]+)\) s \(closed form ([0-9.e-]+) s\), fire required at step (Some\(\d+\)|None)")
    got, want = float(m[1]), float(m[2])
    assert abs(got - want) <= 0.1e-3, (i, got, want)
m = one(r"INFO selftest: fire algorithm window: fire step Some\((\d+)\) \(computed on the host: (\d+)\)")
assert m[1] == m[2], m[0]
step = m[2]
one(rf"INFO fire at step {step}")
one(rf"INFO selftest: fire line: 1 pulse\(s\), fire step Some\({step}\), seen high true, phase Latched, degraded false")
one(r"INFO selftest: PASS")
print(f"selftest-defmt: decoded log checked ({len(log)} lines): RTTFs, fire step {step}, PASS")
PY
    rm -rf "$dir"
    return $status
}

free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

replay() {
    [ -x "$ELF_DIR/replay" ] || build
    (cd "$ROOT" && cargo build --release -p rttf-link --features std --example replay-tcp)
    local target_dir port qemu_pid status=0
    target_dir="$(cd "$ROOT" && cargo metadata --format-version 1 --no-deps \
        | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')"
    port="$(free_port)"
    echo "QEMU: replay firmware with UART0 on tcp:127.0.0.1:$port"
    timeout "$QEMU_TIMEOUT" "${QEMU[@]}" -display none -monitor none \
        -serial "tcp:127.0.0.1:$port,server=on,wait=on,nodelay=on" \
        -kernel "$ELF_DIR/replay" &
    qemu_pid=$!
    timeout "$QEMU_TIMEOUT" "$target_dir/release/examples/replay-tcp" "127.0.0.1:$port" || status=$?
    kill "$qemu_pid" 2>/dev/null || true
    wait "$qemu_pid" 2>/dev/null || true
    return "$status"
}

host_tests() {
    echo "== firmware library and driver: host tests (embedded-hal-mock)"
    (cd "$FW" && cargo test --locked)
}

# Every shipped example pulse through QEMU with `rttf-sim replay --qemu`:
# the device's RTTF and fire step must equal the host's, step for step;
# then with each built-in fire algorithm configured on the device (its
# latched fire step compared with the host's `Sensor` after every frame),
# and the recorded real tests of ../shared/data/recorded/ when present.
RECORDED="${RTTF_RECORDED:-$ROOT/../shared/data/recorded}"
replay_examples() {
    [ -x "$ELF_DIR/replay" ] || build
    (cd "$ROOT" && cargo build --release --quiet -p rttf-sim)
    local sim="$ROOT/target/release/rttf-sim" ex="$ROOT/examples/pulses" alg
    local files=("$ex"/*.csv "$ex/isomme/BARRIER14/BARRIER14.mme" "$ex/ev5/BARRIER14/BARRIER14.EV5")
    timeout 300 "$sim" replay --qemu "$ELF_DIR/replay" --clearance 5in --clearance 6in "${files[@]}"
    # The sensing algorithm's fire command, carried over the link.
    timeout 120 "$sim" replay --qemu "$ELF_DIR/replay" --fire-at 20ms "$ex/barrier_14mph_c10in_sine.csv"
    # Each built-in algorithm on the device, driving its fire line.
    for alg in dv-gate window predicted immunity vt-boundary combined; do
        timeout 300 "$sim" replay --qemu "$ELF_DIR/replay" --algorithm "$alg" "${files[@]}"
    done
    # Recorded real tests (CSV, NHTSA EV5 folders, NHTSA per-curve TSV).
    if [ -d "$RECORDED" ]; then
        local rec=()
        shopt -s nullglob
        rec=("$RECORDED"/*.csv "$RECORDED"/*/*.EV5 "$RECORDED"/*/*tsv.*)
        shopt -u nullglob
        if [ "${#rec[@]}" -eq 0 ]; then
            echo "replay-examples: no recorded files (*.csv, */*.EV5, */*tsv.*) in $RECORDED"
        else
            timeout 600 "$sim" replay --qemu "$ELF_DIR/replay" "${rec[@]}"
            timeout 600 "$sim" replay --qemu "$ELF_DIR/replay" --algorithm window "${rec[@]}"
        fi
    elif [ -n "${RTTF_REQUIRE_SHARED_DATA:-}" ]; then
        echo "replay-examples: FAILED: $RECORDED is absent, and RTTF_REQUIRE_SHARED_DATA is set" >&2
        return 1
    else
        echo "replay-examples: SKIPPED the recorded real tests: $RECORDED is absent (set RTTF_RECORDED)"
    fi
}

# `rttf-sim score --qemu`: a matrix of the shipped examples (and the recorded
# Camry test when present) scored by the firmware in QEMU running `window`,
# against the same matrix scored by the host's built-in `window`: every
# event's fire time and verdict must be the same.
score_qemu() {
    [ -x "$ELF_DIR/replay" ] || build
    (cd "$ROOT" && cargo build --release --quiet -p rttf-sim)
    local sim="$ROOT/target/release/rttf-sim" ex="$ROOT/examples/pulses"
    local dir
    dir="$(mktemp -d)"
    {
        # Each event's own requirement (issue 20): blank is unbelted, a
        # belted row and the Camry's identified driver are judged by the
        # belted occupant's RTTF on the device as on the host.
        echo "file,mode,impact_speed_mps,class,occupant"
        echo "$ex/barrier_14mph_c10in_sine.csv,barrier,6.25856,must,"
        echo "$ex/halfsine_48kmh_90ms_noise.csv,barrier,13.3333,must,"
        echo "$ex/truck_35mph_c23in_tm75ms_tesw.csv,barrier,15.6464,must,"
        echo "$ex/truck_35mph_c23in_tm75ms_tesw.csv,barrier,15.6464,must,\"belted:slack=5mm,frequency=8Hz\""
        echo "$ex/ev5/BARRIER14/BARRIER14.EV5,barrier,6.25856,must,"
        if [ -d "$RECORDED" ]; then
            echo "$RECORDED/nhtsa-10146-camry-2018-ncap/v10146.EV5,barrier,15.8583,must,"
            echo "$RECORDED/nhtsa-10146-camry-2018-ncap/v10146.EV5,barrier,15.8583,must,dummy:driver"
        fi
    } > "$dir/matrix.csv"
    local alg="window:window=10ms,threshold=1m/s" status=0
    "$sim" score "$dir/matrix.csv" --algorithm "$alg" --format json > "$dir/host.json" || [ $? -eq 1 ]
    timeout 600 "$sim" score "$dir/matrix.csv" --qemu "$ELF_DIR/replay" --algorithm "$alg" \
        --format json > "$dir/device.json" || [ $? -eq 1 ]
    python3 - "$dir/host.json" "$dir/device.json" <<'PY' || status=1
import json, sys
host, device = ([json.loads(l) for l in open(p)] for p in sys.argv[1:3])
events = [(h, d) for h, d in zip(host, device) if "summary" not in h]
assert len(host) == len(device) and events, "different event counts"
for h, d in events:
    keys = ("file", "occupant", "rttf_s", "fire_s", "verdict")
    assert [h[k] for k in keys] == [d[k] for k in keys], (h, d)
    print(f"score --qemu: {h['file']} ({d['occupant']}): fire {d['fire_s']} s, RTTF {d['rttf_s']} s, {d['verdict']} (host and device agree)")
print(f"score --qemu: {len(events)} events, device fire times equal the host's")
PY
    rm -rf "$dir"
    return $status
}

# `soak-firmware` (tests/src/bin/soak_firmware.rs): random sessions to the
# replay firmware in QEMU through a fault-injecting link; exits 1 on the
# first wrong sample, disagreement or uncounted fault.
soak() { # SECONDS
    local secs="${1:-1800}"
    [ -x "$ELF_DIR/replay" ] || build
    (cd "$ROOT" && cargo build --release --quiet -p rttf-tests --bin soak-firmware)
    timeout $((secs + 300)) "$ROOT/target/release/soak-firmware" "$ELF_DIR/replay" \
        --seconds "$secs" --one-in 10000 --seed "${RTTF_SOAK_SEED:-1}"
}

measure() {
    [ -x "$ELF_DIR/selftest" ] || build
    echo "== flash and RAM (text = flash, bss + data = static RAM; stack not included)"
    llvm-size "$ELF_DIR/selftest" "$ELF_DIR/replay"
    if [ -e "$ELF_DIR/selftest-defmt" ]; then
        echo "== the same, the self-test built with --features defmt (no core::fmt)"
        llvm-size "$ELF_DIR/selftest-defmt"
    fi
    echo "== evaluator size on the target (printed by the self-test)"
    timeout "$QEMU_TIMEOUT" "${QEMU[@]}" -nographic -kernel "$ELF_DIR/selftest" | grep "size_of" || true
    echo "== longest paths through the per-sample step (Thumb-2 instructions)"
    python3 "$FW/tools/longest-path.py" "$ELF_DIR/selftest" core_step firmware_step
}

case "${1:-check}" in
    check) check ;;
    build) build ;;
    selftest) selftest ;;
    replay) replay ;;
    measure) measure ;;
    host-tests) host_tests ;;
    replay-examples) replay_examples ;;
    selftest-defmt) selftest_defmt ;;
    all) check && build && selftest && selftest_defmt && replay && measure ;;
    score-qemu) score_qemu ;;
    soak) soak "${2:-1800}" ;;
    test) check && host_tests && build && selftest && selftest_defmt && replay && replay_examples && score_qemu && soak 20 && measure ;;
    *)
        sed -n '2,33p' "$0"
        exit 2
        ;;
esac
