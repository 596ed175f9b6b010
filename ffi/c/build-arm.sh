#!/usr/bin/env bash
# Builds the C ABI for the Cortex-M4F and links c/example.c with it, then, when QEMU is
# installed, runs it on QEMU's mps2-an386 (a Cortex-M4F board) with semihosting:
#   ffi/c/build-arm.sh            (from anywhere; outputs in $CARGO_TARGET_DIR or target/)
# 1. `cargo rustc --profile firmware --crate-type staticlib` of exodyn-ffi for
#    thumbv7em-none-eabihf (fat LTO, abort on panic) with feature `panic-link-check`:
#    libexodyn_ffi.a, whose panic handler calls an undefined function (with
#    EXODYN_FFI_FEATURES=reachable-panic, a deliberate panic path too: the link must fail);
# 2. arm-none-eabi-gcc (newlib, semihosting) compiles example.c and the start-up code and
#    links them with --gc-sections: the link fails if any panic is reachable from a
#    function the C program calls;
# 3. qemu-system-arm runs the image: it must exit 0 (every check of the error paths
#    passed), and its output must equal, byte for byte, the host build's output that
#    `cargo test -p exodyn-ffi --test c_example` kept (compared only when that file
#    exists), which that test checked against Rust.
# Exits non-zero on any failure. Needs: rustup target thumbv7em-none-eabihf,
# arm-none-eabi-gcc with newlib (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi);
# optional: qemu-system-arm (Debian: qemu-system-arm).
set -euo pipefail
cd "$(dirname "$0")/../.."
target_dir="${CARGO_TARGET_DIR:-target}"
out="$target_dir/ffi-arm"
mkdir -p "$out"

# `cargo rustc --crate-type staticlib`: with the manifest's two crate types (staticlib and
# rlib) cargo would not run the profile's fat LTO.
cargo rustc --profile firmware --locked --target thumbv7em-none-eabihf -p exodyn-ffi --lib \
    --crate-type staticlib --features "panic-link-check ${EXODYN_FFI_FEATURES:-}"
lib="$target_dir/thumbv7em-none-eabihf/firmware/libexodyn_ffi.a"
# No heap in the library: no allocator symbol, defined or referenced (the C program's
# newlib has a malloc of its own, which nothing of exodyn calls).
if arm-none-eabi-nm "$lib" 2>/dev/null | grep -E "__rust_alloc|__rg_alloc|__rdl_alloc| U malloc$"; then
    echo "build-arm.sh: the static library uses an allocator (above)" >&2
    exit 1
fi

flags=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
    -std=c99 -O2 -ffp-contract=off -ffunction-sections -fdata-sections
    -Wall -Wextra -Werror)
arm-none-eabi-gcc "${flags[@]}" -pedantic -Iffi/include -c ffi/c/example.c -o "$out/example.o"
arm-none-eabi-gcc "${flags[@]}" -c ffi/c/arm/startup.c -o "$out/startup.o"
if ! arm-none-eabi-gcc "${flags[@]}" --specs=rdimon.specs -nostartfiles \
    -T ffi/c/arm/mps2-an386.ld -Wl,--gc-sections -Wl,-Map="$out/example.map" \
    "$out/startup.o" "$out/example.o" "$lib" -lm -o "$out/example.elf" 2>"$out/link.log"; then
    cat "$out/link.log" >&2
    if grep -q exodyn_ffi_panic_is_reachable "$out/link.log"; then
        echo "build-arm.sh: a panic is reachable from the C ABI (see above)" >&2
    fi
    exit 1
fi
arm-none-eabi-size "$out/example.elf"

if ! command -v qemu-system-arm >/dev/null; then
    echo "WARNING: qemu-system-arm is not installed: built, but NOT run"
    exit 0
fi
rm -f "$out/qemu-output.txt"
status=0
# Semihosting output arrives on QEMU's standard output (no monitor, no serial port); the
# run takes well under a second.
timeout 120 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native \
    -kernel "$out/example.elf" >"$out/qemu-output.txt" || status=$?
tail -n 1 "$out/qemu-output.txt" || true
if [ "$status" -ne 0 ]; then
    echo "build-arm.sh: the example failed on QEMU (status $status): $out/qemu-output.txt" >&2
    grep -E "FAIL" "$out/qemu-output.txt" >&2 || true
    exit 1
fi
host="$target_dir/tmp/exodyn-ffi-c-example/output.txt"
if [ -f "$host" ]; then
    if ! diff -q "$host" "$out/qemu-output.txt" >/dev/null; then
        echo "build-arm.sh: the Cortex-M4F output differs from the host's ($host):" >&2
        diff "$host" "$out/qemu-output.txt" | head -n 20 >&2
        exit 1
    fi
    echo "the Cortex-M4F output equals the host's, which matched Rust bit for bit"
else
    echo "note: no host output ($host; run cargo test -p exodyn-ffi --test c_example first): not compared"
fi
