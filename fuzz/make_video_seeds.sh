#!/bin/sh
# Seeds of video_fuzzer, made from the project's own preview of the bundled example (vocalip render), small and
# short, in the containers and codecs people record in: H.264/AAC MP4, MPEG-1 program stream (as GRID), VP8/Vorbis
# WebM, MJPEG AVI without audio.
#   fuzz/make_video_seeds.sh build/vocalip build/examples/hello.wav examples/hello.txt fuzz/corpus/video_fuzzer
set -eu
vocalip=$1 audio=$2 text=$3 out=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$vocalip" render "$audio" --text-file "$text" --size 96x72 --fps 10 --no-strip -q -o "$tmp/preview.mp4"
mkdir -p "$out"
ff() { ffmpeg -v error -y -i "$tmp/preview.mp4" -t 1.5 "$@"; }
ff -c:v libx264 -preset veryslow -crf 40 -c:a aac -b:a 16k -ac 1 -ar 16000 "$out/preview_h264_aac.mp4"
ff -r 25 -c:v mpeg1video -q:v 20 -c:a mp2 -b:a 32k -ac 1 -ar 32000 -f mpeg "$out/preview_mpeg1.mpg"
ff -c:v libvpx -b:v 20k -c:a libvorbis -ac 1 -ar 16000 "$out/preview_vp8_vorbis.webm"
ff -an -c:v mjpeg -q:v 20 "$out/preview_mjpeg_noaudio.avi"
