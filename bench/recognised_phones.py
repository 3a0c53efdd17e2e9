#!/usr/bin/env python3
"""Phones recognised from the voice alone (`vocalip align AUDIO`, no transcript) against the forced alignment with the
transcript (`vocalip align AUDIO --text ...` of the first build given), per 10 ms frame: on speech frames (the
alignment's phone not a pause) the share where the recognised phone is the aligned one, and where its lip group is;
of the aligned p/b/m frames, the share recognised as p/b/m, and of the frames recognised as p/b/m, the share that
are. Several builds side by side (old against new, the same inputs in one run); one row per build and set.

Sets (../shared/data, or $VOCALIP_SHARED_DATA): GRID speakers other than s1 (every utterance of each; s1's 970 are
one voice) and the Australian English of emuR-ae-andosl. grid-eval is never read.

  bench/recognised_phones.py VOCALIP [VOCALIP...]
"""
import csv
import glob
import json
import os
import subprocess
import sys

DATA = os.environ.get("VOCALIP_SHARED_DATA", os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../shared/data"))


def inputs():
    grid = os.path.join(DATA, "grid")
    sets = {}
    with open(os.path.join(grid, "manifest.tsv")) as f:
        for row in csv.DictReader(f, delimiter="\t"):
            audio = os.path.join(grid, row["speaker"], "audio", row["id"] + ".flac")
            if row["speaker"] != "s1" and os.path.exists(audio):
                sets.setdefault("GRID " + row["speaker"], []).append((audio, row["transcript"]))
    emur = os.path.join(DATA, "emuR-ae-andosl")
    for wav in sorted(glob.glob(os.path.join(emur, "wav", "*.wav"))):
        with open(os.path.join(emur, "txt", os.path.basename(wav)[:-4] + ".txt")) as f:
            sets.setdefault("emuR (Australian English)", []).append((wav, f.read().strip()))
    return dict(sorted(sets.items()))


def phones(vocalip, audio, text=None):
    command = [vocalip, "align", audio, "-q", "-o", "-"] + (["--text", text] if text else [])
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"recognised_phones: {' '.join(command)} failed: {result.stderr.strip()}")
    return json.loads(result.stdout)["phonemes"]


def at(segments, t):
    for s in segments:
        if s["start"] <= t < s["end"]:
            return s
    return segments[-1]


def score(reference, recognised, counts):
    t = 0.005
    while t < reference[-1]["end"]:
        ref, rec = at(reference, t), at(recognised, t)
        if ref["phone"] != "sil":
            counts["speech"] += 1
            counts["phone"] += ref["phone"] == rec["phone"]
            counts["group"] += ref["group"] == rec["group"]
        if ref["group"] == "bilabial":
            counts["bilabial"] += 1
            counts["bilabial found"] += rec["group"] == "bilabial"
        if rec["group"] == "bilabial":
            counts["recognised bilabial"] += 1
            counts["recognised bilabial right"] += ref["group"] == "bilabial"
        t += 0.01


def share(counts, part, whole):
    return f"{100 * counts[part] / counts[whole]:.1f} %" if counts[whole] else "-"


def main():
    builds = sys.argv[1:]
    if not builds:
        sys.exit(__doc__)
    print("| set | build | speech frames | phone agrees | lip group agrees | p/b/m frames found | recognised p/b/m right |")
    print("|---|---|---|---|---|---|---|")
    for name, items in inputs().items():
        references = [phones(builds[0], audio, text) for audio, text in items]
        for vocalip in builds:
            counts = dict.fromkeys(["speech", "phone", "group", "bilabial", "bilabial found", "recognised bilabial",
                                    "recognised bilabial right"], 0)
            for (audio, _), reference in zip(items, references):
                score(reference, phones(vocalip, audio), counts)
            print(f"| {name} ({len(items)}) | {vocalip} | {counts['speech']} | {share(counts, 'phone', 'speech')} | "
                  f"{share(counts, 'group', 'speech')} | {share(counts, 'bilabial found', 'bilabial')} | "
                  f"{share(counts, 'recognised bilabial right', 'recognised bilabial')} |", flush=True)


if __name__ == "__main__":
    main()
