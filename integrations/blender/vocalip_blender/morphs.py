"""Which shape keys of a mesh are the five vowel mouth shapes: found as vocalip finds a glTF model's morphs.

The names come from vocalip's own table, data/export/gltf_morphs.tsv, which the build puts into the add-on's
zip beside this file: one table for the CLI's --apply-to and for Blender, so a rig that one finds the other
finds too. Names are compared without regard to ASCII case; for each vowel the first name of the table that
the mesh has wins.
"""

import os

TARGETS = ("a", "i", "u", "e", "o")
TABLE_FILE = os.path.join(os.path.dirname(__file__), "gltf_morphs.tsv")


def ascii_lower(name):
    # Only ASCII letters fold: "Ａ" and "あ" stay as they are, as in vocalip's C++ (std::tolower on bytes).
    return "".join(c.lower() if "A" <= c <= "Z" else c for c in name)


def parse_table(text):
    """target -> its morph names in order of preference, from the TSV text (comments start with #)."""
    names = {target: [] for target in TARGETS}
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.startswith("#"):
            continue
        fields = line.split("\t")
        if len(fields) != 2 or fields[0] not in names or not fields[1]:
            raise ValueError(f"gltf_morphs.tsv line {number}: expected a target (a i u e o), a tab and a morph name")
        names[fields[0]].append(fields[1])
    return names


_table = None


def known_names():
    global _table
    if _table is None:
        with open(TABLE_FILE, encoding="utf-8") as table:
            _table = parse_table(table.read())
    return _table


def find_vowel_keys(shape_key_names, table=None):
    """target -> the shape key name it animates, for the targets the mesh has (the others are left out)."""
    table = table or known_names()
    by_folded = {}
    for name in shape_key_names:
        by_folded.setdefault(ascii_lower(name), name)
    found = {}
    for target in TARGETS:
        for candidate in table[target]:
            name = by_folded.get(ascii_lower(candidate))
            if name is not None:
                found[target] = name
                break
    return found


def example_names(table=None, count=6):
    """A few of the known name sets, for a message: "A I U E O, あ い う え お, Fcl_MTH_A ..."."""
    table = table or known_names()
    sets = [" ".join(table[t][k] for t in TARGETS) for k in range(min(len(table[t]) for t in TARGETS))]
    return ", ".join(sets[:count])
