#!/usr/bin/env bash
# Builds and tests the C interface end to end (run from anywhere):
#
#   1. cargo test: the exported functions from Rust, include/rttf.h is
#      what cbindgen makes of src/ (and abi/) today, and abi/'s conversions
#      and constants (the C types shared with the host's plug-in loader);
#   2. the host static library and C programs (cc -std=c11 -Wall -Wextra
#      -Werror): the error-path tests, and the example evaluator on every
#      shipped pulse (ffi/examples/pulses, examples/pulses, and the recorded
#      ones of ../shared when present), compared byte for byte with the Rust
#      reference (examples/reference.rs: rttf-core directly, no C) and
#      exactly, for RTTF and steps, with `rttf-sim evaluate`;
#   3. the thumbv7em-none-eabihf static library (Debian's Rust) and the
#      bare-metal C programs (arm-none-eabi-gcc, newlib, semihosting) in QEMU
#      mps2-an386: the error-path tests, and the example streaming the
#      spring-mass pulse from flash, whose output must equal the host's;
#   4. the link-time panic proof, both ways: the release libraries link
#      (no panic path), and a library with a planted panic path does not.
#
# Needs: cargo (host), cc, python3, and for steps 3-4 Debian's rustc-web, cargo-web,
# rust-web-src, gcc-arm-none-eabi, libnewlib-arm-none-eabi, qemu-system-arm
# (scripts/setup.sh installs them). Ends with a "N passed, N failed" line;
# the exit status is 0 only when every check passed.
set -uo pipefail

FFI="$(cd "$(dirname "$0")/.." && pwd)"
cd "$FFI"
OUT=target/c
mkdir -p "$OUT"

passed=0
failed=0
pass() { passed=$((passed + 1)); echo "ok: $*"; }
fail() { failed=$((failed + 1)); echo "FAILED: $*"; }
finish() {
    echo
    echo "$passed passed, $failed failed"
    [ "$failed" -eq 0 ]
    exit $?
}
# Runs a command; a failure is counted and ends the run when $2 = fatal.
step() {
    local what="$1" mode="$2"
    shift 2
    if "$@"; then
        pass "$what"
    else
        fail "$what"
        [ "$mode" = fatal ] && finish
    fi
}

CFLAGS=(-std=c11 -Wall -Wextra -Werror -pedantic -O2 -Iinclude)
ARM=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
ARM_LINK=(--specs=rdimon.specs -nostartfiles -T examples/baremetal/mps2-an386.ld
    -Wl,--gc-sections -Wl,--no-warn-execstack)
QEMU=(timeout 60 qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -nographic
    -semihosting-config enable=on,target=native -kernel)
CLEARANCES=(-c 0.127 -c 0.1524)
HOST_LIB=target/release
THUMB_LIB=target/thumbv7em-none-eabihf/release
# Debian's Rust, for the cross build only (rustup's stays the host's).
thumb_cargo() {
    PATH="/usr/bin:$PATH" RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 /usr/bin/cargo "$@" \
        --release --target thumbv7em-none-eabihf -Zbuild-std=core
}

# ---------------------------------------------------------------- 1. Rust
step "cargo test (unit tests, header up to date, the shared C types of abi/)" fatal cargo test --quiet --workspace --all-targets
step "cargo build --release (host static library)" fatal cargo build --quiet --release
step "reference evaluator builds" fatal cargo build --quiet --release --example reference

# ---------------------------------------------------------------- 2. host C
host_cc() { cc "${CFLAGS[@]}" "$@" -L"$HOST_LIB" -lrttf_ffi -lm -Wl,--gc-sections; }
step "host C builds" fatal eval \
    'host_cc tests/c/test_errors.c -o "$OUT/test_errors" &&
     host_cc examples/host/rttf_eval.c examples/host/pulse_csv.c examples/common/report.c -o "$OUT/rttf_eval" &&
     cc "${CFLAGS[@]}" examples/host/gen_pulse_header.c examples/host/pulse_csv.c -o "$OUT/gen_pulse_header"'

# The plug-in ABI: the C window algorithm as a shared library (strict
# flags); host-sim/tests/plugin.rs loads it and checks it against the Rust
# window step for step.
step "C plug-in window_plugin.c builds as a shared library (rttf_algorithm.h)" keep \
    cc "${CFLAGS[@]}" -fPIC -shared examples/plugin/window_plugin.c -o "$OUT/libwindow_plugin.so" -lm
"$OUT/test_errors" | tee "$OUT/test_errors.host.txt"
if [ "${PIPESTATUS[0]}" -eq 0 ] && grep -q "^[0-9]* passed, 0 failed$" "$OUT/test_errors.host.txt"; then
    pass "C error-path tests (host)"
else
    fail "C error-path tests (host)"
fi

