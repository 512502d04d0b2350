#!/usr/bin/env bash
# The downstream test: install gaitlab into a temporary prefix, build this folder's plugin
# project against the installed package only, run its unit tests with ctest, then find,
# describe, validate and run the plugin from a config through GAITLAB_PLUGIN_PATH, and read
# the run with the installed Python package (when the build has it).
# The worked example that docs/plugins.md shows is built the same way, from the page itself.
# Usage: downstream_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" >/dev/null
# One copy of GoogleTest in a plugin's test, its own: the kit is a static library, and no
# installed shared library carries gtest's symbols (Debian's gtest is static too).
if find "$work/prefix/lib" -name '*.so*' -type f -exec nm -D --defined-only {} + 2>/dev/null \
    | grep -q ' _ZN7testing'; then
  echo "downstream test: an installed shared library exports googletest's symbols" >&2
  exit 1
fi
# The example as installed (share/gaitlab/examples/plugin), copied out as a user would.
cp -r "$work/prefix/share/gaitlab/examples/plugin" "$work/example"
here_installed=$work/example
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$here_installed" -B "$work/ext" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  "${launcher[@]}" >/dev/null
cmake --build "$work/ext" -j2 >/dev/null
ctest --test-dir "$work/ext" --output-on-failure

gaitlab=$work/prefix/bin/gaitlab
export GAITLAB_PLUGIN_PATH=$work/ext/plugins
listing=$("$gaitlab" plugins)
echo "$listing"
grep -q "gait.tetrapod" <<<"$listing"
# The installed gaitlab finds its built-ins in the prefix, never in the build tree.
grep -q "$work/prefix/lib/gaitlab/plugins/gaitlab-gait-wave.so" <<<"$listing"
# (An `if`, not `! grep`: set -e does not stop on a negated command, so `! grep` never fails.)
if grep -q "$build/lib" <<<"$listing"; then
  echo "downstream test: the installed gaitlab lists plugins from the build tree $build/lib" >&2
  exit 1
fi
"$gaitlab" plugins describe gait.tetrapod | grep -q "cycle_time (real, s)  default: 1.5"

sed "s|@ROBOT@|$work/prefix/share/gaitlab/configs/robots/hexapod.yaml|" \
  "$here_installed/walk_tetrapod.yaml.in" >"$work/walk_tetrapod.yaml"
"$gaitlab" validate "$work/walk_tetrapod.yaml" | grep -q "type: gait.tetrapod"
"$gaitlab" run "$work/walk_tetrapod.yaml" --out "$work/run"
# It walked the 2 m: the trajectory analyser saw the centre of gravity arrive, upright.
grep -A3 '"analyser.trajectory"' "$work/run/summary.json" | grep -q '"arrived": true'
grep -q '"fell": false' "$work/run/summary.json"
grep -q '"type": "gait.tetrapod"' "$work/run/summary.json"
# The installed Python package, where the README says it is, finds the same plugins (the
# prefix's and the out-of-tree one) and reads the run just made.
site=$(find "$work/prefix" -path '*/site-packages/gaitlab/__init__.py' -printf '%h\n' | head -1)
if [[ -n $site ]]; then
  PYTHONPATH=$(dirname "$site") /usr/bin/python3 - "$work/run" "$work/prefix" <<'PY'
import sys
import gaitlab
run_folder, prefix = sys.argv[1:]
found = {p["type"]: p["file"] for p in gaitlab.plugins()}
assert found["gait.wave"].startswith(prefix), found["gait.wave"]
assert "gait.tetrapod" in found
assert gaitlab.load_run(run_folder).summary["analyser.trajectory"]["arrived"]
PY
  # The Python package's whole suite (tests/python) on the installed package and command line.
  GAITLAB_INSTALLED_PREFIX=$work/prefix PYTHONPATH=$(dirname "$site") GAITLAB_CLI=$gaitlab \
    GAITLAB_SOURCE_DIR=$2 GAITLAB_KERNEL_VALUES=$build/bin/gaitlab_kernel_values \
    GAITLAB_TEST_MODULES=$build/test_modules \
    /usr/bin/python3 -m pytest -q -p no:cacheprovider "$2/tests/python"
fi
# The worked example of docs/plugins.md, taken out of the page (each ```LANG file=PATH block
# is the file PATH): built against the prefix alone, its tests run, the robot walked with it.
docs=$work/docs_example
awk -v out="$docs" '
  /^```[a-z0-9]+ file=/ {
    sub(/^```[a-z0-9]+ file=/, ""); file = out "/" $0
    dir = file; sub(/\/[^\/]*$/, "", dir); system("mkdir -p \"" dir "\"")
    printf "" > file; ++files; next
  }
  /^```$/ { if (file != "") close(file); file = ""; next }
  file != "" { print > file }
  END { if (file != "") { print "unterminated block " file > "/dev/stderr"; exit 1 }
        print files " files" }
' "$2/docs/plugins.md"
cmake -S "$docs" -B "$docs/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  "${launcher[@]}" >/dev/null
cmake --build "$docs/build" -j2 >/dev/null
ctest --test-dir "$docs/build" --output-on-failure
GAITLAB_PLUGIN_PATH=$docs/build/plugins "$gaitlab" plugins describe controller.limited_servo \
  | grep -q "margin (real, rad)  default: 0.05"
GAITLAB_PLUGIN_PATH=$docs/build/plugins "$gaitlab" run "$docs/walk.yaml" --out "$work/docs_walk" \
  --no-plots --no-replay >/dev/null
/usr/bin/python3 - "$work/docs_walk" <<'PY'
import csv, json, sys
summary = json.load(open(sys.argv[1] + "/summary.json"))
assert summary["run"]["status"] == "arrived", summary["run"]
# A tripod stands on three feet or more (but where the robot is set down, at the start).
assert summary["analyser.feet_down"]["mean_feet_down"] > 3, summary["analyser.feet_down"]
assert "clamped_steps" in summary["controller.limited_servo"], summary.keys()
header = next(csv.reader(open(sys.argv[1] + "/timeseries.csv")))
assert "feet_down[count]" in header, header
print("docs example: walked", summary["analyser.trajectory"]["distance_travelled"], "m,",
      summary["analyser.feet_down"], summary["controller.limited_servo"])
PY
# `gaitlab new-plugin` for every kind: each project builds against the prefix alone and passes
# its own test, and the installed gaitlab loads and describes the module it made.
for kind in physics terrain gait controller analyser; do
  "$gaitlab" new-plugin "$kind" "probe_$kind" --out "$work/new_$kind" >/dev/null
  cmake -S "$work/new_$kind" -B "$work/new_$kind/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
    -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
  cmake --build "$work/new_$kind/build" -j2 >/dev/null
  ctest --test-dir "$work/new_$kind/build" --output-on-failure >/dev/null
  GAITLAB_PLUGIN_PATH=$work/new_$kind/build/plugins "$gaitlab" plugins describe "$kind.probe_$kind" \
    | grep -q "^$kind.probe_$kind 0.1.0 ($kind)"
  echo "new-plugin $kind: built, tested, described"
done
if "$gaitlab" new-plugin gait probe_gait --out "$work/new_gait" 2>"$work/refusal"; then
  echo "downstream test: new-plugin wrote into a project folder in use" >&2
  exit 1
fi
grep -q "exists and is not an empty folder" "$work/refusal"
echo "downstream test passed"
