#!/usr/bin/env python3
"""Derives the Japanese phone language model (data/phones/ja_phones.arpa) from the JSUT phone sequences.

    scripts/derive_ja_phone_lm.py            write data/phones/ja_phones.arpa (rebuild vocalip to embed it)
    scripts/derive_ja_phone_lm.py --check    derive it again in memory and compare with the committed file

The source is ../shared/data/jsut-label-monophone/jsut_basic5000_monophone_align.tsv ($VOCALIP_JSUT_ALIGN
overrides; rows: utt, start_s, end_s, phone). Only n-gram probabilities are written, never source rows.

Recognition without a transcript (`--lang ja`) decodes the English acoustic phones that align Japanese, so the
model is over those phones: each Japanese phone becomes its `acoustic` phones of data/phones/ja.tsv, as
alignment maps it:
- JSUT writes a long vowel as two identical vowels ("o o"): one vowel, as the aligner's long vowel is one phone
  (any run of one acoustic phone is one, since the phone search stays in a phone as long as it needs).
- JSUT does not mark devoicing: i and u between voiceless consonants, where Open JTalk devoices them, are the
  devoiced vowels I and U (IH, UH).
- pau, sil and cl are pauses (SIL).
(Measured on ja-speech, bench/japanese_voice_only.cpp: without the devoiced vowels the weights' r is 0.317
against 0.333; letting each vowel be either of two English vowels, AA/AH, IY/IH, UW/UH, EY/EH, OW/AO, is no
better: 39.7 % of the dominant vowels against 40.5 %.)
English phones that Japanese never uses are left out. (PocketSphinx's allphone search cannot leave them out of
the search: it scores a phone missing from the model as its pause, SIL; and listed with a tiny probability, they
collapsed its search to a couple of phones a recording, measured. The recognised ones are mapped to the nearest
Japanese phone, data/phones/ja_recognised.tsv.)

Trigrams, absolute discounting (D = 0.5) interpolated with the lower order and written in backoff form;
trigrams seen fewer than MIN_TRIGRAM_COUNT times are left to the bigrams. Deterministic: same input, same bytes.
"""
import collections
import math
import os
import sys

DISCOUNT = 0.5
MIN_TRIGRAM_COUNT = 2
VOICELESS = {"k", "ky", "s", "sh", "t", "ty", "ch", "ts", "h", "hy", "f", "p", "py", "cl"}
PAUSES = {"pau", "sil", "cl"}
HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("VOCALIP_JSUT_ALIGN", os.path.join(HERE, "..", "..", "shared", "data", "jsut-label-monophone",
                                                           "jsut_basic5000_monophone_align.tsv"))
PHONE_TABLE = os.path.join(HERE, "..", "data", "phones", "ja.tsv")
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


def read_utterances(path):
    """utt -> [phone] in order."""
    utterances = collections.OrderedDict()
    with open(path, encoding="utf-8") as source:
        for line in source:
            if line.startswith("#") or not line.strip():
                continue
            utt, _start, _end, phone = line.rstrip("\n").split("\t")
            utterances.setdefault(utt, []).append(phone)
    return utterances


def acoustic_sequence(phones, table):
    """The utterance's phones as English acoustic phones, runs of one phone merged."""
    out = []
    for i, phone in enumerate(phones):
        if phone in PAUSES:
            phone = "sil"
        elif phone in ("i", "u") and 0 < i < len(phones) - 1 and phones[i - 1] in VOICELESS and phones[i + 1] in VOICELESS:
            phone = phone.upper()
        for a in table[phone]:
            if not out or out[-1] != a:
                out.append(a)
    return ["<s>"] + out + ["</s>"]


def derive(path):
    table = acoustic_table()
    unigrams, bigrams, trigrams = collections.Counter(), collections.Counter(), collections.Counter()
    for phones in read_utterances(path).values():
        seq = acoustic_sequence(phones, table)
        unigrams.update(seq[1:])  # <s> is never predicted
        bigrams.update(zip(seq, seq[1:]))
        trigrams.update(zip(seq, seq[1:], seq[2:]))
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
