#!/usr/bin/env python3
"""JSUT's phone sequences written back as katakana, for Open JTalk to speak (scripts/train_ja_phone_classes.sh).

    scripts/jsut_katakana.py OUT.tsv     rows utt<TAB>katakana, one per JSUT sentence that can be written

Each consonant+vowel, vowel, N (ン) and cl (ッ) is the kana data/text/kana_phonemes.tsv reads as it (the first
row of that spelling: オ, not ヲ); pau is a comma, the leading and trailing sil dropped. A sentence with a phone
pair no kana spells is left out. Only the training script reads the output; it is never committed.
"""
import os
import sys

import jsut_labels

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("VOCALIP_JSUT_ALIGN", jsut_labels.DEFAULT_SOURCE)


def kana_of_phonemes():
    table = {}
    with open(os.path.join(HERE, "..", "data", "text", "kana_phonemes.tsv"), encoding="utf-8") as rows:
        for line in rows:
            if line.startswith("#") or not line.strip():
                continue
            kana, phonemes = line.rstrip("\n").split("\t")
            table.setdefault(tuple(phonemes.split()), kana)
    return table


def katakana(phones, table):
    out, i = [], 0
    while i < len(phones):
        phone = phones[i]
        if phone == "sil":
            i += 1
        elif phone == "pau":
            out.append("、")
            i += 1
        elif i + 1 < len(phones) and (phone, phones[i + 1]) in table:
            out.append(table[(phone, phones[i + 1])])
            i += 2
        elif (phone,) in table:
            out.append(table[(phone,)])
            i += 1
        else:
            return None
    return "".join(out).strip("、")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: jsut_katakana.py OUT.tsv")
    table = kana_of_phonemes()
    written = left_out = 0
    with open(sys.argv[1], "w", encoding="utf-8") as out:
        for utt, phones in jsut_labels.read_utterances(SOURCE).items():
            text = katakana([p for p, _ in phones], table)
            if text:
                out.write(f"{utt}\t{text}\n")
                written += 1
            else:
                left_out += 1
    print(f"jsut_katakana.py: {written} sentences, {left_out} left out", file=sys.stderr)


if __name__ == "__main__":
    main()
