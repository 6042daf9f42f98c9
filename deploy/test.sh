#!/usr/bin/env bash
# Quick start, command 2 (and what CI runs): install what is missing, then build and run
# the whole test suite twice: under AddressSanitizer and UBSan (dev preset), and
# optimised with warnings as errors (check preset: the release preset's flags without
# link-time optimisation, whose links of some thirty binaries would take the suite past
# its 45-minute budget on two cores; release itself is what command 1 builds). The dev
# preset keeps line tables only (-g1: sanitizer reports still name file and line) because
# full debug information costs a quarter of its compile time.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

./deploy/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)

for preset in dev check; do
  echo "== $preset: configure, build, test"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
done
