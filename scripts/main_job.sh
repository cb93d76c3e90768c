#!/usr/bin/env bash
# The paper's main job (He et al.): the wet Müller bed, V* = 1e-4, U = 0.9 m/s,
# from the shared settled bed; then its report and the paper's figures.
#
#   scripts/main_job.sh                 1 s of bed time, the inflow opening to 0.9 m/s over
#                                       it: the bed lifts and its first bubble rises (~7 min
#                                       on 2 cores after the ~3 min settling, which runs once)
#   scripts/main_job.sh --duration 3    any length, s
#   scripts/main_job.sh --full          the case as written: 15 s at 0.9 m/s, then U falls
#                                       to 0 over 10 s (hours on 2 cores)
#   scripts/main_job.sh --threads 1     (any other option goes to `wetbed run`)
#
# Outputs: runs/settle/ (the initial bed), runs/wet_1e-4/ (the run: .h5, .xdmf for
# ParaView, .summary.json), runs/wet_1e-4/plots/*.png and the film runs/wet_1e-4/plots/bed.mp4
# (a GIF without ffmpeg: scripts/deps.sh --viz installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
wetbed=build/release/wetbed
duration=1.0
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --full) duration=""; shift ;;
    --duration) duration="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done

# The settled bed, unless an earlier run of the same settle case completed.
if ! { grep -q '"status": "completed"' runs/settle/settle.summary.json 2>/dev/null &&
       "$wetbed" check cases/muller/settle.toml 2>/dev/null | cmp -s - runs/settle/settle.resolved.toml; }; then
  echo "== settling the Müller bed (cases/muller/settle.toml), once for every case"
  "$wetbed" run cases/muller/settle.toml "${args[@]}"
fi

set_duration=()
# A snapshot every 10 ms for the film (the case's 0.1 s for the full run).
[[ -n "$duration" ]] && set_duration=(--set "run.duration=$duration" --set "output.snapshot_interval=0.01")
echo "== the wet Müller bed, V* = 1e-4, U = 0.9 m/s (cases/muller/wet_1e-4.toml${duration:+, $duration s})"
"$wetbed" run cases/muller/wet_1e-4.toml "${set_duration[@]}" "${args[@]}"
echo "== report"
"$wetbed" report runs/wet_1e-4/wet_1e-4.h5
echo "== plots"
/usr/bin/python3 scripts/plot_paper.py runs/wet_1e-4/wet_1e-4.h5 -o runs/wet_1e-4/plots
echo "== film"
/usr/bin/python3 scripts/animate.py runs/wet_1e-4/wet_1e-4.h5 -o runs/wet_1e-4/plots/bed.mp4
