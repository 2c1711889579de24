#!/bin/sh
# wsm calibrate camera on a simulated data set, the file read back by wsm info; then the same
# images with the wrong pattern size, which must fail naming the images. Usage: calibrate_camera.sh WSM
set -u
wsm=$1
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$wsm" sim --calibration camera --views 10 --out "$d/cal" -q || exit 1
"$wsm" calibrate camera "$d/cal" --pattern 9x6 --square 0.03 --out "$d/K.yaml" --json || exit 1
"$wsm" info "$d/K.yaml" || exit 1
"$wsm" calibrate camera "$d/cal" --pattern 7x5 --square 0.03 --out "$d/bad.yaml"
echo "exit status $?"
