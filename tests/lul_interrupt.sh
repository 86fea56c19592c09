#!/bin/bash
# hdi lul stopped by SIGTERM mid-run: exit status 143, a message naming the step it stopped at, nload.dat /
# lul.csv holding exactly the steps up to there, lul.json saying so.
# usage: lul_interrupt.sh <hdi> <tfc3-lul folder> <work folder>
set -u
hdi=$1 src=$2 work=$3/app_lul_interrupt
fail() { echo "FAIL: $*"; [ -f "$work/err.txt" ] && cat "$work/err.txt"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"
"$hdi" lul "$src" --grid 25 --dt 1e-7 --threads 1 --out "$work/stopped" > "$work/out.txt" 2> "$work/err.txt" &
pid=$!
for ((w = 0; w < 1200; w++)); do  # until 200 rows are written (at most 120 s)
  [ -f "$work/stopped/nload.dat" ] && [ "$(wc -l < "$work/stopped/nload.dat")" -gt 200 ] && break
  kill -0 $pid 2> /dev/null || fail "hdi ended before 200 steps"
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
[[ $(cat "$work/err.txt") =~ interrupted\ \(SIGTERM\)\ at\ step\ ([0-9]+) ]] || fail "no 'interrupted at step k'"
k=${BASH_REMATCH[1]}
[ "$(wc -l < "$work/stopped/nload.dat")" -eq $((k + 1)) ] || fail "nload.dat does not hold steps 0..$k"
[ "$(wc -l < "$work/stopped/lul.csv")" -eq $((k + 2)) ] || fail "lul.csv does not hold steps 0..$k"
grep -q "\"status\": \"interrupted\"" "$work/stopped/lul.json" || fail "lul.json does not say it stopped"
echo "PASS: stopped at step $k with exit 143; nload.dat and lul.csv hold steps 0..$k"
