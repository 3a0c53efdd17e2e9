#!/usr/bin/env python3
"""Derives per-phone Japanese duration statistics (data/durations/ja.tsv) from the JSUT phone alignments.

    scripts/derive_ja_durations.py [ALIGN_TSV] > data/durations/ja.tsv

ALIGN_TSV defaults to ../shared/data/jsut-label-monophone/jsut_basic5000_monophone_align.tsv (rows:
utt, start_s, end_s, phone). Only aggregate figures are written, never source rows.

How JSUT's labels are mapped onto our phone set (data/phones/ja.tsv):
- "pau" (a pause inside the utterance) is our "sil"; the "sil" at the very start and end of each
  recording is padding of the recording, kept apart as the contexts "initial" and "final" of "sil".
- JSUT writes a long vowel as two identical vowels ("o o"); such a pair is one sample of the long
  vowel "o:" (its two durations summed). This also merges the rare real pairs such as いい, which is
  what we want for a duration: they sound alike.
- JSUT does not mark devoicing. A devoiced vowel (A I U E O) gets the statistics of that short vowel
  between two voiceless consonants, or after one and before a pause: where Open JTalk devoices.
- Each phone has a "medial" row, and a "final" row (right before a pause, where phrases lengthen) where it
  has MIN_COUNT samples there; readers use the medial row for a final phone that has none.
- A phone with fewer than MIN_COUNT medial samples borrows the figures of a similar phone (BACKOFF), and
  says so in the source column.
"""
import collections
import math
import os
import statistics
import sys

import jsut_labels

MIN_COUNT = 20
VOICELESS = {"k", "ky", "s", "sh", "t", "ty", "ch", "ts", "h", "hy", "f", "p", "py", "cl"}
VOWELS = {"a", "i", "u", "e", "o"}
# Phone -> the phone whose figures it borrows when it has too few samples of its own.
BACKOFF = {
    "ty": "t", "dy": "d", "py": "p", "by": "b", "my": "m", "ny": "n", "hy": "h", "gy": "g",
    "ky": "k", "ry": "r", "v": "b", "A": "a", "E": "e", "O": "o", "I": "i", "U": "u",
    "a:": "a", "i:": "i", "u:": "u", "e:": "e", "o:": "o",
}
HERE = os.path.dirname(os.path.abspath(__file__))
PHONE_TABLE = os.path.join(HERE, "..", "data", "phones", "ja.tsv")


def merge_long_vowels(phones):
    """Turns each pair of identical vowels into one long vowel with the summed duration."""
    merged = []
    for phone, duration in phones:
        if merged and phone in VOWELS and merged[-1][0] == phone:
            merged[-1] = (phone + ":", merged[-1][1] + duration)
        else:
            merged.append((phone, duration))
    return merged


def would_devoice(previous, vowel, following):
    return vowel in VOWELS and previous in VOICELESS and (following in VOICELESS or following in ("pau", "sil"))


def collect_samples(utterances):
    """(phone, context) -> [duration_s]."""
    samples = collections.defaultdict(list)
    for phones in utterances.values():
        phones = merge_long_vowels(phones)
        last = len(phones) - 1
        for i, (phone, duration) in enumerate(phones):
            following = phones[i + 1][0] if i < last else "sil"
            previous = phones[i - 1][0] if i > 0 else "sil"
            if phone == "sil":
                samples[("sil", "initial" if i == 0 else "final")].append(duration)
                continue
            if phone == "pau":
                samples[("sil", "medial")].append(duration)
                continue
            context = "final" if following in ("pau", "sil") else "medial"
            samples[(phone, context)].append(duration)
            if would_devoice(previous, phone, following):
                samples[(phone.upper(), context)].append(duration)
    return samples


def our_phones():
    with open(PHONE_TABLE, encoding="utf-8") as table:
        return [line.split("\t")[0] for line in table if line.strip() and not line.startswith("#")]


def figures(durations):
    return (len(durations), statistics.fmean(durations),
            statistics.pstdev(durations) if len(durations) > 1 else 0.0, statistics.median(durations))


def resolve(samples, phone, context):
    """The figures for (phone, context) and where they come from, backing off to BACKOFF phones where
    samples are few."""
    tried = phone
    while len(samples.get((tried, context), [])) < MIN_COUNT:
        if tried not in BACKOFF:
            raise SystemExit(f"too few samples for {phone} ({context}) and no backoff phone; extend BACKOFF")
        tried = BACKOFF[tried]
    return figures(samples[(tried, context)]), "own" if tried == phone else "backoff:" + tried


def main():
    source = sys.argv[1] if len(sys.argv) > 1 else jsut_labels.DEFAULT_SOURCE
    samples = collect_samples(jsut_labels.read_utterances(source))
    print("# Japanese phone durations in seconds, derived by scripts/derive_ja_durations.py from the phone")
    print("# alignments of the JSUT corpus BASIC5000 subset (one female speaker, boundaries estimated by Julius):")
    print("# sarulab-speech/jsut-label @1978271c, CC BY-SA 4.0 (Koriyama, Takamichi et al.); these aggregate")
    print("# figures are a derived work under the same licence. See the script for how labels were mapped.")
    print("# context: medial | final (right before a pause; absent: use medial); sil: initial | medial (a pause) | final.")
    print("# phone\tcontext\tcount\tmean\tsd\tmedian\tsource")
    for phone in our_phones():
        contexts = ("initial", "medial", "final") if phone == "sil" else ("medial", "final")
        for context in contexts:
            if context == "final" and phone != "sil" and len(samples.get((phone, "final"), [])) < MIN_COUNT:
                continue
            (count, mean, sd, median), origin = resolve(samples, phone, context)
            print(f"{phone}\t{context}\t{count}\t{mean:.4f}\t{sd:.4f}\t{median:.4f}\t{origin}")


if __name__ == "__main__":
    main()
