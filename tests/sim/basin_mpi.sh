#!/usr/bin/env bash
# `mpirun -n K flatflight basin ...` writes the same trials.csv and summary.json as one
# process, bit for bit, for K = 1, 2 and 3 (shares of unequal size), with the geometric
# controller (the batched simulator) and the hover controller (one vehicle at a time).
# Usage: basin_mpi.sh FLATFLIGHT_CLI MPIEXEC MPI_BUILT_IN(ON|OFF) WORK_DIR
# Exits 77 (skipped) when the build has no MPI component.
set -euo pipefail
cli=$1 mpiexec=$2 built_in=$3 work=$4
if [ "$built_in" != "ON" ] && [ "$built_in" != "1" ] && [ "$built_in" != "TRUE" ]; then
  echo "the MPI component is not built in (FLATFLIGHT_MPI=$built_in): skipped"
  exit 77
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Shared-memory transport only: the test needs no network.
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
rm -rf "$work"
mkdir -p "$work"
study() {  # controller, then extra arguments
  echo "--vehicle hummingbird --controller $1 --trials 203 --seed 11 --duration 3 --max-rate 12 --threads 1"
}
for controller in geometric hover; do
  args=$(study "$controller")
  # shellcheck disable=SC2086
  "$cli" basin $args --out "$work/$controller-single" >/dev/null
  for k in 1 2 3; do
    # shellcheck disable=SC2086
    "$mpiexec" -n "$k" --oversubscribe "$cli" basin $args --out "$work/$controller-$k" \
      >"$work/$controller-$k.log" 2>&1 || { cat "$work/$controller-$k.log"; exit 1; }
    for f in trials.csv summary.json; do
      if ! cmp "$work/$controller-single/$f" "$work/$controller-$k/$f"; then
        echo "$controller: $f from mpirun -n $k differs from the single-process run"
        exit 1
      fi
    done
  done
  rows=$(($(wc -l <"$work/$controller-single/trials.csv") - 1))
  [ "$rows" -eq 203 ] || { echo "$controller: $rows trials written, expected 203"; exit 1; }
  converged=$(awk -F, 'NR > 1 { n += $4 } END { print n + 0 }' "$work/$controller-single/trials.csv")
  echo "$controller: 203 trials, $converged converged, identical for 1, 2 and 3 ranks"
done
