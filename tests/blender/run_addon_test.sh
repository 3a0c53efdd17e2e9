#!/bin/sh
# Runs tests/blender/addon_test.py in headless Blender with a user folder of its own (the add-on is installed
# there, never into the user's Blender), or exits 77 (skipped) where Blender is not installed. With --window,
# ui_test.py in Blender's interface on a virtual X display (xvfb-run; skipped without it).
#   run_addon_test.sh [--window] ZIP VOCALIP WAV TXT [TEST ...]
command -v blender >/dev/null || {
  echo "skipped: Blender is not installed (Debian: apt-get install blender, or VOCALIP_WITH_BLENDER=1 scripts/setup.sh)"
  exit 77
}
home=$(mktemp -d) || exit 1
export BLENDER_USER_CONFIG="$home/config" BLENDER_USER_SCRIPTS="$home/scripts" BLENDER_USER_DATAFILES="$home/data"
if [ "$1" = --window ]; then
  shift
  command -v xvfb-run >/dev/null || { rm -rf "$home"; echo "skipped: xvfb-run is not installed (Debian: xvfb)"; exit 77; }
  xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup --python "$(dirname "$0")/ui_test.py" -- "$@"
else
  blender -b --factory-startup --python-exit-code 1 --python "$(dirname "$0")/addon_test.py" -- "$@"
fi
code=$?
rm -rf "$home"
exit $code
