#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build (release), and run the main job.
# Today the main job trims the F-16 straight and level and flies it through an elevator
# doublet and an aileron pulse, writing the trajectory to out/trajectory.csv and
# printing a summary. Later components turn this into a whole local range.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

./deploy/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release

mkdir -p out
sim=build/release/bin/sortie-sim
echo
"$sim" trim --aircraft f16 --airspeed 502ft/s --altitude 1000ft --xcg 0.35
echo
"$sim" fly --aircraft f16 --trim-airspeed 502ft/s --trim-altitude 1000ft --xcg 0.35 \
  --inputs deploy/examples/elevator-doublet.csv --seconds 10 --every 10 --out out/trajectory.csv