# Output file stem for a pulse file: its path with / and . replaced.
stem() { printf '%s' "$1" | tr '/.' '__'; }
PULSES=(examples/pulses/*.csv)
if [ -d ../examples/pulses ]; then
    PULSES+=(../examples/pulses/*.csv)
fi
RECORDED=../../shared/data/recorded
if [ -d "$RECORDED" ]; then
    PULSES+=("$RECORDED"/*.csv)
elif [ -n "${RTTF_REQUIRE_SHARED_DATA:-}" ]; then
    echo "FAILED: no recorded pulses at $RECORDED, and RTTF_REQUIRE_SHARED_DATA is set" >&2
    exit 1
else
    echo "SKIPPED: no recorded pulses at $RECORDED (the shared data folder is absent)"
fi

compare_with_reference() { # FILE: C example output == Rust reference output, byte for byte
    local s
    s="$OUT/$(stem "$1")"
    "$OUT/rttf_eval" "${CLEARANCES[@]}" "$1" > "$s.c.txt" &&
        "$HOST_LIB/examples/reference" "${CLEARANCES[@]}" "$1" > "$s.rust.txt" &&
        diff -u "$s.rust.txt" "$s.c.txt"
}
for pulse in "${PULSES[@]}"; do
    step "rttf_eval = reference: $pulse" keep compare_with_reference "$pulse"
done
cat "$OUT/$(stem examples/pulses/spring_mass_14mph_10in.csv).c.txt"

# ---------------------------------------------------------------- 2b. rttf-sim
# The C example (from time zero, -z, as rttf-sim evaluates) against
# `rttf-sim evaluate` for the same files: t_clearance, RTTF, known step and
# fire-required step, exactly (scripts/compare_sim.py). RTTF_SIM=path skips
# the build.
SIM="${RTTF_SIM:-../target/release/rttf-sim}"
if [ -z "${RTTF_SIM:-}" ]; then
    step "rttf-sim builds (host workspace)" keep \
        cargo build --quiet --release -p rttf-sim --manifest-path ../Cargo.toml
fi
compare_with_sim() { # FILE
    local s
    s="$OUT/$(stem "$1")"
    "$OUT/rttf_eval" -z "${CLEARANCES[@]}" "$1" > "$s.z.txt" &&
        "$SIM" evaluate --format json --clearance 0.127m --clearance 0.1524m --inflation 30ms \
            "$1" > "$s.sim.json" &&
        python3 scripts/compare_sim.py "$s.z.txt" "$s.sim.json" 0.030
}
for pulse in "${PULSES[@]}"; do
    step "rttf_eval = rttf-sim evaluate: $pulse" keep compare_with_sim "$pulse"
done

# ---------------------------------------------------------------- 3. bare metal
missing=()
for tool in /usr/bin/cargo /usr/bin/rustc arm-none-eabi-gcc qemu-system-arm; do
    command -v "$tool" > /dev/null || missing+=("$tool")
done
[ -d /usr/lib/rustlib/src/rust/library ] || missing+=("rust-web-src")
if [ "${#missing[@]}" -gt 0 ]; then
    fail "cross toolchain present (missing: ${missing[*]}; run scripts/setup.sh)"
    finish
fi
step "thumbv7em-none-eabihf static library (Debian Rust)" fatal thumb_cargo build --quiet

arm_cc() { arm-none-eabi-gcc "${ARM[@]}" "${CFLAGS[@]}" -ffunction-sections -fdata-sections "$@"; }
BAREMETAL_PULSE=examples/pulses/spring_mass_14mph_10in.csv
step "bare-metal C builds" fatal eval \
    '"$OUT/gen_pulse_header" "$BAREMETAL_PULSE" > "$OUT/pulse_data.h" &&
     arm_cc -I"$OUT" examples/baremetal/main.c examples/baremetal/startup.c examples/common/report.c \
        "${ARM_LINK[@]}" -L"$THUMB_LIB" -lrttf_ffi -o "$OUT/rttf_baremetal.elf" &&
     arm_cc tests/c/test_errors.c examples/baremetal/startup.c \
        "${ARM_LINK[@]}" -L"$THUMB_LIB" -lrttf_ffi -lm -o "$OUT/test_errors.elf"'

"${QEMU[@]}" "$OUT/test_errors.elf" > "$OUT/test_errors.qemu.txt"
status=$?
cat "$OUT/test_errors.qemu.txt"
if [ "$status" -eq 0 ] && grep -q "^[0-9]* passed, 0 failed$" "$OUT/test_errors.qemu.txt"; then
    pass "C error-path tests (QEMU mps2-an386)"
else
    fail "C error-path tests (QEMU mps2-an386, exit status $status)"
fi

"${QEMU[@]}" "$OUT/rttf_baremetal.elf" > "$OUT/baremetal.txt"
status=$?
cat "$OUT/baremetal.txt"
host_out="$OUT/$(stem "$BAREMETAL_PULSE").c.txt"
if [ "$status" -eq 0 ] && diff -u "$host_out" "$OUT/baremetal.txt"; then
    pass "bare-metal output (QEMU) = host output for $BAREMETAL_PULSE"
else
    fail "bare-metal output (QEMU, exit status $status) = host output for $BAREMETAL_PULSE"
fi

# ---------------------------------------------------------------- 4. panic proof
# Every program above linked against the release libraries, whose panic
# handler calls an undefined symbol: no panic path survived. The control: a
# library with a planted bounds check must fail to link, naming the symbol.
step "planted panic path: library builds" keep \
    cargo build --quiet --release --features panic-probe --target-dir target/panic-probe
if host_cc_probe=$(cc "${CFLAGS[@]}" tests/c/test_errors.c -Ltarget/panic-probe/release -lrttf_ffi -lm \
    -Wl,--gc-sections -o "$OUT/test_errors_probe" 2>&1); then
    fail "planted panic path fails the C link"
elif grep -q "undefined reference to .rttf_ffi_panic_path_survived" <<< "$host_cc_probe"; then
    pass "planted panic path fails the C link (undefined rttf_ffi_panic_path_survived)"
else
    fail "planted panic path fails the C link for the expected reason: $host_cc_probe"
fi

# ---------------------------------------------------------------- figures
echo
echo "static libraries: host $(stat -c %s "$HOST_LIB/librttf_ffi.a") bytes," \
    "thumbv7em $(stat -c %s "$THUMB_LIB/librttf_ffi.a") bytes"
arm-none-eabi-size "$OUT/rttf_baremetal.elf" "$OUT/test_errors.elf"
finish
