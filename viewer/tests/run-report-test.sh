#!/usr/bin/env bash
# ctest viewer_report: exports a demo workspace with `wsm demo --out DIR --quiet`, then runs the
# browser test of its report (report.test.mjs: wsm view DIR, chromium through playwright-core).
# Usage: run-report-test.sh WSM   Exit status: 0 passed, 1 failed, 77 skipped (no chromium,
# no node or no playwright-core: the test says which).
set -euo pipefail
wsm=${1:?usage: run-report-test.sh WSM}
here=$(cd "$(dirname "$0")" && pwd)
command -v node >/dev/null || { echo "SKIP: node is missing (apt-get install nodejs npm; scripts/install-deps does)"; exit 77; }
[[ -x ${WSM_CHROMIUM:-/usr/bin/chromium} ]] || { echo "SKIP: ${WSM_CHROMIUM:-/usr/bin/chromium} is missing (apt-get install chromium; scripts/install-deps does)"; exit 77; }
[[ -d "$here/../node_modules/playwright-core" ]] || { echo "SKIP: viewer/node_modules/playwright-core is missing (run npm ci in viewer/; scripts/install-deps does)"; exit 77; }
"$wsm" demo --help >/dev/null 2>&1 || { echo "SKIP: $wsm has no demo command (yet)"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# A demo whose plan fails still writes its report (and exits 1): the report is what is tested here.
if ! "$wsm" demo --out "$out" --quiet; then
  [[ -f "$out/report.html" ]] || { echo "FAILED: $wsm demo --out $out wrote no report.html"; exit 1; }
  echo "note: $wsm demo exited non-zero; testing the report it wrote"
fi
node "$here/report.test.mjs" "$out" "$wsm"
