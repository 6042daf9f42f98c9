#!/usr/bin/env bash
# Writes the synthetic DEM the terrain tests load: a 16 km square in UTM zone 11N
# (EPSG:32611) centred on easting 640000 m, northing 4000000 m (about 36.13 N,
# 115.43 W, where UTM's grid north is 0.9 deg off true north: a test of the CRS handling),
# 50 m pixels, heights above mean sea level as Float32, no data (-9999) over the sea.
#
# With X, Y the easting and northing from the centre (m), the height is
#   coast(X) + south(Y) + hill(X, Y), where
#   coast(X)   = 200 * clamp((5000 - X) / 2000, 0, 1)  a 200 m valley floor, down to the sea at X = 5000
#   south(Y)   = 0.2 * max(0, -2000 - Y)               a plane rising south at 0.2 (11.3 deg) beyond Y = -2000
#   hill(X, Y) = 600 * cos^2(pi r / (2 * 2000)), r < 2000 m from (-3000, 3000): peak 800 m,
#                steepest 600 pi / 4000 = 0.471 (25.2 deg) at r = 1000 m
# and the sea is where that sum is 0 (X >= 5000, Y >= -2000): no data. The valley floor
# at 200 m holds a runway about the centre.
#
# Each pixel holds the function at its centre (GDAL's pixel-is-area convention), printed
# to 1 mm. Usage: deploy/make-synthetic-dem.sh [OUTPUT.tif]
# (default tests/data/terrain/synthetic-utm11.tif). Needs awk and gdal_translate
# (gdal-bin, deploy/packages.txt).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${1:-${here}/../tests/data/terrain/synthetic-utm11.tif}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

awk -v e0=640000 -v n0=4000000 -v half=8000 -v cell=50 'BEGIN {
  pi = atan2(0, -1)
  n = int(2 * half / cell)
  printf "ncols %d\nnrows %d\nxllcorner %d\nyllcorner %d\ncellsize %d\nNODATA_value -9999\n", n, n, e0 - half, n0 - half, cell
  for (j = 0; j < n; j++) {           # rows from north to south
    y = half - cell / 2 - j * cell
    line = ""
    for (i = 0; i < n; i++) {
      x = -half + cell / 2 + i * cell
      c = (5000 - x) / 2000; if (c < 0) c = 0; if (c > 1) c = 1
      s = -2000 - y; if (s < 0) s = 0
      h = 200 * c + 0.2 * s
      r = sqrt((x + 3000) ^ 2 + (y - 3000) ^ 2)
      if (r < 2000) { k = cos(pi * r / 4000); h += 600 * k * k }
      v = (h > 0) ? sprintf("%.3f", h) : "-9999"
      line = line (i ? " " : "") v
    }
    print line
  }
}' > "${work}/synthetic.asc"

gdal_translate -q -of GTiff -a_srs EPSG:32611 -ot Float32 -a_nodata -9999 \
  -co COMPRESS=DEFLATE -co PREDICTOR=3 -co TILED=NO \
  "${work}/synthetic.asc" "${out}"
echo "wrote ${out} ($(stat -c %s "${out}") bytes)"
