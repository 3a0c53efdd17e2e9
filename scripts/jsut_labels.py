"""JSUT's phone alignments as the derive_ja_*.py scripts read them.

../shared/data/jsut-label-monophone/jsut_basic5000_monophone_align.tsv: rows utt<TAB>start_s<TAB>end_s<TAB>phone.
"""
import collections
import os

DEFAULT_SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data",
                              "jsut-label-monophone", "jsut_basic5000_monophone_align.tsv")


def read_utterances(path):
    """utt -> [(phone, duration_s)] in order."""
    utterances = collections.OrderedDict()
    with open(path, encoding="utf-8") as source:
        for line in source:
            if line.startswith("#") or not line.strip():
                continue
            utt, start, end, phone = line.rstrip("\n").split("\t")
            utterances.setdefault(utt, []).append((phone, float(end) - float(start)))
    return utterances
