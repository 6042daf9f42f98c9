#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build (release), and run a local
# range over real terrain: a server on loopback with its database in out/, flying the
# synthetic valley of deploy/local-range.toml (a DEM read through GDAL, runway 09, a
# light easterly with light turbulence); an instructor session created with sortie-ctl;
# eight trucks placed at random on the valley floor 5 km north; four bot F-16s
# strafing them while a bot Cessna 172 takes off from runway 09, flies a circuit and
# lands; their summaries, the score table, the session ended, the server stopped (its
# loop figures printed), the session exported for Tacview (out/session-N.zip.acmi), and
# where the data is. SORTIE_LOCAL_SECONDS sets the strafing time (default 60 s); the
# circuit takes about five minutes (SORTIE_LOCAL_CIRCUIT_SECONDS, default 330).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

./deploy/setup.sh
cmake --preset release >/dev/null
# Only the programs the job runs (the tests and benchmarks are command 2's).
cmake --build --preset release --target sortie-server sortie-ctl sortie-bot

bin=build/release/bin
mkdir -p out
db=out/sortie.db
log=out/sortie-server.log
seconds=${SORTIE_LOCAL_SECONDS:-60}
circuit_seconds=${SORTIE_LOCAL_CIRCUIT_SECONDS:-330}

port_file=out/sortie-server.port
rm -f "$port_file"
"$bin/sortie-server" --port 0 --db "$db" --port-file "$port_file" --config deploy/local-range.toml >"$log" 2>&1 &
server=$!
trap 'kill -TERM "$server" 2>/dev/null || true' EXIT
# The server writes the port file (atomically) once it listens.
for _ in $(seq 300); do [[ -f "$port_file" ]] && break; kill -0 "$server" 2>/dev/null || break; sleep 0.1; done
address=$(sed -n 's/^address=//p' "$port_file" 2>/dev/null || true)
[[ -n "$address" ]] || { cat "$log"; echo "run-local: the server did not start" >&2; exit 1; }
echo
grep -h "instructor token" "$log" || true
echo "server: $address (pid $server), log $log"

ctl=("$bin/sortie-ctl" --server "$address" --db "$db")
created=$("${ctl[@]}" session create --name "local range" --spawn-altitude 1200 --spawn-airspeed 180)
echo "$created"
session=$(echo "$created" | sed -n 's/^session \([0-9]*\).*/\1/p' | head -1)
"${ctl[@]}" target place "$session" --mesh truck --north 5000 --east 750 --count 8 --radius 400
"${ctl[@]}" session start "$session"
echo
echo "run-local: a C172 flies a circuit from runway 09 (about five minutes) while four F-16s strafe"
"$bin/sortie-bot" --server "$address" --db "$db" --session "$session" --count 1 --aircraft c172 \
  --pattern circuit --callsign-prefix TRAINER --seconds "$circuit_seconds" >out/circuit-bot.txt 2>&1 &
trainer=$!
"$bin/sortie-bot" --server "$address" --db "$db" --session "$session" --count 4 --pattern strafe \
  --seconds "$seconds"
echo
wait "$trainer" || true
cat out/circuit-bot.txt
echo
"${ctl[@]}" session status "$session" || true
"${ctl[@]}" score "$session"
"${ctl[@]}" session end "$session"

trap - EXIT
kill -TERM "$server"
wait "$server"
echo
grep -E "tick stats|recorder:" "$log"
echo
"${ctl[@]}" export --session "$session" --format acmi --zip --out "out/session-$session.zip.acmi"
echo "database: $db (session $session); the server's log: $log; open out/session-$session.zip.acmi in Tacview"
