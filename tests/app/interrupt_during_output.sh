#!/usr/bin/env bash
# An interrupt while madcones writes its results (here: while the pictures render, the longest
# step) must leave no output file behind and end the process with the signal's status.
#   interrupt_during_output.sh MADCONES MESH
# Checks Ctrl-C (SIGINT to the whole process group, renderer included) and SIGTERM to madcones
# alone. Exit status 0 if both behave.
set -u
madcones="$1" mesh="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail=0
for how in group-INT process-TERM; do
  out="$work/$how"
  mkdir -p "$out"
  setsid "$madcones" "$mesh" -q --output "$out/r" 2>"$work/$how.err" &
  pid=$!
  # The cone file is staged just before the renderer starts.
  for _ in $(seq 1000); do
    ls -A "$out" | grep -q '^\.r\.cones\.tmp' && break
    sleep 0.01
  done
  sleep 0.3
  if [ "$how" = group-INT ]; then kill -INT -- "-$pid"; want=130; else kill -TERM "$pid"; want=143; fi
  wait "$pid"
  status=$?
  left="$(ls -A "$out")"
  if [ "$status" -ne "$want" ] || [ -n "$left" ]; then
    echo "FAIL $how: exit status $status (want $want), files left: ${left:-none}"
    cat "$work/$how.err"
    fail=1
  else
    echo "ok $how: exit status $status, no files left"
  fi
done
exit "$fail"
