#!/bin/sh
# The development inputs of the voice-only recognition confidence (bench/run_recognition_confidence.sh): real English
# and Japanese speech of ../shared/data (development folders only: never grid-eval or ja-eval) and Debian's
# pocketsphinx-testdata, Open JTalk and espeak-ng speech, music and noise made with sox, and GRID at 8 kHz. Writes the
# audio under DIR and DIR/inputs.tsv: class, language spoken (en, ja, other, none), path. Deterministic (sox -R).
#
#   bench/make_confidence_inputs.sh DIR [GRID_PER_SPEAKER]
set -eu
out=${1:?usage: $0 DIR [GRID_PER_SPEAKER]}
per_speaker=${2:-100000}
repo=$(cd "$(dirname "$0")/.." && pwd)
shared=${VOCALIP_SHARED_DATA:-$repo/../shared/data}
mkdir -p "$out/made"
list=$out/inputs.tsv
: >"$list"
add() { printf '%s\t%s\t%s\n' "$1" "$2" "$3" >>"$list"; }
sox_made() {  # NAME CLASS SOX-ARGUMENTS...: sox -n ... into made/NAME.wav
  name=$1 class=$2
  shift 2
  sox -R -n -r 16000 -c 1 -b 16 "$out/made/$name.wav" "$@"
  add "$class" none "$out/made/$name.wav"
}

# Real English speech: every GRID training speaker's first recordings, ARCTIC, emuR, MOCHA, LibriVox and an4.
for speaker in s1 s2 s3 s5 s26 s31; do
  ls "$shared/grid/$speaker/audio/"*.flac | sort | head -n "$per_speaker" | while read -r f; do add english-speech en "$f"; done
