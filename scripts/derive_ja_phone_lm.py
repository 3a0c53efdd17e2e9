#!/usr/bin/env python3
"""Derives the Japanese phone language model (data/phones/ja_phones.arpa) from the JSUT phone sequences.

    scripts/derive_ja_phone_lm.py            write data/phones/ja_phones.arpa (rebuild vocalip to embed it)
    scripts/derive_ja_phone_lm.py --check    derive it again in memory and compare with the committed file

The source is ../shared/data/jsut-label-monophone/jsut_basic5000_monophone_align.tsv ($VOCALIP_JSUT_ALIGN
overrides; rows: utt, start_s, end_s, phone). Only n-gram probabilities are written, never source rows.

Recognition without a transcript (`--lang ja`) decodes the English acoustic phones that align Japanese, so the
model is over those phones: each Japanese phone becomes its `acoustic` phones of data/phones/ja.tsv, as
alignment maps it, and each vowel any of the English phones that recognition reads as it
(data/phones/ja_recognised.tsv: a is AA, AE, AH, AW, AY or EH, o OW, AO, L, OY or UH, ...), its count shared
equally among them: in Japanese speech the recogniser finds those for the vowel, and so they follow Japanese
phonotactics too (on ja-speech, bench/japanese_voice_only.cpp: weights r 0.340 -> 0.359, the mouth closed at
35.8 -> 55.2 % of the m/b/p, against each vowel as its ja.tsv phone alone). Besides:
- JSUT writes a long vowel as two identical vowels ("o o"): one vowel, as the aligner's long vowel is one phone
  (and any run of one acoustic phone is one, since the phone search stays in a phone as long as it needs).
- pau, sil and cl are pauses (SIL).
English phones that Japanese never uses are left out. (PocketSphinx's allphone search cannot leave them out of
the search: it scores a phone missing from the model as its pause, SIL; and listed with a tiny probability, they
collapsed its search to a couple of phones a recording, measured.)

Trigrams, absolute discounting (D = 0.5) interpolated with the lower order and written in backoff form;
trigrams seen fewer than MIN_TRIGRAM_COUNT times are left to the bigrams. Deterministic: same input, same bytes.
"""
import collections
import itertools
import math
import os
import sys

import jsut_labels

DISCOUNT = 0.5
MIN_TRIGRAM_COUNT = 2
VOWELS = {"a", "i", "u", "e", "o"}
PAUSES = {"pau", "sil", "cl"}
HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("VOCALIP_JSUT_ALIGN", jsut_labels.DEFAULT_SOURCE)
PHONE_TABLE = os.path.join(HERE, "..", "data", "phones", "ja.tsv")
RECOGNISED_TABLE = os.path.join(HERE, "..", "data", "phones", "ja_recognised.tsv")
OUTPUT = os.path.join(HERE, "..", "data", "phones", "ja_phones.arpa")


def acoustic_table():
    """Japanese phone -> its English acoustic phones, from data/phones/ja.tsv."""
    table = {}
    with open(PHONE_TABLE, encoding="utf-8") as source:
        for line in source:
            if line.startswith("#") or not line.strip():
                continue
            phone, _group, _targets, acoustic = line.rstrip("\n").split("\t")
            table[phone] = acoustic.split()
    return table


def vowel_alternatives():
    """Japanese vowel -> the English phones that stand for it in recognition (data/phones/ja_recognised.tsv)."""
    alternatives = collections.defaultdict(list)
    with open(RECOGNISED_TABLE, encoding="utf-8") as source:
        for line in source:
            if line.startswith("#") or not line.strip():
                continue
            acoustic, phone = line.rstrip("\n").split("\t")
            if phone in VOWELS:
                alternatives[phone].append(acoustic)
    return alternatives


def acoustic_positions(phones, table, alternatives):
    """The utterance as English acoustic phones: a list of positions, each its alternatives (a vowel's, or one
    phone). Runs of one vowel (long vowels) and runs of one acoustic phone are one position."""
    positions = [["<s>"]]
    for i, phone in enumerate(phones):
        if phone in PAUSES:
            phone = "sil"
        if phone in VOWELS:
            if i > 0 and phones[i - 1] == phone:
                continue
            positions.append(alternatives[phone])
            continue
        for a in table[phone]:
            if positions[-1] != [a]:
                positions.append([a])
    return positions + [["</s>"]]


