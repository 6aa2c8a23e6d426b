#!/usr/bin/env bash
# A real headless browser for the review report's tests (Debian's
# `chromium`, and `pdfinfo` from poppler-utils to count a PDF's pages).
# Idempotent.
#
#   scripts/browser.sh [check]  check the browser; install what is missing
#                               when root (apt-get), else print what is
#                               missing and exit 1
#   scripts/browser.sh test     check, then the report's browser tests
#                               (host-sim/tests/browser.rs), which fail
#                               rather than skip (RTTF_REQUIRE_BROWSER=1)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# tool:debian-package
REQUIRED=(
    "chromium:chromium"
    "pdfinfo:poppler-utils"
)

check() {
    local missing=""
    for entry in "${REQUIRED[@]}"; do
        local tool="${entry%%:*}" package="${entry##*:}"
        if ! command -v "$tool" >/dev/null 2>&1; then
            missing="$missing $package"
        fi
    done
    if [ -z "$missing" ]; then
        echo "browser: $(chromium --version 2>/dev/null || echo chromium), $(pdfinfo -v 2>&1 | head -1)"
        return 0
    fi
    if [ "$(id -u)" = 0 ]; then
        echo "browser: installing$missing"
        export DEBIAN_FRONTEND=noninteractive
        # shellcheck disable=SC2086
        apt-get update && apt-get install -y --no-install-recommends $missing
        return 0
    fi
    echo "browser: missing$missing; as root:" >&2
    echo "  apt-get update && apt-get install -y --no-install-recommends$missing" >&2
    return 1
}

case "${1:-check}" in
    check) check ;;
    test)
        check
        cd "$ROOT"
        RTTF_REQUIRE_BROWSER=1 cargo test -p rttf-sim --test browser -- --nocapture
        ;;
    *)
        echo "usage: $0 [check|test]" >&2
        exit 2
        ;;
esac