done
for f in "$shared"/cmu-arctic/*.wav "$shared"/emuR-ae-andosl/wav/*.wav "$shared"/mocha-timit-fsew0_001/*.wav \
  /usr/share/pocketsphinx/test/data/librivox/*.wav /usr/share/pocketsphinx/test/data/cards/*.wav; do
  [ -f "$f" ] && add english-speech en "$f"
done
if [ -f /usr/share/pocketsphinx/test/data/goforward.raw ]; then
  sox -R -t raw -r 16000 -e signed -b 16 -c 1 /usr/share/pocketsphinx/test/data/goforward.raw "$out/made/goforward.wav"
  add english-speech en "$out/made/goforward.wav"
fi

# Real Japanese speech.
find "$shared/ja-speech" -name '*.flac' | sort | while read -r f; do add japanese-speech ja "$f"; done
[ -f "$shared/julius-segkit-sample-ja/sample.wav" ] && add japanese-speech ja "$shared/julius-segkit-sample-ja/sample.wav"

# Synthetic speech: Open JTalk and espeak-ng Japanese, espeak-ng English, German, French, Spanish.
i=0
while read -r text; do
  i=$((i + 1))
  printf '%s\n' "$text" >"$out/made/ojt$i.txt"
  open_jtalk -x /var/lib/mecab/dic/open-jtalk/naist-jdic \
    -m /usr/share/hts-voice/nitech-jp-atr503-m001/nitech_jp_atr503_m001.htsvoice -ow "$out/made/ojt$i.wav" "$out/made/ojt$i.txt"
  add japanese-synthetic ja "$out/made/ojt$i.wav"
done <<'EOF'
こんにちは。きょうはいいてんきですね。
あしたの朝、駅の前で友達と会う約束をしています。
この本はとても面白かったので、もう一度読みたいと思います。
電車が遅れたので、会議に少し遅刻してしまいました。
山の上から見た景色は、言葉にできないほど美しかった。
EOF
i=0
while read -r text; do  # espeak-ng reads kana, not kanji
  i=$((i + 1))
  espeak-ng -v ja -s 150 -w "$out/made/espeak_ja$i.wav" "$text"
  add japanese-synthetic ja "$out/made/espeak_ja$i.wav"
done <<'EOF'
こんにちは。きょうはいいてんきですね。
あしたのあさ、えきのまえでともだちとあうやくそくをしています。
このほんはとてもおもしろかったので、もういちどよみたいとおもいます。
でんしゃがおくれたので、かいぎにすこしちこくしてしまいました。
EOF
i=0
while read -r voice text; do
  i=$((i + 1))
  class=other-language-speech lang=other
  [ "$voice" = en ] && class=english-synthetic lang=en
  espeak-ng -v "$voice" -s 150 -w "$out/made/espeak_$voice$i.wav" "$text"
  add "$class" "$lang" "$out/made/espeak_$voice$i.wav"
done <<'EOF'
en Hello there, how are you doing today? I hope the weather is fine where you are.
en Please put the red box on the table by the window before you leave.
en The quick brown fox jumps over the lazy dog near the river bank.
de Guten Tag, wie geht es Ihnen heute? Das Wetter ist sehr schön.
fr Bonjour, comment allez-vous aujourd'hui? Il fait très beau dehors.
es Buenos días, ¿cómo está usted hoy? Hace muy buen tiempo afuera.
EOF

# Telephone: GRID training speech at 8 kHz.
for speaker in s1 s2 s3; do
  f=$(ls "$shared/grid/$speaker/audio/"*.flac | sort | head -n 1)
  sox -R "$f" -r 8000 "$out/made/telephone_$speaker.wav"
  add telephone-speech en "$out/made/telephone_$speaker.wav"
done

# Music: chords, melodies with harmonics, drums of noise bursts, sung vowel-like tones, and mixes.
sox_made chords_pluck music synth 1 pluck C3 pluck E4 pluck G4 : synth 1 pluck F3 pluck A4 pluck C5 : synth 1 pluck G3 pluck B4 pluck D5 : synth 1 pluck C3 pluck E4 pluck G4
sox_made chords_organ music synth 1.5 sine A3 sine C4 sine E4 sine A4 : synth 1.5 sine D3 sine F4 sine A4 : synth 1.5 sine E3 sine G4 sine B4 vol 0.5
sox_made chords_square music synth 1 square C4 square E4 square G4 : synth 1 square A3 square C4 square E4 : synth 1 square F3 square A3 square C4 : synth 1 square G3 square B3 square D4 vol 0.3
melody() {  # NAME WAVE NOTE...: 0.3 s notes of one waveform, with their harmonics
  name=$1 wave=$2
  shift 2
  args=""
  for note in "$@"; do args="$args synth 0.3 $wave $note fade 0.01 0.3 0.05 :"; done
  # shellcheck disable=SC2086
  sox_made "$name" music ${args%:} vol 0.5
}
melody melody_saw sawtooth C4 D4 E4 F4 G4 A4 B4 C5 B4 A4 G4 F4 E4 D4 C4
melody melody_square square E4 D4 C4 D4 E4 E4 E4 D4 D4 D4 E4 G4 G4 E4 D4 C4
melody melody_triangle triangle G4 E4 E4 F4 D4 D4 C4 D4 E4 F4 G4 G4 G4
melody melody_pluck pluck A3 C4 E4 A4 G4 E4 C4 E4 F3 A3 C4 F4 E4 C4 A3 C4
sox_made drums music synth 0.05 whitenoise fade 0 0.05 0.04 pad 0 0.2 : synth 0.12 brownnoise fade 0 0.12 0.1 pad 0 0.13 : synth 0.05 whitenoise fade 0 0.05 0.04 pad 0 0.2 : synth 0.12 brownnoise fade 0 0.12 0.1 pad 0 0.13 : synth 0.05 whitenoise fade 0 0.05 0.04 pad 0 0.2 : synth 0.12 brownnoise fade 0 0.12 0.1 pad 0 0.13 : synth 0.05 whitenoise fade 0 0.05 0.04 pad 0 0.2 : synth 0.12 brownnoise fade 0 0.12 0.1 pad 0 0.13 repeat 4
sox_made drums_kick music synth 0.15 sine 120-40 fade 0 0.15 0.12 pad 0 0.1 : synth 0.05 pinknoise fade 0 0.05 0.04 pad 0 0.2 repeat 11
sox_made sung_a music synth 3 sawtooth 150 equalizer 750 2q +18 equalizer 1200 2q +12 lowpass 3500 vol 0.8
sox_made sung_o music synth 3 sawtooth 220 equalizer 450 2q +18 equalizer 850 2q +12 lowpass 3000 vol 0.8
sox_made sung_i music synth 3 square 260 equalizer 300 2q +18 equalizer 2300 2q +12 lowpass 3500 vol 0.6
sox_made sung_glide music synth 4 sawtooth 180-260 equalizer 700 2q +18 equalizer 1100 2q +12 lowpass 3500 vol 0.8
sox_made sung_tune music synth 0.6 sawtooth 196 : synth 0.6 sawtooth 220 : synth 0.6 sawtooth 247 : synth 0.6 sawtooth 262 : synth 1.2 sawtooth 294 equalizer 700 2q +18 equalizer 1150 2q +12 lowpass 3500 vol 0.8
sox_made tremolo_organ music synth 4 sine 220 sine 330 sine 440 sine 660 tremolo 5 60 vol 0.4
sox -R -m "$out/made/melody_saw.wav" "$out/made/drums.wav" "$out/made/band1.wav"
add music none "$out/made/band1.wav"
sox -R -m "$out/made/chords_pluck.wav" "$out/made/drums_kick.wav" "$out/made/band2.wav"
add music none "$out/made/band2.wav"
sox -R -m "$out/made/melody_square.wav" "$out/made/chords_organ.wav" "$out/made/band3.wav"
add music none "$out/made/band3.wav"

# Noise: quiet to loud white, pink and brown.
for colour in white pink brown; do
  for vol in 0.01 0.1 0.3 0.6; do sox_made "${colour}_$vol" noise synth 4 "${colour}noise" vol "$vol"; done
done
echo "$(wc -l <"$list") inputs in $list" >&2
