#!/bin/bash
# gather_bench: its three rows of gathers and one of scatters, each against the lanes read or
# written one by one, and a bad count refused with one line and exit code 2. Times are not judged
# (docs/benchmarks.md).
set -u
bench=$1
out=$("$bench" --reps 2000) || { echo "gather_bench failed: $out"; exit 1; }
rows=$(grep -cE '^ +[0-9]+ lanes of (32|64) bits: gathered +[0-9.]+, read lane by lane +[0-9.]+$' <<<"$out")
if [ "$rows" != 3 ]; then
  echo "expected 3 rows of gathers, got $rows:"; echo "$out"; exit 1
fi
grep -qE '^ +[0-9]+ lanes of 32 bits: scattered +[0-9.]+, written lane by lane +[0-9.]+$' <<<"$out" ||
  { echo "no row of scatters: $out"; exit 1; }
grep -qE '^gather_bench: [A-Z0-9_]+, ns per vector' <<<"$out" || { echo "no header: $out"; exit 1; }
for bad in "--reps 0" "--reps x" "--reps" "--frames 3"; do
  err=$("$bench" $bad 2>&1 >/dev/null); rc=$?
  if [ $rc != 2 ] || [ "$(wc -l <<<"$err")" != 1 ] || ! grep -q '^gather_bench: ' <<<"$err"; then
    echo "gather_bench $bad: exit $rc, stderr: $err"; exit 1
  fi
done
echo "ok"
