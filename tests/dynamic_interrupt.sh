#!/bin/bash
# hdi dynamic stopped by SIGTERM mid-run (a script's background job ignores SIGINT; test_simulation covers the
# request path): exit status 143, a message naming the step it stopped at, fhhist.dat / dynamic.csv holding exactly
# the steps up to there, dynamic.json saying so; then --restart from its checkpoint gives files byte-identical to an
# uninterrupted run's.
# usage: dynamic_interrupt.sh <hdi> <tfc3-dynamic folder> <work folder>
set -u
hdi=$1 src=$2 work=$3/app_dynamic_interrupt
fail() { echo "FAIL: $*"; [ -f "$work/err.txt" ] && cat "$work/err.txt"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"
args=(dynamic "$src" --grid 33 --end-time 3e-4 --threads 1 --checkpoint-every 100)
"$hdi" "${args[@]}" --out "$work/whole" > /dev/null 2>&1 || fail "the uninterrupted run failed"
"$hdi" "${args[@]}" --out "$work/stopped" > "$work/out.txt" 2> "$work/err.txt" &
pid=$!
for ((w = 0; w < 1200; w++)); do  # until 300 rows are written (at most 120 s)
  [ -f "$work/stopped/fhhist.dat" ] && [ "$(wc -l < "$work/stopped/fhhist.dat")" -gt 300 ] && break
  kill -0 $pid 2> /dev/null || fail "hdi ended before 300 steps"
  sleep 0.1
done
kill -TERM $pid
for ((k = 0; k < 600; k++)); do
  kill -0 $pid 2> /dev/null || break
  sleep 0.1
done
kill -0 $pid 2> /dev/null && { kill -KILL $pid; fail "hdi did not stop within 60 s of SIGTERM"; }
wait $pid
rc=$?
[ $rc -eq 143 ] || fail "exit status $rc, expected 143 (128 + SIGTERM)"
[[ $(cat "$work/err.txt") =~ interrupted\ \(SIGTERM\)\ at\ step\ ([0-9]+)\ of\ 3000 ]] || fail "no 'interrupted at step k of 3000'"
k=${BASH_REMATCH[1]}
[ "$(wc -l < "$work/stopped/fhhist.dat")" -eq $((k + 1)) ] || fail "fhhist.dat does not hold steps 0..$k"
[ "$(wc -l < "$work/stopped/dynamic.csv")" -eq $((k + 2)) ] || fail "dynamic.csv does not hold steps 0..$k"
grep -q "\"status\": \"interrupted\"" "$work/stopped/dynamic.json" || fail "dynamic.json does not say it stopped"
grep -q "t = .*ETA" "$work/err.txt" || fail "no progress line"
"$hdi" "${args[@]}" --out "$work/stopped" --restart "$work/stopped/checkpoint.txt" > /dev/null 2>> "$work/err.txt" ||
  fail "the restart failed"
for f in fhhist.dat hpoint.dat load.dat dynamic.csv; do
  cmp -s "$work/whole/$f" "$work/stopped/$f" || fail "$f of the restarted run differs from the uninterrupted run's"
done
echo "PASS: stopped at step $k of 3000 with exit 143; the restart equals the uninterrupted run byte for byte"
