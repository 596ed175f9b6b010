#!/usr/bin/env bash
# Runs the firmware example on QEMU's netduinoplus2 (an STM32F405, Cortex-M4F) and
# checks it against the host:
#   firmware/run-qemu.sh [OUTDIR]     (default target/firmware-run)
# 1. builds the image (`firmware` profile: fat LTO, abort on panic; the link fails if a
#    panic is reachable) and the host checker;
# 2. runs the image with -icount shift=3 (virtual time advances 8 ns per instruction,
#    so SysTick at 168 MHz counts 1.344 per instruction): OUTDIR/output.txt;
# 3. runs it again with `-append profile` single-stepped with QEMU's execution log:
#    OUTDIR/profile.txt and OUTDIR/trace.log, and disassembles it: OUTDIR/board.s;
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

qemu "$out/output.txt" -icount shift=3,align=off,sleep=off
qemu "$out/profile.txt" -icount shift=3,align=off,sleep=off -append profile \
    -singlestep -d exec,nochain -D "$out/trace.log"
arm-none-eabi-objdump -d --no-show-raw-insn "$image" > "$out/board.s"

status=0
target/release/check "$out/output.txt" --profile "$out/profile.txt" \
    --trace "$out/trace.log" --disasm "$out/board.s" > "$out/report.md" || status=$?
cat "$out/report.md"
exit "$status"
