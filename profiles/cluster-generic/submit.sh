#!/usr/bin/env bash
# Submit one Snakemake job script as a detached process with a scrubbed environment
# (only PATH, HOME and the thread limits survive), like a batch scheduler would.
# Prints the job id (the process id) as the cluster-generic executor expects.
set -euo pipefail
jobscript="$1"
log="${jobscript}.out"
keep=(PATH="$PATH" HOME="${HOME:-/tmp}" LANG=C.UTF-8 OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}")
# Some CPUs need these for a correct OpenBLAS; they are machine facts, not job state.
for v in OPENBLAS_CORETYPE OPENBLAS_L2_SIZE; do
    [ -n "${!v:-}" ] && keep+=("$v=${!v}")
done
env -i "${keep[@]}" nohup bash "$jobscript" >"$log" 2>&1 </dev/null &
echo $!
