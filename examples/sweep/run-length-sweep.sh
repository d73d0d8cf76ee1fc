#!/usr/bin/env bash
# The length sweep: the paper's LQR and our designed H-infinity controller (flm_hinf_designed) over
# plant link lengths L = 0.30 .. 1.20 m (91 points, 1 cm apart), each controller keeping its design
# length (LQR 0.50 m, Hinf-designed 0.65 m), 1 rad step, 0 to 5 s at h = 0.1 ms, sampled every 2 ms as
# in `flm-cosim paper`. Writes, under OUT (default results/length-sweep):
#   LQR/sweep.csv, Hinf-designed/sweep.csv   one row per length (RI against L = 0.50 m)
#   length-sweep.png                         settling time and alpha peak-to-peak against L
#   summary.txt                              the lengths where each controller does not settle by 5 s
# Needs a build (cmake --build build) for build/bin/flm-cosim and build/examples/paper/*.ssp, and gnuplot.
#   bash examples/sweep/run-length-sweep.sh [OUT]      (BUILD=dir to use another build, JOBS=n threads)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$root/build}
cosim=$build/bin/flm-cosim
ssp_dir=$build/examples/paper
out=${1:-$root/results/length-sweep}
jobs=${JOBS:-$(nproc)}
vary=${VARY:-plant.L=0.3:1.2:91}
# A loop that leaves the stable region grows until the plant refuses a V_m beyond its admitted 120 V
# (an FMU error: the sweep would stop as failed). Every stable loop of this sweep peaks at the initial
# K_theta * r = 100 V, so a |signal| beyond 110 marks the run diverged (a result) before that.
bound=${DIVERGENCE_BOUND:-110}
for f in "$cosim" "$ssp_dir/LQR_L050_nodist.ssp" "$ssp_dir/Hinf-designed_L050_nodist.ssp"; do
  [[ -e $f ]] || { echo "run-length-sweep.sh: $f not found: build first (cmake --build build)" >&2; exit 1; }
done
mkdir -p "$out"

for ctrl in LQR Hinf-designed; do
  # The paper's no-disturbance system of this controller; only the plant's L changes.
  "$cosim" sweep "$ssp_dir/${ctrl}_L050_nodist.ssp" --vary "$vary" --nominal plant.L=0.5 \
    --output-interval 0.002 --divergence-bound "$bound" --jobs "$jobs" --out "$out/$ctrl"
done

# Column number of a header name in a sweep.csv.
col() { head -n 1 "$2" | tr ',' '\n' | grep -nx -- "$1" | cut -d: -f1; }
csv_lqr=$out/LQR/sweep.csv
csv_hinf=$out/Hinf-designed/sweep.csv
L=$(col plant.L "$csv_lqr")
Ts=$(col Ts_s "$csv_lqr")
vib=$(col vib_p2p_rad "$csv_lqr")
status=$(col status "$csv_lqr")

{
  for ctrl in LQR Hinf-designed; do
    # Diverged rows have no metrics: they are counted apart, never read as a settling time of 0.
    awk -F, -v L="$L" -v Ts="$Ts" -v vib="$vib" -v st="$status" -v name="$ctrl" '
      NR == 1 { next }
      { n++ }
      $st != "ok" { div++; dlist = dlist sprintf(" %.2f", $L); next }
      { if ($Ts == "nan") { bad++; list = list sprintf(" %.2f", $L) } else if (!seen || $Ts + 0 > max) { seen = 1; max = $Ts + 0; at = $L } }
      { if (minv == "" || $vib + 0 < minv) minv = $vib + 0; if ($vib + 0 > maxv) maxv = $vib + 0 }
      END {
        printf "%s: %d lengths, %d diverged%s\n", name, n, div, (div ? ":" dlist : "")
        printf "%s: %d not settled within 2 %% by the end of the run%s\n", name, bad, (bad ? ":" list : "")
        printf "%s: largest settling time of the settled ones %.3f s at L = %.2f m; alpha p2p %.3f .. %.3f rad\n", name, max, at, minv, maxv
      }' "$out/$ctrl/sweep.csv"
  done
} | tee "$out/summary.txt"

# gnuplot: two panels against L. Not-settled runs (Ts = nan) leave gaps.
gp=$out/length-sweep.gp
cat > "$gp" <<GP
set terminal pngcairo size 900,900 noenhanced
set output '$out/length-sweep.png'
set datafile separator ','
set multiplot layout 2,1 title 'LQR (designed at 0.50 m) and Hinf-designed (at 0.65 m) over the link length, 1 rad step'
set grid
set key top left
set xlabel 'link length L (m)'
set ylabel 'settling time Ts, 2 % band (s)'
set yrange [0:5]
plot '$csv_lqr' every ::1 using $L:$Ts with linespoints pt 7 ps 0.5 title 'LQR', \
     '$csv_hinf' every ::1 using $L:$Ts with linespoints pt 7 ps 0.5 title 'Hinf-designed'
set ylabel 'vibration: alpha peak-to-peak (rad, log scale)'
set logscale y
set yrange [0.03:*]
plot '$csv_lqr' every ::1 using $L:$vib with linespoints pt 7 ps 0.5 title 'LQR', \
     '$csv_hinf' every ::1 using $L:$vib with linespoints pt 7 ps 0.5 title 'Hinf-designed'
unset multiplot
GP
gnuplot "$gp"
echo "run-length-sweep.sh: $out/length-sweep.png, $out/summary.txt"
