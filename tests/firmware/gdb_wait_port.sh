# Sourced by the gdb tests: wait_gdb_port LOG prints the port a run started with --gdb 0 printed
# to LOG ("gdb: listening on port N"), waiting up to 10 s; prints nothing if it never did.
wait_gdb_port() {
  local port=
  for _ in $(seq 200); do
    port=$(sed -n 's/^gdb: listening on port \([0-9][0-9]*\)$/\1/p' "$1")
    [ -n "$port" ] && break
    sleep 0.05
  done
  echo "$port"
}
