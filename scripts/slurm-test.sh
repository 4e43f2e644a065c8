#!/usr/bin/env bash
# A campaign on a real Slurm, as docs/campaigns.md documents it: installs Debian's slurm-wlm and munge if missing, starts munged
# and a one-node cluster (slurmctld + slurmd on this machine, configuration
# and state in target/slurm-test/), writes the job-array script and the
# submission commands exactly as the documentation's `bash slurm-array` and
# `bash slurm-submit` blocks give them, sets DP_MASTER, CAMPAIGN and OUT,
# submits, waits for the array and the collect job, and checks that the
# collected table equals a local `campaign run` byte for byte. Needs root
# (as CI has).
#
# What it changes on the machine, and what it undoes: it installs the
# Debian packages slurm-wlm and munge if they are missing (left installed);
# it creates /etc/munge/munge.key if there is none (removed at the end when
# it created it) and the folders /run/munge, /var/log/munge and
# /var/lib/munge (left, owned by munge); it starts munged if munge is not
# working (stopped at the end when it started it), and slurmctld and slurmd
# with their configuration and state in target/slurm-test/ (stopped at the
# end).
#
#   scripts/slurm-test.sh            (after `cargo xtask package` and a
#                                     release build of dp-master)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
master=$root/target/release/dp-master
campaign=$root/scenarios/campaign-headings.toml
[[ -x $master ]] || { echo "slurm-test: $master missing: cargo build --release -p dp-master" >&2; exit 1; }
if [[ $(id -u) -ne 0 ]]; then
  echo "slurm-test: needs root (munged as user munge, slurmd as root); skipped" >&2
  exit 1
fi

