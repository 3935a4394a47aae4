#!/usr/bin/env bash
# Hardware watchpoints (Z2/Z3/Z4) of gleanmer-vp's gdb stub: gdb-multiarch uses them by default
# for `watch`, `rwatch` and `awatch`; each stops after the access with the value gdb expects, and
# the final cycle count equals the run without gdb. Usage: gdb_hw_watch_test.sh GLEANMER_VP ELF GDB
set -euo pipefail
source "$(dirname "$0")/gdb_wait_port.sh"
vp=$1 elf=$2 gdb=$3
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
timeout 60 "$gdb" -batch -nx -x "$work/commands" "$elf" > "$work/gdb.log" 2>&1 || true
status=0
wait "$vp_pid" || status=$?
vp_pid=
grep -v '^\[remote\]' "$work/gdb.log"
fail=0
expect() { grep -qE -- "$1" "$2" || { echo "FAIL: $2 lacks: $1"; fail=1; }; }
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
[ "$status" -eq 0 ] || { echo "FAIL: gleanmer-vp under gdb exited $status"; fail=1; }
cycles() { sed -n 's/.*instructions \([0-9]*\), cycles \([0-9]*\) .*/\1 \2/p' "$1"; }
plain=$(cycles "$work/plain.log")
debugged=$(cycles "$work/vp.log")
echo "without gdb: instructions/cycles $plain; with gdb: $debugged"
[ -n "$plain" ] && [ "$plain" = "$debugged" ] || { echo "FAIL: the cycles differ under gdb"; fail=1; }
exit $fail
