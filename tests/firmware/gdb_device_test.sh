#!/usr/bin/env bash
# Device registers from gdb on gleanmer-vp: memory writes to a device go through the bus as debug
# transactions with the device's side effects (console TX prints, CLINT mtimecmp takes the
# value), reads have none; `monitor regs` and `monitor diagnose` answer; the run's cycles equal
# the run without gdb. Usage: gdb_device_test.sh GLEANMER_VP ELF GDB
set -euo pipefail
vp=$1 elf=$2 gdb=$3
source "$(dirname "$0")/gdb_test_lib.sh"

"$vp" run --elf "$elf" > "$work/plain.log" 2>&1
start_vp_under_gdb run --elf "$elf" --max-seconds 60
# Console TX is 0x30001000, STATUS 0x30001004; CLINT mtimecmp 0x02004000.
cat > "$work/commands" <<GDB
set pagination off
set confirm off
target remote 127.0.0.1:$port
break accumulate
continue
monitor cycles
set {int}0x30001000 = 0x47
set {int}0x30001000 = 0x44
set {int}0x30001000 = 0x42
set {int}0x30001000 = 0x0a
print/x *(int*)0x30001004
set {int}0x02004000 = 0x7fff0000
print/x *(int*)0x02004000
monitor regs clint
monitor regs intc
monitor regs accel
monitor regs nosuch
monitor diagnose
monitor cycles
delete
continue
GDB
run_gdb 60
expect '\[fw\] GDB$' "$work/vp.log"
expect '^\$1 = 0x1$' "$work/gdb.log"
expect '^\$2 = 0x7fff0000$' "$work/gdb.log"
expect '^mtimecmp = 0xffffffff7fff0000$' "$work/gdb.log"
expect '^0x0c0000[0-9a-f]{2} [A-Z_]+ = 0x' "$work/gdb.log"
expect '^0x2000[0-9a-f]{4} .+ = 0x' "$work/gdb.log"
expect "^no device 'nosuch'" "$work/gdb.log"
expect '^waiting: ' "$work/gdb.log"
expect '\[fw\] total=30' "$work/vp.log"
# The debugger's accesses add no time: both monitor cycles lines agree.
[ "$(grep -cE '^cycles [0-9]+ ' "$work/gdb.log")" -eq 2 ] &&
  [ "$(grep -E '^cycles [0-9]+ ' "$work/gdb.log" | sort -u | wc -l)" -eq 1 ] ||
  { echo "FAIL: monitor cycles changed across debugger accesses"; fail=1; }
same_cycles
exit $fail
