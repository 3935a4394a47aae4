# Sourced by the gdb tests (gleanmer-vp, the CPU test bench) after `vp`, `elf` and `gdb` are set:
# a work folder removed on exit (and the VP killed if still running), the VP started under
# --gdb 0, gdb run on $work/commands, and the checks every test makes.
work=$(mktemp -d)
fail=0
vp_pid=
cleanup() {
  if [ -n "${vp_pid:-}" ]; then kill "$vp_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# wait_gdb_port LOG prints the port a run started with --gdb 0 printed to LOG ("gdb: listening
# on port N"), waiting up to 10 s; prints nothing if it never did.
wait_gdb_port() {
  local port=
  for _ in $(seq 200); do
    port=$(sed -n 's/^gdb: listening on port \([0-9][0-9]*\)$/\1/p' "$1")
    [ -n "$port" ] && break
    sleep 0.05
  done
  echo "$port"
}

# start_vp_under_gdb ARGS...: gleanmer-vp ARGS --gdb 0 in the background, its output in
# $work/vp.log; sets vp_pid and port (exits if no port was printed).
start_vp_under_gdb() {
  "$vp" "$@" --gdb 0 > "$work/vp.log" 2>&1 &
  vp_pid=$!
  port=$(wait_gdb_port "$work/vp.log")
  if [ -z "$port" ]; then
    echo "FAIL: gleanmer-vp did not print its gdb port"; cat "$work/vp.log"; exit 1
  fi
}

# run_gdb SECONDS: gdb-multiarch in batch mode on $work/commands (output in $work/gdb.log,
# printed), then waits for the VP: status = its exit code.
run_gdb() {
  timeout "$1" "$gdb" -batch -nx -x "$work/commands" "$elf" > "$work/gdb.log" 2>&1 || true
  status=0
  wait "$vp_pid" || status=$?
  vp_pid=
  cat "$work/gdb.log"
}

expect() { grep -qE -- "$1" "$2" || { echo "FAIL: $2 lacks: $1"; fail=1; }; }

# same_cycles: the VP under gdb exited 0 with the instructions and cycles of $work/plain.log.
same_cycles() {
  [ "$status" -eq 0 ] || { echo "FAIL: gleanmer-vp under gdb exited $status"; fail=1; }
  local plain debugged
  plain=$(sed -n 's/.*instructions \([0-9]*\), cycles \([0-9]*\) .*/\1 \2/p' "$work/plain.log")
  debugged=$(sed -n 's/.*instructions \([0-9]*\), cycles \([0-9]*\) .*/\1 \2/p' "$work/vp.log")
  echo "without gdb: instructions/cycles $plain; with gdb: $debugged"
  [ -n "$plain" ] && [ "$plain" = "$debugged" ] || { echo "FAIL: the cycles differ under gdb"; fail=1; }
}
