#!/bin/sh
# Runs tests/blender/addon_test.py in headless Blender with a user folder of its own (the add-on is installed
# there, never into the user's Blender), or exits 77 (skipped) where Blender is not installed.
#   run_addon_test.sh ZIP VOCALIP WAV TXT [TEST ...]
command -v blender >/dev/null || {
  echo "skipped: Blender is not installed (Debian: apt-get install blender, or VOCALIP_WITH_BLENDER=1 scripts/setup.sh)"
  exit 77
}
home=$(mktemp -d) || exit 1
trap 'rm -rf "$home"' EXIT
export BLENDER_USER_CONFIG="$home/config" BLENDER_USER_SCRIPTS="$home/scripts" BLENDER_USER_DATAFILES="$home/data"
exec blender -b --factory-startup --python-exit-code 1 --python "$(dirname "$0")/addon_test.py" -- "$@"
