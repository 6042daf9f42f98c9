#!/usr/bin/env bash
# Runs the suites that start a real sortie-server (the ctest label "integration": the
# server, link, bot and sortie-ctl tests) ROUNDS times in a row while LOAD busy loops
# keep every core occupied, as on a loaded CI machine: the check that address discovery
# (the server's --port-file, tests/support/server_process.h) holds when start-up is slow.
# Prints one line per round and a summary; exits 1 if any round failed.
#   deploy/start-up-loop.sh [PRESET [ROUNDS [LOAD]]]   (default: dev 10 nproc)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
preset=${1:-dev}
rounds=${2:-10}
load=${3:-$(nproc 2>/dev/null || echo 2)}

cmake --build --preset "$preset" >/dev/null
burners=()
for _ in $(seq "$load"); do (while :; do :; done) & burners+=($!); done
trap 'kill "${burners[@]}" 2>/dev/null || true' EXIT

failed=0
for round in $(seq "$rounds"); do
  start=$(date +%s)
  if out=$(ctest --preset "$preset" -L integration -j 2 2>&1); then
    echo "round $round: passed ($(( $(date +%s) - start )) s, $(echo "$out" | grep -o '[0-9]* tests passed' | head -1 || true))"
  else
    failed=$((failed + 1))
    echo "round $round: FAILED"
    echo "$out" | grep -E "\(Failed\)|\(Timeout\)|Not Run" || true
  fi
done
echo "start-up loop: $((rounds - failed)) of $rounds rounds passed under $load busy loops"
[[ $failed -eq 0 ]]
