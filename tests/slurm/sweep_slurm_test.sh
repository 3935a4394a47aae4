#!/usr/bin/env bash
# tests/slurm/sweep_slurm_test.sh [BUILD_DIR]: the Slurm backend of `gleanmer-vp sweep` on the
# one-node cluster of scripts/slurm-local (docs/sweeps.md "Testing the Slurm backend").
#
#   1. a 4-point sweep (2 x 2 settings) with --backend local and with --backend slurm: both end
#      with exit 0 and their comparison.md/.json/.svg are byte-identical;
#   2. the same sweep through Slurm again, one array element scancel'ed while it runs: the sweep
#      ends with exit 2, names that point as still to run and marks its comparison PARTIAL;
#      `--resume` submits only that point and the comparison is then byte-identical to the local one.
#
# BUILD_DIR (default build/ci) holds bin/gleanmer-vp and bin/power_fake_runner. The points run
# `gleanmer-vp run --scenario room --frames 2` when that run writes a report.json (probed first),
# else power_fake_runner through `gleanmer-vp sweep --runner` (a report from its --set values);
# GLEANMER_SLURM_TEST_RUNNER=real|fake forces one. Needs root (the cluster runs as root). Uses a
# running scripts/slurm-local cluster, else starts one and stops it on exit. Every wait is bounded.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
build=${1:-build/ci}
case $build in /*) ;; *) build=$root/$build ;; esac
vp=$build/bin/gleanmer-vp
fake=$build/bin/power_fake_runner
t_start=$(date +%s)

log() { printf '[sweep_slurm_test %s] %s\n' "$(date +%T)" "$*"; }
fail() {
  log "FAIL: $*"
  exit 1
}

[ -x "$vp" ] || fail "$vp is missing (build it: ninja -C $build gleanmer-vp power_fake_runner)"
[ -x "$fake" ] || fail "$fake is missing (build it: ninja -C $build power_fake_runner)"

work=$(mktemp -d /tmp/gleanmer-sweep-slurm-test.XXXXXX)
chmod 0755 "$work" # the tasks run as root, but keep it readable like a shared folder
started_cluster=0
cleanup() {
  local rc=$?
  if [ $started_cluster = 1 ]; then "$root/scripts/slurm-local" stop || true; fi
  if [ $rc = 0 ]; then rm -rf "$work"; else log "kept $work for inspection"; fi
  exit $rc
}
trap cleanup EXIT

if "$root/scripts/slurm-local" status >/dev/null 2>&1; then
  log "using the running scripts/slurm-local cluster"
else
  log "starting a scripts/slurm-local cluster (stopped again on exit)"
  started_cluster=1
  "$root/scripts/slurm-local" start
fi
eval "$("$root/scripts/slurm-local" env)"

# --- which runner --------------------------------------------------------------------------
mode=${GLEANMER_SLURM_TEST_RUNNER:-}
if [ -z "$mode" ]; then
  mode=fake
  if timeout 120 "$vp" run --scenario room --frames 2 --out "$work/probe" >"$work/probe.log" 2>&1 &&
    [ -s "$work/probe/report.json" ]; then
    mode=real
  fi
fi
case $mode in
  real) runner="$vp run --scenario {scenario} --frames 2 --out {out}" ;;
  fake) runner="$fake --out {out} --scenario {scenario} --sleep 2" ;;
  *) fail "GLEANMER_SLURM_TEST_RUNNER=$mode: real or fake" ;;
esac
log "points run: $runner"

# The same 4 points for every sweep. wall_seconds is not compared (host time differs per run).
sweep_args=(sweep --scenario room --set accel.cache.size_kb=0,44 --set accel.regression.batch=1,16
  --runner "$runner" --poll 0.2 --wait-timeout 150)
names=(accel.cache.size_kb-0__accel.regression.batch-1 accel.cache.size_kb-0__accel.regression.batch-16
  accel.cache.size_kb-44__accel.regression.batch-1 accel.cache.size_kb-44__accel.regression.batch-16)

same_comparison() { # dir_a dir_b
  local f
  for f in comparison.md comparison.json comparison.svg; do
    cmp "$1/$f" "$2/$f" || fail "$1/$f and $2/$f differ"
  done
}

# --- 1. local and slurm, byte-identical comparisons ------------------------------------------
t=$(date +%s)
rc=0
timeout 200 "$vp" "${sweep_args[@]}" --jobs 2 --out "$work/local" >"$work/local.log" 2>&1 || rc=$?
[ $rc = 0 ] || { cat "$work/local.log"; fail "local sweep exit code $rc"; }
log "local sweep: 4 points ok in $(($(date +%s) - t)) s"

t=$(date +%s)
rc=0
timeout 200 "$vp" "${sweep_args[@]}" --backend slurm --out "$work/slurm" >"$work/slurm.log" 2>&1 ||
  rc=$?
[ $rc = 0 ] || { cat "$work/slurm.log"; fail "slurm sweep exit code $rc"; }
grep -q '^slurm: submitted job [0-9]* (4 tasks, --array=0-3)' "$work/slurm.log" ||
  { cat "$work/slurm.log"; fail "no 4-task job array submitted"; }
for n in "${names[@]}"; do
  [ "$(cat "$work/slurm/$n/exit_code")" = 0 ] || fail "$n: exit_code is not 0"
  [ -s "$work/slurm/$n/report.json" ] || fail "$n: no report.json"
done
[ "$(wc -l <"$work/slurm/slurm/plan.tsv")" = 4 ] || fail "plan.tsv does not have 4 lines"
same_comparison "$work/local" "$work/slurm"
log "slurm sweep: job $(cat "$work/slurm/slurm/job_id"), 4 points ok in $(($(date +%s) - t)) s; comparison byte-identical to local"

# --- 2. one array element cancelled while it runs, then --resume -----------------------------
t=$(date +%s)
# Real points may take under a second: one task at a time then, so element 3 is still pending
# while the first ones run, whatever the number of CPUs (--array-max does not change the argv).
cancel_args=()
[ $mode = fake ] || cancel_args=(--array-max 1)
timeout 200 "$vp" "${sweep_args[@]}" --backend slurm "${cancel_args[@]}" --out "$work/cancel" \
  >"$work/cancel.log" 2>&1 &
sweep_pid=$!
jid=
for _ in $(seq 1 300); do # <= 60 s for the submission
  jid=$(cat "$work/cancel/slurm/job_id" 2>/dev/null || true)
  [ -n "$jid" ] && break
  sleep 0.2
done
[ -n "$jid" ] || fail "the cancel sweep did not submit a job within 60 s"
# The fake points take 2 s: element 3 is cancelled while it runs. Real points may be quicker:
# element 3 is cancelled as soon as anything runs (it is still pending then).
want=3
[ $mode = fake ] || want='[0-9]*'
state=
for _ in $(seq 1 300); do # <= 60 s
  state=$(timeout 10 squeue -h -r -j "$jid" -t R -o '%K' 2>/dev/null | grep -x "$want" || true)
  [ -n "$state" ] && break
  sleep 0.2
done
[ -n "$state" ] || fail "job $jid: no running task within 60 s"
timeout 10 scancel "${jid}_3" || fail "scancel ${jid}_3 failed"
log "cancelled array element ${jid}_3"
rc=0
wait $sweep_pid || rc=$?
[ $rc = 2 ] || { cat "$work/cancel.log"; fail "the sweep with a cancelled task: exit code $rc, not 2"; }
grep -q "^  3 ${names[3]}\$" "$work/cancel.log" ||
  { cat "$work/cancel.log"; fail "point 3 is not listed as still to run"; }
# A running task cancelled shows as CANCELLED; an element cancelled while pending leaves no record.
if [ $mode = fake ]; then said='not run: Slurm task .*_3 CANCELLED'; else
  said='not run: Slurm task .*_3 \(CANCELLED\|is no longer in the queue\)'; fi
grep -q "$said" "$work/cancel.log" ||
  { cat "$work/cancel.log"; fail "point 3 is not reported as a cancelled Slurm task"; }
grep -q '(PARTIAL)' "$work/cancel/comparison.md" || fail "the partial comparison is not marked PARTIAL"
grep -q '"complete": false' "$work/cancel/sweep.json" || fail "sweep.json does not say complete: false"
log "the cancelled point was reported and the comparison marked PARTIAL ($(($(date +%s) - t)) s)"

t=$(date +%s)
rc=0
timeout 200 "$vp" "${sweep_args[@]}" --backend slurm --out "$work/cancel" --resume \
  >"$work/resume.log" 2>&1 || rc=$?
[ $rc = 0 ] || { cat "$work/resume.log"; fail "--resume: exit code $rc"; }
grep -q '^resume: 3 of 4 points complete, 1 to run' "$work/resume.log" ||
  { cat "$work/resume.log"; fail "--resume did not find exactly 3 complete points"; }
grep -q '^slurm: submitted job [0-9]* (1 tasks, --array=3)' "$work/resume.log" ||
  { cat "$work/resume.log"; fail "--resume did not submit only element 3"; }
same_comparison "$work/local" "$work/cancel"
log "--resume ran only point 3; comparison byte-identical to local ($(($(date +%s) - t)) s)"

log "PASS ($mode runner, $(($(date +%s) - t_start)) s)"
