#!/usr/bin/env bash
# gdb on gleanmer-vp does not change simulated time: run gdb_target.elf once without gdb, once
# with --gdb 0 (the VP picks a free port and prints it) under gdb-multiarch with a breakpoint,
# stepi, a (software, single-stepped) write watchpoint and continue; the firmware's output and the final cycle count must be
# those of the run without gdb. Usage: gdb_vp_cycles_test.sh GLEANMER_VP ELF GDB
set -euo pipefail
vp=$1 elf=$2 gdb=$3
source "$(dirname "$0")/gdb_test_lib.sh"

"$vp" run --elf "$elf" > "$work/plain.log" 2>&1
start_vp_under_gdb run --elf "$elf" --max-seconds 60
cat > "$work/commands" <<GDB
set pagination off
set confirm off
set can-use-hw-watchpoints 0
target remote 127.0.0.1:$port
break accumulate
continue
stepi
stepi
stepi
print/x \$pc
watch counter
continue
continue
print counter
delete
continue
GDB
run_gdb 60
expect '^Breakpoint 1, accumulate' "$work/gdb.log"
expect '^Watchpoint 2: counter' "$work/gdb.log"
expect '^Old value = 0$' "$work/gdb.log"
expect '^New value = 2$' "$work/gdb.log"
expect '^Breakpoint 1, accumulate \(value=(value@entry=)?2\)' "$work/gdb.log"
expect '^\$2 = 2$' "$work/gdb.log"
expect '\[fw\] total=30' "$work/vp.log"
same_cycles
exit $fail
