#!/usr/bin/env bash
# Writes an orthophoto for the synthetic valley (deploy/make-synthetic-dem.sh's DEM, the
# range deploy/local-range.toml flies): the same 16 km square in UTM zone 11N
# (EPSG:32611), 20 m pixels, 8-bit RGB, coloured from the DEM's closed form: the sea
# blue, the coast's beach sand, the valley floor fields in a 400 m checker of two
# greens, the south slope and the hill drier and browner with height, and a grey strip
# where runway 09 lies (1000 m south of the centre, 1200 m west to 800 m east of it,
# 30 m wide). Usage: deploy/make-synthetic-orthophoto.sh [OUTPUT.tif]
# (default tests/data/terrain/synthetic-utm11-photo.tif). Needs awk, gdalbuildvrt and
# gdal_translate (gdal-bin, deploy/packages.txt); running it again gives the same bytes.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${1:-${here}/../tests/data/terrain/synthetic-utm11-photo.tif}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

for band in 0 1 2; do
  awk -v e0=640000 -v n0=4000000 -v half=8000 -v cell=20 -v band=${band} 'BEGIN {
    pi = atan2(0, -1)
    n = int(2 * half / cell)
    printf "ncols %d\nnrows %d\nxllcorner %d\nyllcorner %d\ncellsize %d\n", n, n, e0 - half, n0 - half, cell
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
        if (h <= 0) { R = 40; G = 70; B = 130 }                      # sea
        else if (h < 40) { R = 200; G = 185; B = 140 }               # beach
        else {
          checker = (int((x + 8000) / 400) + int((y + 8000) / 400)) % 2
          R = checker ? 80 : 110; G = checker ? 120 : 140; B = 50     # fields
          d = (h - 200) / 600; if (d < 0) d = 0; if (d > 1) d = 1     # drier uphill
          R = R + d * (150 - R); G = G + d * (130 - G); B = B + d * (90 - B)
        }
        if (y >= -1015 && y <= -985 && x >= -1200 && x <= 800) { R = 70; G = 70; B = 72 }  # runway 09
        v = band == 0 ? R : (band == 1 ? G : B)
        line = line (i ? " " : "") int(v + 0.5)
      }
      print line
    }
  }' > "${work}/band${band}.asc"
done
gdalbuildvrt -q -separate -a_srs EPSG:32611 "${work}/photo.vrt" "${work}/band0.asc" "${work}/band1.asc" "${work}/band2.asc"
gdal_translate -q -of GTiff -ot Byte -co COMPRESS=DEFLATE -co PHOTOMETRIC=RGB -co TILED=NO \
  "${work}/photo.vrt" "${out}"
echo "wrote ${out} ($(stat -c %s "${out}") bytes)"
