#!/bin/sh
# The eye-in-hand chain on a simulated arm: intrinsics from the station images, then hand-eye
# from the arm poses; the transform read back by wsm info; then a pose list that lacks an image.
# Usage: calibrate_hand_eye.sh WSM
set -u
wsm=$1
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$wsm" sim --calibration hand-eye --views 10 --out "$d/cal" -q || exit 1
"$wsm" calibrate camera "$d/cal" --pattern 9x6 --square 0.03 --out "$d/K.yaml" -q || exit 1
"$wsm" calibrate hand-eye "$d/cal" --arm-poses "$d/cal/arm_poses.txt" --camera "$d/K.yaml" --pattern 9x6 \
  --square 0.03 --out "$d/X.yaml" || exit 1
"$wsm" info "$d/X.yaml" || exit 1
grep -v view_003 "$d/cal/arm_poses.txt" > "$d/short.txt"
"$wsm" calibrate hand-eye "$d/cal" --arm-poses "$d/short.txt" --camera "$d/K.yaml" --pattern 9x6 --square 0.03 \
  --out "$d/Y.yaml"
echo "exit status $?"
