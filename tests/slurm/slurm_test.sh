#!/usr/bin/env bash
# `asaa slurm` against a real one-node Slurm cluster on 127.0.0.1 (2 CPUs,
# tests/slurm/local_cluster.sh):
#   1. tests/data/slurm/tiny.yaml (9 short runs) submitted with --tasks 3
#      merges to a summary.csv byte-identical to a local `asaa sweep` of it
#      with --jobs 2;
#   2. a second submission with one array task cancelled (scancel) while it
#      runs merges to a summary naming the runs without a result ("missing"),
#      `slurm status` counts them, and the same command again resubmits only
#      that task and ends with the same summary.csv as in 1.
# Every daemon it started is stopped by its PID and every file removed, on
# failure too; as root it runs in a network namespace of its own (loopback only).
#   slurm_test.sh ASAA_BINARY
set -euo pipefail
# a network namespace of its own, with the loopback interface alone, when the
# test may make one (root): nothing it starts can be reached from outside;
# else the daemons still talk only over 127.0.0.1, but listen on every interface
if [[ -z "${ASAA_SLURM_TEST_NETNS:-}" ]] && unshare --net true 2>/dev/null; then
  exec env ASAA_SLURM_TEST_NETNS=1 unshare --net bash "$0" "$@"
fi
if [[ -n "${ASAA_SLURM_TEST_NETNS:-}" ]]; then
  # lo up, and a second loopback address: getaddrinfo's AI_ADDRCONFIG, with
  # which slurmctld looks up its listening address, counts no 127.0.0.1
  ip link set lo up
  ip addr add 127.0.0.2/32 dev lo
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$(realpath "$1")
experiment=tests/data/slurm/tiny.yaml
# shellcheck source=tests/slurm/local_cluster.sh
source "$here/local_cluster.sh"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/asaa-slurm-test.XXXXXX")
cleanup() {
  local rc=$?
  if [[ $rc -ne 0 ]]; then
    # what a reader needs to see why: the jobs' logs and the daemons' tails
    for f in "$tmp"/*/slurm/logs/*.out; do [[ -f "$f" ]] && { echo "--- $f"; tail -n 15 "$f"; }; done
    tail -n 15 "$tmp/cluster/log/slurmctld.log" "$tmp/cluster/log/slurmd.log" 2>/dev/null || true
  fi
  cluster_stop "$tmp/cluster"
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() {
  echo "slurm_test: FAILED: $*" >&2
  exit 1
}

# waits until none of the jobs $@ is queued or running (15 min at most)
wait_jobs() {
  local i id left
  for ((i = 0; i < 450; ++i)); do
    left=0
    for id in $(squeue --noheader --format=%F); do
      for want in "$@"; do [[ "$id" == "$want" ]] && left=1; done
    done
    ((left == 0)) && return 0
    sleep 2
  done
  squeue >&2 || true
  fail "jobs $* still queued after 15 minutes"
}

# the job ids `asaa slurm` printed (array, then merge)
job_ids() { sed -n 's/^\(array\|merge\) job \([0-9]*\).*/\2/p' "$1" | tr '\n' ' '; }

cluster_start "$tmp/cluster"
cd "$root"

"$bin" sweep "$experiment" --jobs 2 --out "$tmp/local" >"$tmp/local.log" 2>&1 ||
  fail "the local sweep failed ($(tail -n 5 "$tmp/local.log"))"
reference="$tmp/local/summary.csv"
[[ -s "$reference" ]] || fail "no reference summary $reference"

# 1. one clean submission: 9 runs in 3 shards, 1 CPU each (2 runs at a time, as --jobs 2)
"$bin" slurm "$experiment" --out "$tmp/a" --tasks 3 --cpus-per-task 1 >"$tmp/a.log" 2>&1 ||
  fail "slurm submission failed: $(cat "$tmp/a.log")"
grep -q '^watch:   squeue -j ' "$tmp/a.log" || fail "no squeue command printed: $(cat "$tmp/a.log")"
grep -q 'sacct -j ' "$tmp/a.log" || fail "no sacct command printed"
read -r -a ids <<<"$(job_ids "$tmp/a.log")"
((${#ids[@]} == 2)) || fail "expected an array and a merge job id: $(cat "$tmp/a.log")"
grep -q -- '--array=1-3' "$tmp/a/slurm/array.sbatch" || fail "array.sbatch is not an array of 3"
wait_jobs "${ids[@]}"
cmp "$tmp/a/summary.csv" "$reference" || fail "the merged summary.csv differs from the local sweep's"
[[ -s "$tmp/a/summary.md" ]] || fail "no report (summary.md)"
"$bin" slurm status "$tmp/a" >"$tmp/a.status" 2>&1 || fail "slurm status failed"
grep -qE '^ +all +9 +9 +0 +0$' "$tmp/a.status" || fail "status after a clean sweep: $(cat "$tmp/a.status")"

# 2. a second submission; task 1 cancelled once it has finished a run
"$bin" slurm "$experiment" --out "$tmp/b" --tasks 3 --cpus-per-task 1 >"$tmp/b.log" 2>&1 ||
  fail "slurm submission failed: $(cat "$tmp/b.log")"
read -r -a ids <<<"$(job_ids "$tmp/b.log")"
for ((i = 0; i < 6000; ++i)); do
  n=$(find "$tmp/b/shards/1/runs" -mindepth 2 -maxdepth 2 -name metrics.json -not -path '*.tmp.*' 2>/dev/null | wc -l || true)
  ((n >= 1)) && break
  sleep 0.1
done
((n >= 1)) || fail "task 1 finished no run in 10 minutes"
scancel "${ids[0]}_1"
wait_jobs "${ids[@]}"
grep -q ',missing,' "$tmp/b/summary.csv" || fail "the summary does not name the runs without a result"
"$bin" slurm status "$tmp/b" >"$tmp/b.status" 2>&1 || fail "slurm status failed"
grep -qE '^ +1 +3 +[1-2] +0 +[1-2]$' "$tmp/b.status" || fail "status after the cancel: $(cat "$tmp/b.status")"
for k in 2 3; do
  grep -qE "^ +$k +3 +3 +0 +0\$" "$tmp/b.status" || fail "status of shard $k: $(cat "$tmp/b.status")"
done

# the same command again: only task 1, which keeps the run it finished
"$bin" slurm "$experiment" --out "$tmp/b" --tasks 3 --cpus-per-task 1 >"$tmp/b2.log" 2>&1 ||
  fail "resubmission failed: $(cat "$tmp/b2.log")"
grep -q '^array job [0-9]* (tasks 1)$' "$tmp/b2.log" || fail "the resubmission is not task 1 alone: $(cat "$tmp/b2.log")"
read -r -a ids <<<"$(job_ids "$tmp/b2.log")"
wait_jobs "${ids[@]}"
cmp "$tmp/b/summary.csv" "$reference" || fail "the summary after the resubmission differs from the local sweep's"
log=$(ls "$tmp/b/slurm/logs/array-${ids[0]}_1.out")
grep -q 'already finished' "$log" || fail "the resubmitted task ran its finished runs again: $(cat "$log")"
