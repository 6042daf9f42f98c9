#!/usr/bin/env bash
# Draws a motion loop's CSV (client/motion/csv_sink.h) as one PNG: for each pose axis,
# what the cueing commanded against what was sent after the limits (surge, sway, heave
# in cm; roll, pitch, yaw in degrees), then the actuator values (SI, as written) and,
# when the CSV has them, the integers the output format sent (out1..outN).
#
# Usage: deploy/plot-motion.sh CSV [PNG]   (default PNG: the CSV's name with .png)
# Needs gnuplot (gnuplot-nox in deploy/packages.txt) and awk.
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 ]]; then
  echo "usage: $0 CSV [PNG]" >&2
  exit 2
fi
csv="$1"
png="${2:-${csv%.csv}.png}"
[[ -r "${csv}" ]] || { echo "$0: cannot read ${csv}" >&2; exit 1; }
command -v gnuplot >/dev/null || { echo "$0: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }

header="$(head -n 1 "${csv}")"
if [[ "${header}" != time_s,cmd_surge_m,* ]]; then
  echo "$0: ${csv} is not a motion CSV (its header starts: ${header:0:40})" >&2
  exit 1
fi
if [[ "$(wc -l < "${csv}")" -lt 2 ]]; then
  echo "$0: ${csv} has no rows" >&2
  exit 1
fi

# Which actuator columns hold values (the first row's non-empty act fields) and how many
# out columns there are, as space-separated column numbers.
IFS='|' read -r acts outs < <(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) name[i] = $i; next }
  NR == 2 {
    for (i = 1; i <= NF; ++i) {
      if (name[i] ~ /^act/ && $i != "") a = a (a == "" ? "" : " ") i
      if (name[i] ~ /^out/) o = o (o == "" ? "" : " ") i
    }
    print (a == "" ? "-" : a) "|" (o == "" ? "-" : o); exit
  }' "${csv}")

# Constant axes (a 3-DOF platform has no surge) make gnuplot warn of an empty range: not news.
gnuplot 2> >(grep -v "empty y range" >&2) <<EOF
set terminal pngcairo size 1200,1100 font ',9'
set output '${png}'
set datafile separator ','
set grid
set key top right font ',8'
set xlabel 'time (s)'
set multiplot layout 4,2 title 'Motion: commanded (cueing) against sent (after limits)'
cm = 100.0
deg = 180.0 / pi
set ylabel 'cm'
set title 'surge'
plot '${csv}' using 1:(column(2) * cm) with lines lw 3 title 'commanded', \
     '' using 1:(column(8) * cm) with lines lw 1.5 title 'sent'
set title 'sway'
plot '${csv}' using 1:(column(3) * cm) with lines lw 3 title 'commanded', \
     '' using 1:(column(9) * cm) with lines lw 1.5 title 'sent'
set title 'heave (down positive)'
plot '${csv}' using 1:(column(4) * cm) with lines lw 3 title 'commanded', \
     '' using 1:(column(10) * cm) with lines lw 1.5 title 'sent'
set ylabel 'deg'
set title 'roll'
plot '${csv}' using 1:(column(5) * deg) with lines lw 3 title 'commanded', \
     '' using 1:(column(11) * deg) with lines lw 1.5 title 'sent'
set title 'pitch'
plot '${csv}' using 1:(column(6) * deg) with lines lw 3 title 'commanded', \
     '' using 1:(column(12) * deg) with lines lw 1.5 title 'sent'
set title 'yaw'
plot '${csv}' using 1:(column(7) * deg) with lines lw 3 title 'commanded', \
     '' using 1:(column(13) * deg) with lines lw 1.5 title 'sent'
set ylabel 'm or rad'
set title 'actuators'
acts = '${acts}'
if (acts eq '-') {
  set label 1 'no actuator values' at graph 0.5, 0.5 center
  plot 0 notitle lc rgb 'white'
  unset label 1
} else {
  plot for [c in acts] '${csv}' using 1:(column(int(c))) with lines title sprintf('act%d', int(c) - 13)
}
set ylabel 'value sent'
set title 'output format'
outs = '${outs}'
if (outs eq '-') {
  set label 1 'no format in this CSV' at graph 0.5, 0.5 center
  plot 0 notitle lc rgb 'white'
  unset label 1
} else {
  plot for [c in outs] '${csv}' using 1:(column(int(c))) with steps title sprintf('out%d', int(c) - 19)
}
unset multiplot
EOF
echo "${png}"
