#!/usr/bin/env python3
"""What each English consonant does to measured lips, against the lip group data/phones/en.tsv gives it: evidence for
the phone table's groups (English r was coronal until this showed it rounding the lips as w does).

For every consonant standing alone between two vowels in the GRID training split (../shared/data/grid, or
$VOCALIP_SHARED_DATA; s1's held-out sentences and grid-eval are not read), the lips at the consonant's middle less the
mean of the two vowels' middles, in mouth width and inner lip height over the interocular distance, each z-scored on
its utterance. A rounded consonant narrows the mouth (width well below 0), a closure or a lip-to-teeth consonant
closes it (height well below 0), a coronal or velar one leaves the lips to the vowels (both near 0). Phones are
forced-aligned by the build given (`vocalip align --text`), its labels kept in CACHE (default
/tmp/vocalip-consonant-lips) for the next run.

A second table: the measured height around the middle of every aligned p/b/m (z-scored per utterance, the lip frames
binned by their offset to 10 ms): where the lips are shut relative to the phone, which is where the rig's closure is
put (kClosureLeadSeconds in src/synth/bilabial_closure.h).

  bench/consonant_lips.py VOCALIP [CACHE]
"""
import csv
import json
import os
import statistics
import subprocess
import sys
from collections import defaultdict

DATA = os.environ.get("VOCALIP_SHARED_DATA", os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../shared/data"))
HERE = os.path.dirname(os.path.abspath(__file__))
HELD_OUT_EVERY = 10  # s1's every 10th id (sorted) is a validation sentence (training/grid_corpus.h)
MIN_INSTANCES = 15


def phone_table():
    groups, vowels = {}, set()
    with open(os.path.join(HERE, "../data/phones/en.tsv")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            phone, group = line.split("\t")[:2]
            groups[phone] = group
            if group in ("a", "i", "u", "e", "o"):
                vowels.add(phone)
    return groups, vowels


def training_utterances():
    by_speaker = defaultdict(list)
    with open(os.path.join(DATA, "grid", "manifest.tsv")) as f:
        for row in csv.DictReader(f, delimiter="\t"):
            by_speaker[row["speaker"]].append((row["id"], row["transcript"]))
    for speaker, rows in sorted(by_speaker.items()):
        for i, (uid, transcript) in enumerate(sorted(rows)):
            if speaker == "s1" and i % HELD_OUT_EVERY == HELD_OUT_EVERY - 1:
                continue
            yield speaker, uid, transcript


def aligned(vocalip, cache, speaker, uid, transcript):
    path = os.path.join(cache, f"{speaker}_{uid}.json")
    if not os.path.exists(path):
        audio = os.path.join(DATA, "grid", speaker, "audio", uid + ".flac")
        result = subprocess.run([vocalip, "align", audio, "--text", transcript, "-q", "-o", path], capture_output=True,
                                text=True)
        if result.returncode != 0:
            sys.exit(f"consonant_lips: aligning {audio} failed: {result.stderr.strip()}")
    with open(path) as f:
        return json.load(f)["phonemes"]


def lips(speaker, uid):
    with open(os.path.join(DATA, "grid", speaker, "lips", uid + ".csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["face_ok"] == "1"]
    if len(rows) < 10:
        return None
    times = [float(r["time_s"]) for r in rows]
    columns = []
    for name in ("mouth_width", "inner_height"):
        values = [float(r[name]) / float(r["interocular"]) for r in rows]
        mean, spread = statistics.mean(values), statistics.pstdev(values) or 1.0
        columns.append([(v - mean) / spread for v in values])

    def at(t):
        k = min(range(len(times)), key=lambda i: abs(times[i] - t))
        return columns[0][k], columns[1][k]

    def frames():
        return zip(times, columns[1])

    at.frames = frames
    return at


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    vocalip, cache = sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "/tmp/vocalip-consonant-lips"
    os.makedirs(cache, exist_ok=True)
    groups, vowels = phone_table()
    found = defaultdict(list)  # phone -> [(width, height, speaker)]
    around_bilabials = defaultdict(list)  # offset from the p/b/m's middle, ms -> heights
    for speaker, uid, transcript in training_utterances():
        at = lips(speaker, uid)
        if at is None:
            continue
        segments = aligned(vocalip, cache, speaker, uid, transcript)
        middle = [(s["start"] + s["end"]) / 2 for s in segments]
        for i, s in enumerate(segments):
            if s["group"] == "bilabial":
                for t, h in at.frames():
                    offset = round((t - middle[i]) * 100) * 10
                    if abs(offset) <= 100:
                        around_bilabials[offset].append(h)
        for i in range(1, len(segments) - 1):
            phone = segments[i]["phone"]
            if phone in vowels or phone == "sil":
                continue
            if segments[i - 1]["phone"] not in vowels or segments[i + 1]["phone"] not in vowels:
                continue
            (w, h), (wl, hl), (wr, hr) = at(middle[i]), at(middle[i - 1]), at(middle[i + 1])
            found[phone].append((w - (wl + wr) / 2, h - (hl + hr) / 2, speaker))
    print("| consonant | lip group (en.tsv) | between two vowels | speakers | width less the vowels' | height less the vowels' |")
    print("|---|---|---|---|---|---|")
    for phone, rows in sorted(found.items(), key=lambda item: (groups.get(item[0], ""), item[0])):
        if len(rows) < MIN_INSTANCES:
            continue
        print(f"| {phone} | {groups.get(phone, '?')} | {len(rows)} | {len(set(r[2] for r in rows))} | "
              f"{statistics.mean(r[0] for r in rows):+.2f} | {statistics.mean(r[1] for r in rows):+.2f} |")
    print()
    print("| from the middle of an aligned p/b/m, ms | lip frames | height (z) |")
    print("|---|---|---|")
    for offset, heights in sorted(around_bilabials.items()):
        print(f"| {offset:+d} | {len(heights)} | {statistics.mean(heights):+.2f} |")


if __name__ == "__main__":
    main()
