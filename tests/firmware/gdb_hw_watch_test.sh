#!/usr/bin/env bash
# Hardware watchpoints (Z2/Z3/Z4) of gleanmer-vp's gdb stub: gdb-multiarch uses them by default
# for `watch`, `rwatch` and `awatch`; each stops after the access with the value gdb expects, and
# the final cycle count equals the run without gdb. Usage: gdb_hw_watch_test.sh GLEANMER_VP ELF GDB
set -euo pipefail
vp=$1 elf=$2 gdb=$3
source "$(dirname "$0")/gdb_test_lib.sh"

"$vp" run --elf "$elf" > "$work/plain.log" 2>&1
start_vp_under_gdb run --elf "$elf" --max-seconds 60
cat > "$work/commands" <<GDB
set pagination off
set confirm off
set debug remote 1
target remote 127.0.0.1:$port
watch counter
continue
continue
delete
rwatch counter
continue
delete
awatch counter
continue
delete
monitor cycles
continue
GDB
run_gdb 60
grep -v '^\[remote\]' "$work/gdb.log"
# gdb inserted hardware watchpoints (not single-stepping software ones).
expect '^Hardware watchpoint 1: counter' "$work/gdb.log"
expect 'Sending packet: \$Z2,' "$work/gdb.log"
expect 'Sending packet: \$Z3,' "$work/gdb.log"
expect 'Sending packet: \$Z4,' "$work/gdb.log"
expect 'Packet received: T05watch:' "$work/gdb.log"
expect 'Packet received: T05rwatch:' "$work/gdb.log"
expect 'Packet received: T05awatch:' "$work/gdb.log"
expect '^Old value = 0$' "$work/gdb.log"
expect '^New value = 2$' "$work/gdb.log"
expect '^New value = 6$' "$work/gdb.log"
expect '^Hardware read watchpoint 2: counter' "$work/gdb.log"
expect '^Value = 6$' "$work/gdb.log"
expect '^Hardware access \(read/write\) watchpoint 3: counter' "$work/gdb.log"
expect '^cycles [0-9]+ time .* instructions [0-9]+' "$work/gdb.log"
expect '\[fw\] total=30' "$work/vp.log"
same_cycles
exit $fail
