#!/usr/bin/env bash
# The VP's own diagnosis of a firmware bug (docs/firmware.md "Faults and hangs"): runs one of the
# buggy firmwares (firmware/rv32/programs/buggy_frames.c and friends) on gleanmer-vp and checks
# the documented exit code and the VP's one line naming the cause and the function:line.
#   diagnosis_test.sh <gleanmer-vp> <firmware dir> <case>
set -euo pipefail
vp=$1 fw=$2 case=$3
out=$(mktemp)
trap 'rm -f "$out"' EXIT
expect_code=0
declare -a patterns
case $case in
  irq_masked)
    args=(--elf "$fw/buggy_irq_masked.elf" --scenario room --frames 2 --no-frame-cache)
    expect_code=125
    patterns=("diagnosis: the accelerator's DONE interrupt is masked: IRQ_STATUS.DONE is set but IRQ_ENABLE is 0x0.*; the CPU sleeps in WFI at gleanmer_wait_event\+0x[0-9a-f]+ at .*sw-driver/src/intc.c:[0-9]+ .*called from main\+0x[0-9a-f]+ at .*buggy_frames.c:[0-9]+"
              "waiting: accelerator: idle, 1 frame done, .*IRQ_ENABLE 0x0, IRQ_STATUS 0x1") ;;
  no_start)
    args=(--elf "$fw/buggy_no_start.elf" --scenario room --frames 2 --no-frame-cache)
    expect_code=125
    patterns=("diagnosis: START_FRAME was never written for frame 0: the accelerator is idle while the frame's rows wait in the depth FIFO \(4 of 4 rows\); the CPU sleeps in WFI at .*called from main\+0x[0-9a-f]+ at .*buggy_frames.c:[0-9]+") ;;
  no_ack)
    args=(--elf "$fw/buggy_no_ack.elf" --scenario room --frames 2 --no-frame-cache)
    expect_code=123
    patterns=("diagnosis: the accelerator's DONE was never acknowledged: IRQ_STATUS.DONE stayed set.*; the CPU sleeps in WFI at .*called from main\+0x[0-9a-f]+ at .*buggy_frames.c:[0-9]+") ;;
  readonly_store)
    args=(--elf "$fw/buggy_readonly_store.elf" --scenario room --frames 1 --no-frame-cache)
    expect_code=127
    patterns=("bus error: store of 4 bytes at 0x2000000c \(accel STATUS \+0xc\): slave error \(SLVERR\): STATUS is read-only; pc 0x[0-9a-f]+ in main\+0x[0-9a-f]+ at .*buggy_frames.c:[0-9]+ \(inlined gleanmer_write32 at .*mmio.h:[0-9]+\)") ;;
  narrow_store)
    args=(--elf "$fw/buggy_narrow_store.elf" --scenario room --frames 1 --no-frame-cache)
    expect_code=127
    patterns=("bus error: store of 1 byte at 0x20000010 \(accel IRQ_ENABLE \+0x10\): slave error \(SLVERR\): IRQ_ENABLE takes 4-byte accesses, not 1-byte ones; pc 0x[0-9a-f]+ in main\+0x[0-9a-f]+ at .*buggy_frames.c:[0-9]+") ;;
  writeonly_load)
    args=(--elf "$fw/buggy_writeonly_load.elf" --scenario room --frames 1 --no-frame-cache)
    expect_code=127
    patterns=("bus error: load of 4 bytes at 0x20000008 \(accel CONTROL \+0x8\): slave error \(SLVERR\): CONTROL is write-only; pc 0x[0-9a-f]+ in main\+0x[0-9a-f]+ at .*buggy_frames.c:[0-9]+") ;;
  unmapped_fetch)
    args=(--elf "$fw/bad_unmapped.elf")
    expect_code=127
    patterns=("bus error: fetch of 4 bytes at 0x[0-9a-f]+ \(no device\): decode error \(DECERR\): nothing is mapped at this address") ;;
  bss_config)
    args=(--elf "$fw/buggy_bss_config.elf" --scenario room --frames 1 --no-frame-cache)
    expect_code=5
    patterns=("'gleanmer_config_block' at 0x[0-9a-f]+ is not in an initialised section") ;;
  max_cycles_wfi)
    args=(--elf "$fw/bad_sleep.elf" --max-cycles 100000)
    expect_code=121
    patterns=("max-cycles: 100000 cycles; pc 0x[0-9a-f]+ in main\+0x[0-9a-f]+ at .*bad_sleep.c:[0-9]+"
              "diagnosis: the CPU sleeps in WFI and no enabled interrupt is pending \(mie 0x0\)"
              "the firmware did not exit \(process exit 121\)") ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
rc=0
"$vp" run "${args[@]}" > "$out" 2>&1 || rc=$?
cat "$out"
fail=0
[ "$rc" -eq "$expect_code" ] || { echo "FAIL: exit code $rc, expected $expect_code"; fail=1; }
for p in "${patterns[@]}"; do
  grep -qE -- "$p" "$out" || { echo "FAIL: no line matching: $p"; fail=1; }
done
# Never an exit code for a firmware that did not exit.
if [ "$expect_code" -ge 120 ] && [ "$expect_code" -ne 127 ] && grep -q "firmware exit code" "$out"; then
  echo "FAIL: 'firmware exit code' printed for a firmware that did not exit"; fail=1
fi
exit $fail
