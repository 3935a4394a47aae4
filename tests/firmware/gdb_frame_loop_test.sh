#!/usr/bin/env bash
# Debugging the frame loop does not change simulated time: two room frames and a query phase,
# once without gdb, once under gdb-multiarch with a breakpoint in the frame loop's event handler,
# single steps, `next`, a hardware watchpoint on the count of frames done and continue. The
# console output and the final instructions and cycles must be those of the run without gdb.
# Usage: gdb_frame_loop_test.sh GLEANMER_VP FRAME_LOOP_ELF GDB
set -euo pipefail
vp=$1 elf=$2 gdb=$3
source "$(dirname "$0")/gdb_wait_port.sh"
work=$(mktemp -d)
cleanup() {
  if [ -n "${vp_pid:-}" ]; then kill "$vp_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
args=(run --scenario room --frames 2 --set query.coordinates=32 --elf "$elf")
"$vp" "${args[@]}" > "$work/plain.log" 2>&1
"$vp" "${args[@]}" --gdb 0 --max-seconds 120 > "$work/vp.log" 2>&1 &
vp_pid=$!
port=$(wait_gdb_port "$work/vp.log")
if [ -z "$port" ]; then
  echo "FAIL: gleanmer-vp did not print its gdb port"; cat "$work/vp.log"; exit 1
fi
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
timeout 100 "$gdb" -batch -nx -x "$work/commands" "$elf" > "$work/gdb.log" 2>&1 || true
status=0
wait "$vp_pid" || status=$?
vp_pid=
cat "$work/gdb.log"
fail=0
expect() { grep -qE -- "$1" "$2" || { echo "FAIL: $2 lacks: $1"; fail=1; }; }
expect '^Breakpoint 1, on_accel_event' "$work/gdb.log"
expect "^Hardware watchpoint 2: loop.done" "$work/gdb.log"
expect '^New value = 1$' "$work/gdb.log"
[ "$status" -eq 0 ] || { echo "FAIL: gleanmer-vp under gdb exited $status"; fail=1; }
cycles() { sed -n 's/.*instructions \([0-9]*\), cycles \([0-9]*\) .*/\1 \2/p' "$1"; }
plain=$(cycles "$work/plain.log")
debugged=$(cycles "$work/vp.log")
echo "without gdb: instructions/cycles $plain; with gdb: $debugged"
[ -n "$plain" ] && [ "$plain" = "$debugged" ] || { echo "FAIL: the cycles differ under gdb"; fail=1; }
diff <(grep '^\[fw\]' "$work/plain.log") <(grep '^\[fw\]' "$work/vp.log") ||
  { echo "FAIL: the console output differs under gdb"; fail=1; }
exit $fail
