#!/usr/bin/env bash
# Runs the firmware example on QEMU's netduinoplus2 (an STM32F405, Cortex-M4F) and
# checks it against the host:
#   firmware/run-qemu.sh [OUTDIR]     (default target/firmware-run)
# 1. builds the image (`firmware` profile: fat LTO, abort on panic; the link fails if a
#    panic is reachable) and the host checker;
# 2. runs the image with -icount shift=3 (virtual time advances 8 ns per instruction,
#    so SysTick at 168 MHz counts 1.344 per instruction): OUTDIR/output.txt;
# 3. runs it again with `-append profile` single-stepped with QEMU's execution log:
#    OUTDIR/profile.txt and OUTDIR/trace.log, and disassembles it: OUTDIR/board.s
#    (and fails if its symbols, OUTDIR/symbols.txt, include an allocator);
# 4. `check` compares every command with the host's f32 and f64 runs and prints the
#    error and cost tables (OUTDIR/report.md); exits non-zero on a failed check.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/firmware-run}"
mkdir -p "$out"
image=target/thumbv7em-none-eabihf/firmware/board

cargo build --profile firmware --locked --target thumbv7em-none-eabihf -p exodyn-firmware --bin board
cargo build --release --locked -p exodyn-firmware --bin check

qemu() {
    # Semihosting output to a file; no monitor, no serial; a minute is ample (the run
    # takes under a second).
    timeout 120 qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial none \
        -chardev file,id=semihosting,path="$1" \
        -semihosting-config enable=on,target=native,chardev=semihosting \
        -kernel "$image" "${@:2}"
}

# One instruction per translation block, so that the execution log has every
# instruction: `-singlestep` until QEMU 8.0, `-accel tcg,one-insn-per-tb=on` after.
qemu_version=$(qemu-system-arm --version | sed -n 's/.*version \([0-9]*\)\.\([0-9]*\).*/\1 \2/p')
read -r major minor <<<"$qemu_version"
if [ "${major:-0}" -gt 8 ] || { [ "${major:-0}" -eq 8 ] && [ "${minor:-0}" -ge 1 ]; }; then
    one_insn=(-accel tcg,one-insn-per-tb=on)
else
    one_insn=(-singlestep)
fi
qemu "$out/output.txt" -icount shift=3,align=off,sleep=off
qemu "$out/profile.txt" -icount shift=3,align=off,sleep=off -append profile \
    "${one_insn[@]}" -d exec,nochain -D "$out/trace.log"
arm-none-eabi-objdump -d --no-show-raw-insn "$image" > "$out/board.s"
# No heap: the image links no allocator (no `alloc` crate, no global allocator, no
# `malloc`).
arm-none-eabi-nm "$image" > "$out/symbols.txt"
if grep -E "__rust_alloc|__rg_alloc|__rdl_alloc|__rust_no_alloc_shim|[^a-z_]malloc$" "$out/symbols.txt"; then
    echo "run-qemu.sh: the image links an allocator (above)" >&2
    exit 1
fi

status=0
target/release/check "$out/output.txt" --profile "$out/profile.txt" \
    --trace "$out/trace.log" --disasm "$out/board.s" > "$out/report.md" || status=$?
cat "$out/report.md"
exit "$status"