need=()
command -v slurmctld >/dev/null 2>&1 || need+=(slurm-wlm)
command -v munged >/dev/null 2>&1 || need+=(munge)
if ((${#need[@]})); then
  echo "== installing Debian packages: ${need[*]}"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi

# munge: the key owned by munge, mode 400; /run/munge owned by munge.
key=/etc/munge/munge.key
made_key=
started_munged=
undo_munge() {
  if [[ -n $started_munged ]]; then
    pkill -x munged 2>/dev/null || true
  fi
  if [[ -n $made_key ]]; then
    rm -f "$key"
  fi
}
trap undo_munge EXIT
if [[ ! -f $key ]]; then
  made_key=1
  if command -v mungekey >/dev/null 2>&1; then mungekey --create --keyfile "$key"; else
    dd if=/dev/urandom bs=1 count=1024 of="$key" 2>/dev/null; fi
fi
chown munge:munge "$key" && chmod 400 "$key"
mkdir -p /run/munge /var/log/munge /var/lib/munge && chown munge:munge /run/munge /var/log/munge /var/lib/munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  su -s /bin/sh munge -c munged
  started_munged=1
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge | grep -q Success || { echo "slurm-test: munge does not work" >&2; exit 1; }

dir=$root/target/slurm-test
rm -rf "$dir"
mkdir -p "$dir"/{state,spool,log,work}
host=$(hostname -s)
cpus=$(nproc)
mem=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)
conf=$dir/slurm.conf
cat > "$conf" <<EOF
ClusterName=dp-sim-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$conf

stop() {
  for p in "$dir/slurmd.pid" "$dir/slurmctld.pid"; do
    [[ -f $p ]] && kill "$(cat "$p")" 2>/dev/null || true
  done
  undo_munge
}
trap stop EXIT
slurmctld -f "$conf"
slurmd -f "$conf"
for i in $(seq 120); do
  state=$(sinfo -h -o %t 2>/dev/null || true)
  [[ $state == idle ]] && break
  [[ $i == 120 ]] && { echo "slurm-test: the node is '$state', not idle, after 60 s" >&2; tail -20 "$dir"/log/*.log >&2; exit 1; }
  sleep 0.5
done
echo "== one-node Slurm up: $(sinfo -h -o '%P %D %t %c')"

# The documented blocks, as they stand in docs/campaigns.md.
block() {
  awk -v tag="$1" '
    $0 == "```bash " tag { on = 1; next }
    on && /^```/ { exit }
    on { print }' docs/campaigns.md
}
work=$dir/work
block slurm-array > "$work/campaign-array.sh"
block slurm-submit > "$work/submit.sh"
[[ -s $work/campaign-array.sh && -s $work/submit.sh ]] || { echo "slurm-test: the documented blocks were not found in docs/campaigns.md" >&2; exit 1; }

export DP_MASTER=$master CAMPAIGN=$campaign OUT=$work/out
plan=$("$DP_MASTER" campaign plan "$CAMPAIGN" --out "$OUT")
echo "$plan"
cases=$(grep -o '^[0-9]* cases' <<<"$plan" | cut -d' ' -f1)
grep -q "^#SBATCH --array=0-$((cases - 1)) " "$work/campaign-array.sh" \
  || { echo "slurm-test: the documented array does not match the plan's $cases cases" >&2; exit 1; }

cd "$work"
ids=$(bash submit.sh)
echo "== submitted: jobs $(tr '\n' ' ' <<<"$ids")"
for i in $(seq 600); do
  [[ -z $(squeue -h 2>/dev/null) ]] && break
  [[ $i == 600 ]] && { echo "slurm-test: jobs still queued after 300 s" >&2; squeue >&2; exit 1; }
  sleep 0.5
done
cd "$root"
ls "$work"/logs/case-*.out | wc -l | grep -qx "$cases" \
  || { echo "slurm-test: expected $cases task logs in $work/logs" >&2; ls "$work/logs" >&2; exit 1; }
[[ -f $OUT/summary.csv ]] || { echo "slurm-test: the collect job wrote no summary.csv" >&2; cat "$work/logs/collect.out" >&2 || true; exit 1; }

# The same campaign on this machine, without Slurm.
"$DP_MASTER" campaign run "$CAMPAIGN" --out "$work/local" --jobs "$cpus" >/dev/null
if ! cmp -s "$OUT/summary.csv" "$work/local/summary.csv"; then
  echo "slurm-test: the Slurm table differs from the local one" >&2
  diff "$OUT/summary.csv" "$work/local/summary.csv" | head -20 >&2
  exit 1
fi
rows=$(($(wc -l < "$OUT/summary.csv") - 1))
echo "== Slurm job array ($cases tasks) + collect job: summary.csv ($rows rows) equals a local campaign run"

# DNV-ST-0111 Level 3 through Slurm, one job array per round, as
# docs/campaigns.md's `bash level3-slurm` block gives it; the same short
# study on this machine must give the same table byte for byte.
studies=$root/target/release/dp-studies
[[ -x $studies ]] || cargo build --release -q -p dp-studies
block level3-slurm > "$work/level3.sh"
[[ -s $work/level3.sh ]] || { echo "slurm-test: no level3-slurm block in docs/campaigns.md" >&2; exit 1; }
export DP_STUDIES=$studies OUT=$work/level3-slurm
export LEVEL3_ARGS="--directions 0,90 --cases intact,bow_1 --seeds 1 --hours 0.3333333333333333"
(cd "$work" && bash level3.sh)
# shellcheck disable=SC2086
"$studies" capability --level 3 $LEVEL3_ARGS --out "$work/level3-local" --jobs "$cpus" >/dev/null
if ! cmp -s "$OUT/level3/level3.csv" "$work/level3-local/level3/level3.csv"; then
  echo "slurm-test: the Level 3 table through Slurm differs from the local one" >&2
  diff "$OUT/level3/level3.csv" "$work/level3-local/level3/level3.csv" | head -20 >&2
  exit 1
fi
arrays=$(ls "$work"/logs/level3-*.out | sed 's/.*level3-\([0-9]*\)-.*/\1/' | sort -u | wc -l)
echo "== DP capability Level 3 through Slurm ($arrays job arrays, one per round): level3.csv equals a local study's"
