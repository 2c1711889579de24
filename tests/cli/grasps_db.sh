#!/bin/sh
# wsm grasps on a database entry: the catalog's cereal box has planned grasps stored with it
# (wsm db build plans them), listed as they are, in force closure; an object that is not in the
# database and a call without an object are refused. Usage: grasps_db.sh WSM CATALOG_DB
set -u
wsm=$1
db=$2
"$wsm" grasps --db "$db" --model cereal_box_0 --json --top 2 || exit 1
"$wsm" grasps --db "$db" --model no_such_box
echo "exit status $?"
"$wsm" grasps
echo "exit status $?"
