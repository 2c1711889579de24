#!/bin/sh
# wsm model with an eye-in-hand camera: arm poses x hand-eye calibration as the views' start.
# The simulator's camera poses serve as the gripper poses with an identity hand-eye transform,
# so the model must come out at the true camera poses; then a pose list of the wrong length must
# be refused. Usage: model_arm_poses.sh WSM
set -u
wsm=$1
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$wsm" sim --out "$d/scene" --views 2 --objects 1 --clutter 1 --seed 5 -q || exit 1
for v in "$d"/scene/view_*; do
  printf '%s %s\n' "$(basename "$v")" "$(tr '\n' ' ' < "$v/pose.txt")"
done > "$d/arm.txt"
cat > "$d/X.yaml" <<'YAML'
%YAML:1.0
---
parent_frame: gripper
child_frame: camera
T: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ]
YAML
"$wsm" model "$d/scene" --arm-poses "$d/arm.txt" --hand-eye "$d/X.yaml" --no-plan --json || exit 1
head -n 1 "$d/arm.txt" > "$d/short.txt"
"$wsm" model "$d/scene" --arm-poses "$d/short.txt" --hand-eye "$d/X.yaml" --no-plan
echo "exit status $?"
