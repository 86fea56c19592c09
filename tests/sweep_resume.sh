#!/bin/bash
# hdi sweep: a sweep killed half-way (SIGKILL, no clean-up) and resumed finishes with every run exactly once: the
# runs finished before the kill are not redone (their row files keep inode and time), the resumed executor runs
# only the rest, no scratch folder is left, and the table equals the one of an uninterrupted sweep.
# usage: sweep_resume.sh <hdi> <sweep file> <work folder>
set -u
hdi=$1 sweep=$2 work=$3/sweep_resume
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"
finished() { ls "$work/killed/runs" 2> /dev/null | grep -c '^[0-9]*$'; }

"$hdi" sweep run "$sweep" --out "$work/killed" --workers 2 > "$work/first.txt" 2>&1 &
pid=$!
for ((k = 0; k < 1200; k++)); do  # at most 120 s until half of the runs are published
  [ "$(finished)" -ge 18 ] && break
  kill -0 $pid 2> /dev/null || fail "the sweep ended before it was killed"
  sleep 0.1
done
kill -KILL $pid
wait $pid 2> /dev/null
before=$(finished)
[ "$before" -ge 18 ] && [ "$before" -lt 36 ] || fail "killed with $before of 36 runs finished"
[ -f "$work/killed/results.csv" ] && fail "the killed sweep wrote a table"
(cd "$work/killed/runs" && for d in [0-9]*; do [ -d "$d" ] && stat -c '%n %i %Y.%y' "$d/row.json"; done) > "$work/rows_before.txt"

"$hdi" sweep run "$sweep" --out "$work/killed" --workers 2 --without-wall-time > "$work/resume.txt" 2>&1 || { cat "$work/resume.txt"; fail "the resumed sweep failed"; }
grep -q "ran $((36 - before)) run(s) (0 failed), $before finished before" "$work/resume.txt" || { cat "$work/resume.txt"; fail "the resume did not run exactly the $((36 - before)) unfinished runs"; }
(cd "$work/killed/runs" && for d in $(cut -d' ' -f1 "$work/rows_before.txt" | cut -d/ -f1); do stat -c '%n %i %Y.%y' "$d/row.json"; done) > "$work/rows_after.txt"
cmp "$work/rows_before.txt" "$work/rows_after.txt" || fail "a run finished before the kill was written again"
[ "$(finished)" = 36 ] || fail "$(finished) run folders instead of 36"
ls -a "$work/killed/runs" | grep -q '^\.0' && fail "scratch folders of the killed executor left"
[ "$(tail -n +2 "$work/killed/results.csv" | cut -d, -f1 | sort -n | uniq | wc -l)" = 36 ] || fail "not one row per run"
[ "$(tail -n +2 "$work/killed/results.csv" | wc -l)" = 36 ] || fail "not 36 rows"

"$hdi" sweep run "$sweep" --out "$work/whole" --without-wall-time > "$work/whole.txt" 2>&1 || { cat "$work/whole.txt"; fail "the uninterrupted sweep failed"; }
cmp "$work/killed/results.csv" "$work/whole/results.csv" || fail "the resumed table differs from an uninterrupted sweep's"
cmp "$work/killed/results.json" "$work/whole/results.json" || fail "the resumed results.json differs"
echo "PASS: killed after $before of 36 runs; the resume ran the other $((36 - before)), each run once"
