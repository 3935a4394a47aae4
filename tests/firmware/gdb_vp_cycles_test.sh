#!/usr/bin/env bash
# gdb on gleanmer-vp does not change simulated time: run gdb_target.elf once without gdb, once
# with --gdb 0 (the VP picks a free port and prints it) under gdb-multiarch with a breakpoint,
# stepi, a (software, single-stepped) write watchpoint and continue; the firmware's output and the final cycle count must be
# those of the run without gdb. Usage: gdb_vp_cycles_test.sh GLEANMER_VP ELF GDB
set -euo pipefail
vp=$1 elf=$2 gdb=$3
source "$(dirname "$0")/gdb_wait_port.sh"
work=$(mktemp -d)
cleanup() {
  if [ -n "${vp_pid:-}" ]; then kill "$vp_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

"$vp" run --elf "$elf" > "$work/plain.log" 2>&1
"$vp" run --elf "$elf" --gdb 0 --max-seconds 60 > "$work/vp.log" 2>&1 &
vp_pid=$!
port=$(wait_gdb_port "$work/vp.log")
if [ -z "$port" ]; then
  echo "FAIL: gleanmer-vp did not print its gdb port"; cat "$work/vp.log"; exit 1
fi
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
timeout 60 "$gdb" -batch -nx -x "$work/commands" "$elf" > "$work/gdb.log" 2>&1 || true
status=0
wait "$vp_pid" || status=$?
vp_pid=
cat "$work/gdb.log"
fail=0
expect() { grep -qE -- "$1" "$2" || { echo "FAIL: $2 lacks: $1"; fail=1; }; }
expect '^Breakpoint 1, accumulate' "$work/gdb.log"
expect '^Watchpoint 2: counter' "$work/gdb.log"
expect '^Old value = 0$' "$work/gdb.log"
expect '^New value = 2$' "$work/gdb.log"
expect '^Breakpoint 1, accumulate \(value=(value@entry=)?2\)' "$work/gdb.log"
expect '^\$2 = 2$' "$work/gdb.log"
expect '\[fw\] total=30' "$work/vp.log"
[ "$status" -eq 0 ] || { echo "FAIL: gleanmer-vp under gdb exited $status"; fail=1; }
cycles() { sed -n 's/.*instructions \([0-9]*\), cycles \([0-9]*\) .*/\1 \2/p' "$1"; }
plain=$(cycles "$work/plain.log")
debugged=$(cycles "$work/vp.log")
echo "without gdb: instructions/cycles $plain; with gdb: $debugged"
[ -n "$plain" ] && [ "$plain" = "$debugged" ] || { echo "FAIL: the cycles differ under gdb"; fail=1; }
exit $fail
