#!/usr/bin/env bash
# GDB session against the CPU test bench: gdb-multiarch in batch mode sets a breakpoint,
# continues to it, reads the argument and a global, steps, finishes (return value), reads a CSR,
# and lets the program run to its exit. Usage: gdb_session_test.sh TESTBENCH ELF GDB
set -euo pipefail
tb=$1
elf=$2
gdb=$3
source "$(dirname "$0")/gdb_test_lib.sh"

"$tb" --elf "$elf" --gdb 0 --max-seconds 60 > "$work/tb.log" 2>&1 &
vp_pid=$!
port=$(wait_gdb_port "$work/tb.log")
if [ -z "$port" ]; then
  echo "FAIL: the test bench did not open a gdb port"; cat "$work/tb.log"; exit 1
fi

cat > "$work/commands" <<GDB
set pagination off
set confirm off
target remote 127.0.0.1:$port
break accumulate
continue
print value
print counter
step
step
print doubled
finish
print counter
print/x \$mstatus
print/x \$misa
delete
continue
GDB
timeout 60 "$gdb" -batch -nx -x "$work/commands" "$elf" > "$work/gdb.log" 2>&1 || true
status=0
wait "$vp_pid" || status=$?
vp_pid=

fail=0
expect() {
  if ! grep -qE "$1" "$work/gdb.log"; then
    echo "FAIL: gdb output lacks: $1"; fail=1
  fi
}
expect '^Breakpoint 1, accumulate \(value=(value@entry=)?1\)'
expect '^\$1 = 1$'
expect '^\$2 = 0$'
expect '^11[[:space:]]+counter \+= doubled;'
expect '^\$3 = 2$'
expect 'in main \(\) at .*gdb_target.c'
expect '^Value returned is \$4 = 2$'
expect '^\$5 = 2$'
expect '^\$6 = 0x1800$'
expect '^\$7 = 0x40001104$'
expect 'exited normally'
if ! grep -q '^\[fw\] total=30$' "$work/tb.log"; then
  echo "FAIL: the program did not print total=30"; fail=1
fi
if [ "$status" -ne 0 ]; then
  echo "FAIL: the test bench exited with $status"; fail=1
fi
if [ "$fail" -ne 0 ]; then
  echo "--- gdb"; cat "$work/gdb.log"; echo "--- test bench"; cat "$work/tb.log"; exit 1
fi
echo "gdb session passed"
