#!/bin/bash
# hdi fly stopped by a signal mid-job (SIGTERM here: a shell script's background job ignores SIGINT, and hdi keeps
# an ignored signal ignored; SIGINT takes the same path, test_core and test_simulation cover it): exit status
# 128 + 15, a message naming the run it stopped in, the finished rows kept in result.dat / result.csv and the stop
# recorded in result.dat and result.json. Also: hdi runs with OMP_WAIT_POLICY=PASSIVE unless the user chose a policy.
# usage: fly_interrupt.sh <hdi> <tfc3 folder> <work folder>
set -u
hdi=$1 src=$2 work=$3/app_fly_interrupt
fail() { echo "FAIL: $*"; [ -f "$work/err.txt" ] && cat "$work/err.txt"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"
cp "$src/rail.dat" "$work/" || fail "no rail.dat in $src"
# tfc3's run.dat with 12 radii (20-31 mm at 5.5 deg) instead of one
awk '
  skip > 0 { skip--; print repl; next }
  /^ *irad/ { print; skip = 1; repl = " 12 1 1 0"; next }
  /^ *radii/ { print; skip = 1; repl = ""; for (k = 0; k < 12; k++) repl = repl sprintf(" %.4E", 0.020 + 0.001 * k); next }
  /^ *skews/ { print; skip = 1; repl = ""; for (k = 0; k < 12; k++) repl = repl " 5.5"; next }
  { print }' "$src/run.dat" > "$work/run.dat" || fail "cannot write run.dat"
# waits (at most 120 s) until hdi (pid $1) has written its first finished run's block to $2/result.dat
first_row() {
  for ((w = 0; w < 1200; w++)); do
    grep -q "^ RADIUS NO\." "$2/result.dat" 2> /dev/null && return
    kill -0 "$1" 2> /dev/null || fail "hdi ended before its first row in $2"
    sleep 0.1
  done
  fail "no finished row in $2 within 120 s"
}
"$hdi" fly "$work" > "$work/out.txt" 2> "$work/err.txt" &
pid=$!
first_row $pid "$work"  # then stop the job
# hdi re-executed itself with OpenMP's passive wait policy (core::prefer_passive_openmp_wait), same process
tr '\0' '\n' < /proc/$pid/environ | grep -qx "OMP_WAIT_POLICY=PASSIVE" || { kill -KILL $pid; fail "no OMP_WAIT_POLICY=PASSIVE in hdi's environment"; }
kill -TERM $pid
# it stops between two V-cycles: give it at most 60 s before calling it a hang
for ((k = 0; k < 600; k++)); do
  kill -0 $pid 2> /dev/null || break
  sleep 0.1
done
kill -0 $pid 2> /dev/null && { kill -KILL $pid; fail "hdi did not stop within 60 s of SIGTERM"; }
wait $pid
rc=$?
[ $rc -eq 143 ] || fail "exit status $rc, expected 143 (128 + SIGTERM)"
msg=$(cat "$work/err.txt")
[[ $msg =~ interrupted\ \(SIGTERM\)\ during\ run\ ([0-9]+)\ of\ 12 ]] || fail "no 'interrupted during run k of 12' message"
k=${BASH_REMATCH[1]}
[ "$k" -ge 2 ] || fail "stopped in run $k, but a row was finished before the signal"
rows=$(grep -c " converged$" "$work/result.dat")  # the status table after the blocks
[ "$rows" -eq $((k - 1)) ] || fail "result.dat has $rows finished rows, expected $((k - 1)) before run $k"
csvrows=$(($(wc -l < "$work/result.csv") - 1))
[ "$csvrows" -eq $((k - 1)) ] || fail "result.csv has $csvrows rows, expected $((k - 1))"
grep -q "^the job stopped: interrupted (SIGTERM) during run $k of 12" "$work/result.dat" || fail "result.dat does not say where it stopped"
grep -q "\"interrupted\": \"interrupted (SIGTERM) during run $k of 12" "$work/result.json" || fail "result.json does not say where it stopped"
for ((r = 1; r < k; r++)); do
  grep -q "^hdi: run $r of 12 done: hm " "$work/err.txt" || fail "no progress line for run $r"
done
# a wait policy the user set is kept: no re-execution
OMP_WAIT_POLICY=active "$hdi" fly "$work" --out "$work/active" > /dev/null 2>&1 &
pid=$!
first_row $pid "$work/active"
policy=$(tr '\0' '\n' < /proc/$pid/environ | grep "^OMP_WAIT_POLICY=")
kill -KILL $pid; wait $pid 2> /dev/null
[ "$policy" = "OMP_WAIT_POLICY=active" ] || fail "the user's OMP_WAIT_POLICY=active became '$policy'"
echo "PASS: stopped in run $k of 12 with exit 143; $rows finished rows kept"
