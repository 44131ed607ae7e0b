#!/bin/bash
# Issue 8's acceptance tests on the slidewave executable, on tiny 2D cases (cases/):
#   restart   kill `slidewave run` with SIGTERM at random moments (several times), continue
#             with --restart: every file of run/ equals, byte for byte, the uninterrupted run's
#   corrupt   a damaged or truncated run/checkpoint.h5: --restart exits 3 naming the file
#   diverge   dt far too large: exit 1, the message names time, worst node and material, and
#             the checkpoint of the last good step can be read back
#   escape    an open flume: the water runs off the floor, the run finishes (exit 0) and
#             monitors.h5 reports the escaped volume
# usage: run_cli_tests.sh SLIDEWAVE CASES_DIR TEST
set -u
slidewave=$1
cases=$2
test=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

fail() {
  echo "FAIL: $*"
  exit 1
}

setup() {
  cp "$cases/$1.toml" case.toml
  cp "$cases"/*.geo .
  "$slidewave" -q prep case.toml || fail "prep of $1"
}

# Same list of files, same bytes.
same_runs() {
  local a=$1 b=$2
  diff <(cd "$a" && find . -type f | sort) <(cd "$b" && find . -type f | sort) || fail "$b has other files than $a"
  local f
  for f in $(cd "$a" && find . -type f | sort); do
    cmp -s "$a/$f" "$b/$f" || fail "$b/$f differs from $a/$f"
  done
}

# The last value of a 1D dataset of an HDF5 file.
last_value() {
  h5dump -d "$2" -w 0 "$1" | python3 -c '
import re, sys
text = sys.stdin.read()
data = text[text.index("DATA {"):]
numbers = re.findall(r"\):\s*(.*)", data)
values = [v for line in numbers for v in line.replace(",", " ").split()]
print(values[-1])'
}

case $test in
restart)
  setup tiny
  start=$(date +%s.%N)
  "$slidewave" -q run case.toml || fail "uninterrupted run"
  seconds=$(python3 -c "import time; print(max(time.time() - $start, 0.5))")
  mv run reference
  ls reference/checkpoint.h5 > /dev/null || fail "no checkpoint at the end of the run"
  interrupted=0
  for trial in 1 2 3 4 5; do
    rm -rf run
    # A random moment between 10% and 90% of the run's duration: a random step.
    delay=$(python3 -c "import random; print(round(random.uniform(0.1, 0.9) * $seconds, 3))")
    "$slidewave" -q run case.toml 2> stderr.txt &
    pid=$!
    sleep "$delay"
    kill -TERM "$pid" 2> /dev/null
    wait "$pid"
    rc=$?
    if [ "$rc" -eq 0 ]; then
      echo "trial $trial: the run ended before SIGTERM at $delay s"
      continue
    fi
    [ "$rc" -eq 143 ] || { cat stderr.txt; fail "an interrupted run exits 143 (128 + SIGTERM), got $rc"; }
    grep -q "SIGTERM" stderr.txt || { cat stderr.txt; fail "no message about the signal"; }
    echo "trial $trial: SIGTERM after $delay s: $(grep -o 'stopped at t = [^,]*, step [0-9]*' stderr.txt)"
    "$slidewave" -q run --restart case.toml || fail "restart after SIGTERM at $delay s"
    same_runs reference run
    interrupted=$((interrupted + 1))
  done
  [ "$interrupted" -ge 2 ] || fail "only $interrupted of 5 runs were interrupted: the case runs too fast to test"
  echo "restart: $interrupted interrupted runs continued to files identical to the uninterrupted run's"
  ;;
corrupt)
  setup tiny
  "$slidewave" -q run --end-time 0.1 case.toml || fail "first run"
  cp run/checkpoint.h5 good.h5
  size=$(stat -c %s good.h5)
  # Damage 4 kB in the middle (node arrays, monitor rows: data and HDF5 structure alike).
  python3 -c "
data = bytearray(open('good.h5', 'rb').read())
middle = len(data) // 2
for i in range(middle, min(middle + 4096, len(data))):
    data[i] ^= 0x5a
open('run/checkpoint.h5', 'wb').write(bytes(data))"
  "$slidewave" -q run --restart case.toml 2> stderr.txt
  rc=$?
  [ "$rc" -eq 3 ] || { cat stderr.txt; fail "a corrupt checkpoint must exit 3, got $rc"; }
  grep -q "run/checkpoint.h5" stderr.txt || { cat stderr.txt; fail "the message must name the checkpoint"; }
  echo "corrupt: $(cat stderr.txt)"
  head -c $((size / 2)) good.h5 > run/checkpoint.h5
  "$slidewave" -q run --restart case.toml 2> stderr.txt
  rc=$?
  [ "$rc" -eq 3 ] || { cat stderr.txt; fail "a truncated checkpoint must exit 3, got $rc"; }
  grep -q "run/checkpoint.h5" stderr.txt || { cat stderr.txt; fail "the message must name the checkpoint"; }
  echo "truncated: $(cat stderr.txt)"
  ;;
diverge)
  setup diverge
  "$slidewave" -q run case.toml 2> stderr.txt
  rc=$?
  cat stderr.txt
  [ "$rc" -eq 1 ] || fail "a diverging run exits 1, got $rc"
  grep -q "diverged at t = " stderr.txt || fail "the message names the simulated time"
  grep -q "(water) at (" stderr.txt || fail "the message names the worst node's material and position"
  grep -q "checkpoint" stderr.txt || fail "the message points to the checkpoint"
  [ -f run/checkpoint.h5 ] || fail "no checkpoint of the last good step"
  "$slidewave" -q run --restart case.toml 2> stderr.txt
  rc=$?
  [ "$rc" -eq 1 ] || { cat stderr.txt; fail "the checkpoint reads back (and diverges again: exit 1), got $rc"; }
  ;;
escape)
  setup open_flume
  "$slidewave" -q run case.toml || fail "the open-flume run must finish"
  escaped=$(last_value run/monitors.h5 /escaped_volume.water) || fail "no escaped_volume.water column"
  initial=$(h5dump -d /volume.water -w 0 run/monitors.h5 | python3 -c '
import re, sys
text = sys.stdin.read()
print(re.findall(r"\(0\):\s*([^,\s]+)", text[text.index("DATA {"):])[0])')
  echo "escape: escaped volume $escaped m2 of a column of $initial m2"
  python3 -c "import sys; sys.exit(0 if float('$escaped') > 0.2 * float('$initial') else 1)" ||
    fail "at least a fifth of the water must have left the open flume"
  ;;
*)
  fail "unknown test $test"
  ;;
esac
echo "PASS: $test"
