#!/bin/sh
# wsm grasps on the clusters of a real table scene (PCL's mug on a table, stereo): every cluster
# gets an upright bounding volume, the mug (cluster 0) first; a cluster index past the last is
# refused with the count. Skips (77) without the shared data. Usage: grasps_clusters.sh WSM DATA
set -u
wsm=$1
scene="$2/pcl_table_scenes/table_scene_mug_stereo_textured.pcd"
test -f "$scene" || { echo "shared data absent: $scene"; exit 77; }
"$wsm" grasps "$scene" --cluster all --json --top 1 || exit 1
"$wsm" grasps "$scene" --cluster 99
echo "exit status $?"
