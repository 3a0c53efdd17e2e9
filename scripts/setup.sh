#!/usr/bin/env bash
# Installs every Debian package vocalip needs on a fresh machine, then configures and builds.
#   scripts/setup.sh            install + build (Release)
#   VOCALIP_SKIP_APT=1 ...      build only (packages already there)
#   VOCALIP_WITH_BLENDER=1 ...  also Debian's Blender (and Xvfb), for the add-on's tests (several hundred MB; CI sets it)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libgtest-dev libgmock-dev libbenchmark-dev
  libsndfile1-dev libsamplerate0-dev
  libpocketsphinx-dev libsphinxbase-dev pocketsphinx-en-us pocketsphinx-testdata
  libespeak-ng-dev espeak-ng-data espeak-ng
  libmecab-dev mecab-utils open-jtalk-mecab-naist-jdic open-jtalk
  libcli11-dev nlohmann-json3-dev libeigen3-dev
  hts-voice-nitech-jp-atr503-m001
  sox time python3
  libavformat-dev libavcodec-dev libswscale-dev libswresample-dev libavutil-dev ffmpeg
  libdlib-dev libdlib-data
  libcairo2-dev fonts-ipafont-gothic
  libtinygltf-dev libcpp-httplib-dev
  liblo-dev liblo-tools
  chromium
)
if [ "${VOCALIP_WITH_BLENDER:-0}" = 1 ]; then packages+=(blender xvfb xauth); fi

if [ "${VOCALIP_SKIP_APT:-0}" != 1 ]; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  # Open JTalk's voice (hts-voice-nitech-jp-atr503-m001) is in Debian's contrib section.
  if [ -f /etc/apt/sources.list.d/debian.sources ] && ! grep -q contrib /etc/apt/sources.list.d/debian.sources; then
    $sudo sed -i 's/^Components: main$/Components: main contrib/' /etc/apt/sources.list.d/debian.sources
  fi
  if [ -f /etc/apt/sources.list ] && grep -qE '^deb .* main' /etc/apt/sources.list && ! grep -q contrib /etc/apt/sources.list; then
    $sudo sed -i -E '/^deb / s/ main( |$)/ main contrib\1/' /etc/apt/sources.list
  fi
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
  # Node.js comes with the machine (20+, which Vite needs); Debian's is a fallback only where there is none.
  command -v npm >/dev/null || $sudo apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
fi

# The web viewer and the browser-side readers of the tests: three.js, three-vrm, Vite, Playwright (which drives
# Debian's Chromium: it never downloads a browser). Versions are pinned by web/package-lock.json.
(cd web && npm ci --no-audit --no-fund --loglevel=error >/dev/null)

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
