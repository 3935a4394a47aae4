#!/usr/bin/env bash
# tests/slurm/bench_sweep_slurm.sh [BUILD_DIR] [FRAMES] [ROUNDS]: wall time of a 16-point sweep
# (accel.cache.size_kb=0,22,44,88 x accel.regression.batch=1,4,8,16, room, FRAMES frames per point,
# default 20) with --backend local --jobs <CPUs> and with --backend slurm on the scripts/slurm-local
# cluster (as many tasks at once as the node has CPUs), alternating ROUNDS times (default 2);
# prints each time and the ratio slurm/local (target: <= 1.3). A benchmark, not a test: it asserts
# nothing about time. Needs root; starts and stops a cluster when none is running.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
build=${1:-build/ci}
frames=${2:-20}
rounds=${3:-2}
case $build in /*) ;; *) build=$root/$build ;; esac
vp=$build/bin/gleanmer-vp
[ -x "$vp" ] || { echo "bench_sweep_slurm: $vp is missing" >&2; exit 1; }
work=$(mktemp -d /tmp/gleanmer-sweep-slurm-bench.XXXXXX)
started=0
cleanup() {
  if [ $started = 1 ]; then "$root/scripts/slurm-local" stop || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
if ! "$root/scripts/slurm-local" status >/dev/null 2>&1; then
  started=1
  "$root/scripts/slurm-local" start
fi
eval "$("$root/scripts/slurm-local" env)"
cpus=$(timeout 10 sinfo -h -o '%c')
args=(sweep --scenario room --set accel.cache.size_kb=0,22,44,88 --set accel.regression.batch=1,4,8,16
  --runner "$vp run --scenario {scenario} --frames $frames --out {out}" --quiet)

now() { date +%s.%N; }
run() { # name out args...: wall seconds of one sweep (exit 0, or 1 when points had no report)
  local out=$1 t0 t1 rc=0
  shift
  t0=$(now)
  timeout 1800 "$vp" "${args[@]}" --out "$out" "$@" >"$out.log" 2>&1 || rc=$?
  t1=$(now)
  if [ $rc != 0 ] && [ $rc != 1 ]; then cat "$out.log" >&2; echo "bench_sweep_slurm: exit code $rc" >&2; exit 1; fi
  ok=$(grep -c '"ok": true' "$out/sweep.json" || true)
  echo "$t1 - $t0" | bc -l | xargs printf '%.2f'
  printf ' %s\n' "$ok"
}

echo "16 points x $frames room frames; node with $cpus CPUs; local --jobs $cpus"
tl=0 ts=0
for r in $(seq 1 "$rounds"); do
  read -r l lok < <(run "$work/local$r" --jobs "$cpus")
  read -r s sok < <(run "$work/slurm$r" --backend slurm)
  [ -n "${l:-}" ] && [ -n "${s:-}" ] || { echo "bench_sweep_slurm: a sweep failed" >&2; exit 1; }
  echo "round $r: local $l s ($lok of 16 points with a report), slurm $s s ($sok of 16), ratio $(echo "$s / $l" | bc -l | xargs printf '%.3f')"
  tl=$(echo "$tl + $l" | bc -l)
  ts=$(echo "$ts + $s" | bc -l)
done
echo "total: local $tl s, slurm $ts s, ratio slurm/local $(echo "$ts / $tl" | bc -l | xargs printf '%.3f')"
