#!/usr/bin/env bash
# Debugging the frame loop does not change simulated time: two room frames and a query phase,
# once without gdb, once under gdb-multiarch with a breakpoint in the frame loop's event handler,
# single steps, `next`, a hardware watchpoint on the count of frames done and continue. The
# console output and the final instructions and cycles must be those of the run without gdb.
# Usage: gdb_frame_loop_test.sh GLEANMER_VP FRAME_LOOP_ELF GDB
set -euo pipefail
vp=$1 elf=$2 gdb=$3
source "$(dirname "$0")/gdb_test_lib.sh"
args=(run --scenario room --frames 2 --set query.coordinates=32 --elf "$elf")
"$vp" "${args[@]}" > "$work/plain.log" 2>&1
start_vp_under_gdb "${args[@]}" --max-seconds 120
cat > "$work/commands" <<GDB
set pagination off
set confirm off
target remote 127.0.0.1:$port
break on_accel_event
continue
stepi
stepi
next
delete
watch loop.done
continue
delete
continue
GDB
run_gdb 100
expect '^Breakpoint 1, on_accel_event' "$work/gdb.log"
expect "^Hardware watchpoint 2: loop.done" "$work/gdb.log"
expect '^New value = 1$' "$work/gdb.log"
same_cycles
diff <(grep '^\[fw\]' "$work/plain.log") <(grep '^\[fw\]' "$work/vp.log") ||
  { echo "FAIL: the console output differs under gdb"; fail=1; }
exit $fail
