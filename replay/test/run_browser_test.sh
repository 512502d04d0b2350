#!/usr/bin/env bash
# ctest's replay_browser: a real run (the chapter's ripple walk on rough ground, 10 s, in ODE),
# its replay.html, a two-run page and a page of a robot drawn from its URDF's visuals, checked in
# headless Chromium by replay_test.mjs; then the
# page's size for a 60 s run recorded at 50 Hz on a 256 x 256 terrain, which must stay under 5 MB.
#   replay/test/run_browser_test.sh GAITLAB_BINARY WORK_FOLDER
# GAITLAB_REPLAY_SCREENSHOT=FILE.png also saves the page's picture there.
set -euo pipefail
gaitlab=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
command -v node >/dev/null || { echo "replay_browser: node is not installed (tools/setup)" >&2; exit 1; }
[[ -d $root/replay/node_modules/playwright-core ]] || {
  echo "replay_browser: replay/node_modules/playwright-core is missing (tools/setup installs it)" >&2
  exit 1
}
[[ -x ${CHROMIUM:-/usr/bin/chromium} ]] || { echo "replay_browser: no ${CHROMIUM:-/usr/bin/chromium} (tools/setup --test)" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
"$gaitlab" run "$root/configs/seed/test3_rough_ripple.yaml" --set task.duration=10 --no-plots \
  --out "$work/run" --log-level warn
[[ -f $work/run/replay.html ]] || { echo "replay_browser: the run wrote no replay.html" >&2; exit 1; }
"$gaitlab" replay "$work/run" "$work/run" --out "$work/two.html" --log-level warn
"$gaitlab" run "$root/configs/examples/walk_kinematic.yaml" \
  --set robot="$root/tests/robots/quadruped_visuals.urdf" --set gait.type=gait.trot \
  --set task.duration=3 --no-plots --out "$work/visuals" --log-level warn
TWO_RUN_PAGE="$work/two.html" VISUALS_PAGE="$work/visuals/replay.html" \
  node "$here/replay_test.mjs" "$work/run" ${GAITLAB_REPLAY_SCREENSHOT:-}

"$gaitlab" run "$root/configs/seed/test3_rough_ripple.yaml" --set terrain.params.size=5.1 \
  --set task.duration=60 --set output.record_rate=50 --set 'task.waypoints=[[-2.2,0],[2.2,0]]' \
  --no-plots --out "$work/long" --log-level warn
grep -q '"cells":\[256,256\]' "$work/long/replay.html" || { echo "FAIL the long run's terrain is not 256 x 256" >&2; exit 1; }
bytes=$(stat -c %s "$work/long/replay.html")
if ((bytes >= 5000000)); then
  echo "FAIL a 60 s run at 50 Hz on 256 x 256 cells: replay.html is $bytes bytes, not under 5 MB" >&2
  exit 1
fi
echo "ok   a 60 s run at 50 Hz on 256 x 256 cells: replay.html is $bytes bytes, under 5 MB"
