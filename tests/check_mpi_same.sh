#!/usr/bin/env bash
# ctest: a command run on one process and under `mpirun -np N` for each N writes the same files
# with the same bytes; in .html and .json only the lines that give wall times may differ.
# Usage: check_mpi_same.sh MPIRUN OUT "N …" ROCKDEM ARGS…
set -euo pipefail
mpirun=$1 out=$2 ranks=$3
shift 3
# Containers often forbid the cross-process memory copy Open MPI uses between local ranks.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
rm -rf "$out"
"$@" --out "$out/serial" --quiet >/dev/null
timing='wall|run time|[0-9] s([^a-zA-Z]|$)'
for n in $ranks; do
  "$mpirun" --allow-run-as-root --oversubscribe -np "$n" "$@" --out "$out/np$n" --quiet >/dev/null
  diff <(cd "$out/serial" && find . -type f | sort) <(cd "$out/np$n" && find . -type f | sort) ||
    { echo "-np $n wrote other files than one process"; exit 1; }
  count=0
  while read -r f; do
    if [[ $f == *.html || $f == *.json ]]; then
      cmp -s <(grep -Ev "$timing" "$out/serial/$f") <(grep -Ev "$timing" "$out/np$n/$f") ||
        { echo "$f differs under -np $n:"; diff <(grep -Ev "$timing" "$out/serial/$f") <(grep -Ev "$timing" "$out/np$n/$f") | head; exit 1; }
    else
      cmp -s "$out/serial/$f" "$out/np$n/$f" || { echo "$f differs under -np $n"; exit 1; }
    fi
    count=$((count + 1))
  done < <(cd "$out/serial" && find . -type f | sort)
  echo "-np $n: the same $count files as one process"
done
