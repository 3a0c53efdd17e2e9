#!/usr/bin/env python3
"""Lips against EMA-measured lips of speech that is not GRID's (issue 11): MOCHA-TIMIT fsew0_001, a British woman
reading "This was easy for us." (../shared/data/mocha-timit-fsew0_001; one utterance, research licence: read here,
never copied). The reference is the lip aperture of the EMA coils (upper lip y - lower lip y, 500 Hz); each build's
`vocalip animate` lip height (the estimated trajectory at 30 fps) is scored by Pearson r on the speech frames (from
the first label that is not silence to the last, 0.25-1.77 s) and on the whole clip, with the transcript and without;
and live, `vocalip stream` without text (the audio as 16 kHz s16le PCM by sox; the height of its frames).

  bench/mocha_lips.py VOCALIP [VOCALIP...]   (several builds side by side: old against new)
"""
import bisect
import csv
import json
import os
import subprocess
import sys
import tempfile

DATA = os.path.join(os.environ.get("VOCALIP_SHARED_DATA", os.path.join(os.path.dirname(__file__), "../../shared/data")),
                    "mocha-timit-fsew0_001")
TEXT = "This was easy for us."
SPEECH = (0.25, 1.77)  # the labels' first and last non-silence (fsew0_001.lab)


def reference():
    rows = [r for r in csv.reader(open(os.path.join(DATA, "fsew0_001_lips_DERIVED.csv")))
            if r and not r[0].startswith("#") and r[0] != "time_s"]
    return [float(r[0]) for r in rows], [float(r[7]) for r in rows]


def at(times, values, t):
    i = min(max(bisect.bisect_left(times, t), 1), len(times) - 1)
    a = (t - times[i - 1]) / (times[i] - times[i - 1])
    return values[i - 1] * (1 - a) + values[i] * a


def pearson(a, b):
    ma, mb = sum(a) / len(a), sum(b) / len(b)
    num = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    return num / (sum((x - ma) ** 2 for x in a) * sum((y - mb) ** 2 for y in b)) ** 0.5


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: mocha_lips.py VOCALIP [VOCALIP...]")
    if not os.path.isdir(DATA):
        sys.exit(f"mocha_lips.py: no MOCHA data at {DATA}; set VOCALIP_SHARED_DATA")
    times, aperture = reference()
    wav = os.path.join(DATA, "fsew0_001.wav")
    print("| build | input | r height, speech | r height, whole clip |\n|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for binary in sys.argv[1:]:
            for label, extra in (("with the transcript", ["--text", TEXT]), ("voice only", [])):
                out = os.path.join(tmp, "lips.json")
                subprocess.run([binary, "animate", wav, *extra, "-q", "-o", out], check=True)
                doc = json.load(open(out))
                height = doc["lip"]["height"]
                frame_times = [i / doc["fps"] for i in range(len(height))]
                report(binary, label, frame_times, height, times, aperture)
            pcm = subprocess.run(["sox", wav, "-t", "raw", "-r", "16000", "-c", "1", "-e", "signed", "-b", "16", "-"],
                                 check=True, capture_output=True).stdout
            lines = subprocess.run([binary, "stream"], input=pcm, check=True, capture_output=True).stdout.splitlines()
            frames = [json.loads(line) for line in lines if line.strip()]
            report(binary, "voice only, live (stream)", [f["t"] for f in frames], [f["height"] for f in frames], times,
                   aperture)


def report(binary, label, frame_times, height, times, aperture):
    ref = [at(times, aperture, t) for t in frame_times]
    speech = [i for i, t in enumerate(frame_times) if SPEECH[0] <= t <= SPEECH[1]]
    r_speech = pearson([height[i] for i in speech], [ref[i] for i in speech])
    print(f"| {binary} | {label} | {r_speech:.3f} | {pearson(height, ref):.3f} |")


if __name__ == "__main__":
    main()
