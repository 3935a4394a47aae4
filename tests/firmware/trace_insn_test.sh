#!/usr/bin/env bash
# gleanmer-vp --trace-insn: one line per executed instruction (all of them without a window, only
# those starting in [START, END) with --trace-insn-window), with function and source line and the
# registers changed; the simulated cycles equal the run without trace.
# Usage: trace_insn_test.sh GLEANMER_VP ELF
set -euo pipefail
vp=$1 elf=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
cycles() { sed -n 's/.*instructions \([0-9]*\), cycles \([0-9]*\) .*/\1 \2/p' "$1"; }
"$vp" run --elf "$elf" > "$work/plain.log" 2>&1
"$vp" run --elf "$elf" --trace-insn "$work/all.txt" > "$work/all.log" 2>&1
"$vp" run --elf "$elf" --trace-insn "$work/win.txt" --trace-insn-window 1000:1100 \
  > "$work/win.log" 2>&1
plain=$(cycles "$work/plain.log")
instructions=${plain% *}
for run in all win; do
  [ "$(cycles "$work/$run.log")" = "$plain" ] || { echo "FAIL: $run: cycles differ with the trace"; fail=1; }
done
# Every retired instruction once, plus the header line.
lines=$(grep -vc '^#' "$work/all.txt")
[ "$lines" -eq "$instructions" ] || { echo "FAIL: $lines trace lines for $instructions instructions"; fail=1; }
grep -qE '^0 00000000 _start at .*start\.S:[0-9]+ [0-9a-f]{8} -> 00000004 x3=0x' "$work/all.txt" ||
  { echo "FAIL: the first line is not _start's auipc gp"; fail=1; }
grep -qE '^[0-9]+ 00000048 accumulate at .*gdb_target\.c:10 [0-9a-f]{4} -> 0000004a x10=0x2$' \
  "$work/all.txt" || { echo "FAIL: no line for accumulate's first instruction"; fail=1; }
# The window: only start cycles in [1000, 1100), and not empty.
awk '!/^#/ { if ($1 < 1000 || $1 >= 1100) bad = 1; n++ } END { exit (bad || n == 0) }' \
  "$work/win.txt" || { echo "FAIL: window lines outside [1000, 1100) or none"; fail=1; }
if "$vp" run --elf "$elf" --trace-insn "$work/bad.txt" --trace-insn-window 5:1 > /dev/null 2>&1; then
  echo "FAIL: an empty window was accepted"; fail=1
fi
head -4 "$work/all.txt"
exit $fail