def derive(path):
    table = acoustic_table()
    alternatives = vowel_alternatives()
    unigrams, bigrams, trigrams = collections.Counter(), collections.Counter(), collections.Counter()
    for utterance in jsut_labels.read_utterances(path).values():
        phones = [phone for phone, _duration in utterance]
        seq = acoustic_positions(phones, table, alternatives)
        # Each position's count is shared equally among its alternatives.
        for i, position in enumerate(seq):
            for order, counts in ((1, unigrams), (2, bigrams), (3, trigrams)):
                if i + 1 < order or (order == 1 and i == 0):  # <s> is never predicted
                    continue
                span = seq[i + 1 - order : i + 1]
                weight = 1.0 / math.prod(len(p) for p in span)
                for gram in itertools.product(*span):
                    counts[gram if order > 1 else gram[0]] += weight
    total = sum(unigrams.values())
    p1 = {w: c / total for w, c in unigrams.items()}
    p1["<s>"] = 0.0

    def interpolated(counts, context_of, lower):
        """P(w | context) for the seen n-grams, and each context's backoff weight, from absolute discounting."""
        by_context = collections.defaultdict(dict)
        for gram, c in counts.items():
            by_context[context_of(gram)][gram[-1]] = c
        probs, backoff = {}, {}
        for context, followers in by_context.items():
            n = sum(followers.values())
            left = DISCOUNT * len(followers) / n
            seen_p, seen_lower = 0.0, 0.0
            for w, c in followers.items():
                p = max(c - DISCOUNT, 0) / n + left * lower(context, w)
                probs[context + (w,)] = p
                seen_p += p
                seen_lower += lower(context, w)
            backoff[context] = (1 - seen_p) / (1 - seen_lower) if seen_lower < 1 else 1.0
        return probs, backoff

    p2, bo1 = interpolated(bigrams, lambda g: g[:1], lambda context, w: p1[w])

    def bigram(v, w):
        return p2[(v, w)] if (v, w) in p2 else bo1.get((v,), 1.0) * p1[w]

    kept = collections.Counter({g: c for g, c in trigrams.items() if c >= MIN_TRIGRAM_COUNT})
    p3, bo2 = interpolated(kept, lambda g: g[:2], lambda context, w: bigram(context[1], w))
    return p1, p2, p3, bo1, bo2


def log10(p):
    return -99.0 if p <= 0 else math.log10(p)


def arpa(path):
    p1, p2, p3, bo1, bo2 = derive(path)
    vocabulary = sorted(p1)
    lines = ["Japanese phone trigrams over the English acoustic phones that align Japanese (data/phones/ja.tsv),",
             "derived by scripts/derive_ja_phone_lm.py from the JSUT BASIC5000 phone labels (CC BY-SA 4.0).",
             "", "\\data\\", f"ngram 1={len(vocabulary)}", f"ngram 2={len(p2)}", f"ngram 3={len(p3)}",
             "", "\\1-grams:"]
    for w in vocabulary:
        lines.append(f"{log10(p1[w]):.6f}\t{w}\t{log10(bo1.get((w,), 1.0)):.6f}")
    lines += ["", "\\2-grams:"]
    for gram in sorted(p2):
        lines.append(f"{log10(p2[gram]):.6f}\t{' '.join(gram)}\t{log10(bo2.get(gram, 1.0)):.6f}")
    lines += ["", "\\3-grams:"]
    lines += [f"{log10(p3[gram]):.6f}\t{' '.join(gram)}" for gram in sorted(p3)]
    lines += ["", "\\end\\", ""]
    return "\n".join(lines)


def main(args):
    if args not in ([], ["--check"]):
        sys.exit(f"usage: {sys.argv[0]} [--check]")
    if not os.path.exists(SOURCE):
        sys.exit(f"{sys.argv[0]}: no JSUT phone labels at {SOURCE} (set VOCALIP_JSUT_ALIGN)")
    text = arpa(SOURCE)
    if args == ["--check"]:
        with open(OUTPUT, encoding="utf-8") as committed:
            if committed.read() != text:
                sys.exit(f"{sys.argv[0]}: {OUTPUT} differs from the model derived from {SOURCE}")
        print(f"derived phone model is byte-identical to {OUTPUT}")
    else:
        with open(OUTPUT, "w", encoding="utf-8") as out:
            out.write(text)


if __name__ == "__main__":
    main(sys.argv[1:])
