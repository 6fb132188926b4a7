# BENCHMARKS.md, "A sharded run on the local cluster": the wall time of benches/slurm/paper-mc256.yaml
# (the paper's case F Monte-Carlo with 256 samples, against case A) run
#   whole:   spurlab run --threads 2                                (2 threads on the 2 cores)
#   cluster: spurlab slurm --shards 2 --cpus-per-task 1, submitted  (2 one-CPU shards, then the merge)
# the cluster's from the submission to the end of the merge job, on the local one-node Slurm
# (scripts/slurm-local.sh start). The two alternate, REPEATS times each (default 3), so that both
# see the same load on a shared machine; every cluster archive is checked against the whole run's
# results.json (cmp). The job scripts are run under /usr/bin/time to record each job's CPU time:
# on an idle machine the cluster's wall time is its longest shard's CPU time plus the merge and
# Slurm's latency, the whole run's at least half its CPU time, which bounds the ratio where the
# machine is shared (the kernel's autogroup scheduling gives each Slurm job its own share of a
# busy machine, and the whole run one).
#
#   cargo build --release && benches/slurm/mc256.sh [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/../.."
repeats=${1:-3}
bin=$PWD/target/release/spurlab
study=$PWD/benches/slurm/paper-mc256.yaml
work=$(mktemp -d "${TMPDIR:-/tmp}/spurlab-mc256.XXXXXX")
trap 'rm -rf "$work"' EXIT
scripts/slurm-local.sh status >/dev/null

now() { date +%s.%N; }
# The FE compliance comes from the cache in every timed run, as on a cluster after the first job.
"$bin" run "$study" --only A --out "$work/warm" 2>/dev/null

whole=() cluster=() bound=()
for i in $(seq "$repeats"); do
    t0=$(now)
    /usr/bin/time -f '%U %S' -o "$work/whole.cpu" "$bin" run "$study" --threads 2 --out "$work/whole" 2>/dev/null
    t1=$(now)
    whole+=("$(echo "$t1 - $t0" | bc)")
    whole_cpu=$(awk '{print $1 + $2}' "$work/whole.cpu")

    rm -rf "$work/cluster" "$work/cluster.slurm"
    job=$work/cluster.slurm
    "$bin" slurm "$study" --shards 2 --cpus-per-task 1 --out "$work/cluster" >/dev/null
    for s in shards merge; do
        sed -i "s|^exec |exec /usr/bin/time -a -o $job/logs/cpu.txt -f '$s %U %S' |" "$job/$s.sbatch"
    done
    t0=$(now)
    ids=$("$job/submit.sh" | grep -o 'job [0-9]*' | awk '{print $2}' | paste -sd,)
    while [[ -n $(squeue -h -j "$ids" 2>/dev/null) ]]; do sleep 0.1; done
    t1=$(now)
    cluster+=("$(echo "$t1 - $t0" | bc)")
    cmp "$work/whole/results.json" "$work/cluster/results.json"
    read -r shard_max merge_cpu < <(awk '$1 == "shards" {c = $2 + $3; if (c > m) m = c}
        $1 == "merge" {g = $2 + $3} END {print m, g}' "$job/logs/cpu.txt")
    # Idle-machine bound: longest shard + merge (CPU) + 1 s of Slurm latency, against half the
    # whole run's CPU time.
    bound+=("$(echo "($shard_max + $merge_cpu + 1) / ($whole_cpu / 2)" | bc -l)")
    printf 'run %d: whole %.1f s (CPU %.1f s), cluster %.1f s (CPU: longest shard %.1f s, merge %.2f s); idle-machine ratio <= %.3f; results.json identical; load %s\n' \
        "$i" "${whole[-1]}" "$whole_cpu" "${cluster[-1]}" "$shard_max" "$merge_cpu" "${bound[-1]}" \
        "$(cut -d' ' -f1-3 /proc/loadavg)"
done
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }
w=$(median "${whole[@]}")
c=$(median "${cluster[@]}")
printf 'median: whole %.1f s, cluster %.1f s, ratio %.3f; idle-machine bound %.3f\n' \
    "$w" "$c" "$(echo "$c / $w" | bc -l)" "$(median "${bound[@]}")"
