#!/bin/sh
# Depth-to-colour extrinsics on a simulated TOF + colour pair: each camera's intrinsics from its
# own images, then the extrinsics from the depth-lifted corners; the depth registered into the
# colour camera with them; then a transform file that does not exist. Usage: calibrate_depth_color.sh WSM
set -u
wsm=$1
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$wsm" sim --calibration depth-color --views 10 --out "$d/cal" -q || exit 1
"$wsm" calibrate camera "$d"/cal/color_*.png --pattern 9x6 --square 0.03 --out "$d/color.yaml" -q || exit 1
"$wsm" calibrate camera "$d"/cal/ir_*.png --pattern 9x6 --square 0.03 --out "$d/depth.yaml" -q || exit 1
"$wsm" calibrate depth-color "$d/cal" --color-camera "$d/color.yaml" --depth-camera "$d/depth.yaml" --pattern 9x6 \
  --square 0.03 --out "$d/T.yaml" || exit 1
"$wsm" info "$d/T.yaml" || exit 1
"$wsm" depth register "$d/cal/depth_000.png" --depth-camera "$d/depth.yaml" --color-camera "$d/color.yaml" \
  --extrinsics "$d/T.yaml" --out "$d/registered.png" || exit 1
"$wsm" depth register "$d/cal/depth_000.png" --depth-camera "$d/depth.yaml" --color-camera "$d/color.yaml" \
  --extrinsics "$d/X.yaml" --out "$d/registered.png"
echo "exit status $?"
