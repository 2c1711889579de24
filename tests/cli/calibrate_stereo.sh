#!/bin/sh
# wsm calibrate stereo on a simulated unrectified rig, then dense stereo on one of its raw pairs
# through the calibrated rig (wsm stereo --rig). Usage: calibrate_stereo.sh WSM
set -u
wsm=$1
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$wsm" sim --calibration stereo --views 10 --out "$d/cal" -q || exit 1
"$wsm" calibrate stereo "$d/cal" --pattern 9x6 --square 0.03 --out "$d/rig.yaml" -q || exit 1
"$wsm" info "$d/rig.yaml" || exit 1
"$wsm" stereo "$d/cal/left_000.png" "$d/cal/right_000.png" --rig "$d/rig.yaml" --min-depth 0.3 --max-depth 3 --json
