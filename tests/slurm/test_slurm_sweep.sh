#!/usr/bin/env bash
# A sweep sharded over a private single-node Slurm (scripts/slurm-sweep: an array job of shards and a
# dependent merge job) gives byte for byte the results.csv of the same sweep run locally; and a shard
# that fails makes `slurm-sweep --wait` report it and return non-zero instead of waiting for ever.
#   test_slurm_sweep.sh SMC_SIM SOURCE_DIR      (exit 77: skipped, no root or no Slurm)
set -uo pipefail
smc_sim=$1 src=$2
spec=$src/tests/slurm/small-sweep.json
source "$src/tests/slurm/local_cluster.sh"

work=$(mktemp -d /tmp/smc-slurm-test.XXXXXX)
cleanup() { smc_cluster_stop; rm -rf "$work"; }
trap cleanup EXIT
chmod 755 "$work"

smc_cluster_start "$work/cluster"
rc=$?
[ $rc -eq 0 ] || exit $rc

fail() { echo "FAIL: $*"; exit 1; }

"$smc_sim" sweep "$spec" --out "$work/local" --jobs 2 >/dev/null 2>"$work/local.err" ||
  fail "the local sweep failed: $(cat "$work/local.err")"
rows=$(($(wc -l <"$work/local/results.csv") - 1))
[ "$rows" -ge 6 ] || fail "the local sweep wrote $rows rows"

timeout 300 "$src/scripts/slurm-sweep" "$spec" --shards 3 --out "$work/slurm" --smc-sim "$smc_sim" --wait ||
  fail "slurm-sweep failed; logs: $(cat "$work"/slurm/logs/* 2>/dev/null)"
for i in 0 1 2; do
  [ -s "$work/slurm/shards/$i/results.csv" ] || fail "shard $i wrote no results"
done
cmp "$work/local/results.csv" "$work/slurm/results.csv" || fail "merged results differ from the local run"
echo "ok: $rows points in 3 Slurm shards merged into the local run's bytes"

# A shard that fails: the wrapper makes array task 1 exit non-zero; the merge job must be cancelled
# (--kill-on-invalid-dep) and slurm-sweep --wait must say so and fail, within the timeout.
cat >"$work/failing-smc-sim" <<WRAP
#!/bin/sh
[ "\${SLURM_ARRAY_TASK_ID:-}" = 1 ] && { echo "planted failure in shard 1" >&2; exit 3; }
exec "$smc_sim" "\$@"
WRAP
chmod +x "$work/failing-smc-sim"
timeout 300 "$src/scripts/slurm-sweep" "$spec" --shards 3 --out "$work/broken" \
  --smc-sim "$work/failing-smc-sim" --wait 2>"$work/broken.err"
rc=$?
[ $rc -ne 0 ] || fail "slurm-sweep succeeded although shard 1 failed"
[ $rc -ne 124 ] || fail "slurm-sweep --wait hung after a failed shard"
grep -q "did not complete" "$work/broken.err" || fail "no message for the failed shard: $(cat "$work/broken.err")"
[ ! -f "$work/broken/results.csv" ] || fail "a results.csv was merged from incomplete shards"
echo "ok: a failed shard is reported and nothing is merged"
