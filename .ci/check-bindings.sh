#!/usr/bin/env bash
# Regenerates the Rust declarations of the C++ shim (cpp/grit_shim.h) with bindgen and fails
# when they differ from the committed src/sumo/ffi_generated.rs.
#   .ci/check-bindings.sh            check (CI)
#   .ci/check-bindings.sh --update   rewrite the committed file
# bindgen needs libclang; when none is found it is installed with apt-get (Debian: libclang1-N
# for the library and libclang-common-N-dev for clang's own headers such as stddef.h).
set -euo pipefail
cd "$(dirname "$0")/.."

find_libclang() {
    local d
    if [[ -n "${LIBCLANG_PATH:-}" ]] && { compgen -G "$LIBCLANG_PATH/libclang.so*" || compgen -G "$LIBCLANG_PATH/libclang-[0-9]*.so*"; } >/dev/null; then
        return 0
    fi
    for d in /usr/lib/llvm-*/lib /usr/lib/x86_64-linux-gnu /usr/lib64 /usr/local/lib; do
        # libclang.so* or libclang-<version>.so*, not libclang-cpp (the C++ library, which
        # bindgen cannot use and which some machines have without libclang).
        if compgen -G "$d/libclang.so*" >/dev/null || compgen -G "$d/libclang-[0-9]*.so*" >/dev/null; then
            if compgen -G "$d/clang/*/include/stddef.h" >/dev/null || [[ "$d" != /usr/lib/llvm-* ]]; then
                export LIBCLANG_PATH="$d"
                return 0
            fi
        fi
    done
    return 1
}

if ! find_libclang; then
    if [[ $(id -u) -ne 0 ]] || ! command -v apt-get >/dev/null; then
        echo "check-bindings: libclang not found and cannot be installed (need root and apt-get); set LIBCLANG_PATH" >&2
        exit 1
    fi
    echo "check-bindings: installing libclang with apt-get" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    ver=$(apt-cache search --names-only '^libclang1-[0-9]+$' | sed -E 's/^libclang1-([0-9]+).*/\1/' | sort -n | tail -1)
    if [[ -z "$ver" ]]; then
        echo "check-bindings: no libclang1-N package in the apt sources" >&2
        exit 1
    fi
    apt-get install -y -qq --no-install-recommends "libclang1-$ver" "libclang-common-$ver-dev" >/dev/null
    find_libclang || { echo "check-bindings: libclang still not found after installing" >&2; exit 1; }
fi

committed=src/sumo/ffi_generated.rs
if [[ "${1:-}" == "--update" ]]; then
    GRIT_BINDINGS_OUT="$PWD/$committed" cargo check --quiet --lib --features bindgen
    echo "check-bindings: rewrote $committed"
    exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
GRIT_BINDINGS_OUT="$tmp/ffi_generated.rs" cargo check --quiet --lib --features bindgen
if ! diff -u "$committed" "$tmp/ffi_generated.rs"; then
    echo "check-bindings: $committed is stale; run .ci/check-bindings.sh --update and commit it" >&2
    exit 1
fi
echo "check-bindings: $committed is up to date"
