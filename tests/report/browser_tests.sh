#!/usr/bin/env bash
# Builds reports with the flatflight CLI and opens them in headless Chromium
# (browser_check.mjs). One case per ctest test:
#   browser_tests.sh CASE FLATFLIGHT NODE_MODULES SOURCE_DIR WORK_DIR
# CASE: fly (each bundled waypoint scenario), plan, basin, run (a synthetic 4-vehicle run
# with phases, contacts, obstacles, a window and criteria), large (a synthetic 10-minute,
# 4-vehicle run at 100 Hz: it opens and draws; its opening time is a benchmark, bench/run,
# which sets FLATFLIGHT_REPORT_OPEN_LIMIT_MS). Exit 77 (skipped) without node or Chromium.
set -euo pipefail
case_name=$1 cli=$2 modules=$3 src=$4 work=$5/$1
if ! command -v node >/dev/null; then
  echo "skipped: node not found (scripts/setup installs nodejs, npm and chromium)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
check() { node "$src/tests/report/browser_check.mjs" --modules "$modules" --shots "$work/shots" "$@"; }
# fly exits 3 when the trajectory is beyond the vehicle's limits; the report is written anyway.
fly() { "$cli" fly "$@" >/dev/null || [ $? -eq 3 ]; }
case "$case_name" in
  fly)
    reports=()
    for s in "$src"/scenarios/waypoints/*.yaml "$src"/scenarios/waypoints/*.csv; do
      name=$(basename "${s%.*}")
      fly "$s" --out "$work/$name"
      reports+=("fly-$name=$work/$name/report.html")
    done
    check "${reports[@]}"
    ;;
  plan)
    mkdir -p "$work/window" "$work/survey"
    "$cli" plan "$src/scenarios/waypoints/window.yaml" --out "$work/window/trajectory.json" >/dev/null
    "$cli" plan "$src/scenarios/waypoints/survey.yaml" --out "$work/survey/survey.csv" >/dev/null
    check "plan-window=$work/window/report.html" "plan-survey=$work/survey/report.html"
    ;;
  basin)
    "$cli" basin --vehicle crazyflie --controller geometric --trials 600 --seed 3 --out "$work/geometric" >/dev/null
    check "basin=$work/geometric/report.html"
    ;;
  run)
    node "$src/tests/report/synthetic_run.mjs" "$work/run" --vehicles 4 --duration 30 >/dev/null
    "$cli" report "$work/run" >/dev/null
    check "run=$work/run/report.html"
    ;;
  large)
    node "$src/tests/report/synthetic_run.mjs" "$work/run" --vehicles 4 --duration 600 --rate 100 >/dev/null
    "$cli" report "$work/run" >/dev/null
    ls -l "$work/run/report.html"
    check --limit-ms "${FLATFLIGHT_REPORT_OPEN_LIMIT_MS:-0}" --tries "${FLATFLIGHT_REPORT_OPEN_TRIES:-2}" "large=$work/run/report.html"
    ;;
  *)
    echo "unknown case $case_name" >&2
    exit 2
    ;;
esac
