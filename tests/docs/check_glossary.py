#!/usr/bin/env python3
"""Fails when a header uses an abbreviation that docs/glossary.md does not define
(docs/README.md, "Checks").

Headers: every *.h / *.hpp under core/, components/, tools/ and tests/, and idl/*.idl (the wire
types are API too); their whole text (comments, strings and code).

An abbreviation is
  - a word of two or more capital letters and digits, starting with a capital and holding at
    least two capitals, possibly hyphen-joined and with a plural "s": SCS, RU-EPD, RT-ETDE,
    XCDR1, PIGs (as PIG). Identifiers with an underscore (DDS_RETCODE_OK, M_MMAP_THRESHOLD,
    ETDE_DOMAIN) are names, not abbreviations, and are not words here;
  - or one of the mixed-case abbreviations in MIXED_CASE (ToF, QoS, ...), which the capitals
    rule cannot tell from CamelCase identifiers.

A glossary defines a term when the term is a word inside a bold span (**...**) of a list item
that starts with one ("- **SCS** — ...", "- **ETDE / EDE / TDE** — ...").

ALLOWED lists the capital words that are not abbreviations a reader needs spelled out:
placeholders in usage text, capitals for emphasis, and names of C/C++ or tool artefacts.

Usage: check_glossary.py ROOT        check the tree
       check_glossary.py --self-test plant an undefined abbreviation in a scratch tree and
                                     check that it is found and a defined one is not
"""

import re
import sys
import tempfile
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import tree_check  # noqa: E402  (after the line above)

WORD = re.compile(
    r"(?<![A-Za-z0-9_\-])([A-Z][A-Z0-9]*[A-Z][A-Z0-9]*(?:-[A-Z][A-Z0-9]*)*)s?(?![A-Za-z0-9_])")
MIXED_CASE = ["ToF", "QoS", "NaN", "MiB", "KiB", "GiB"]
ALLOWED = {
    # placeholders in usage and error-message text
    "FILE", "LINE", "KEY", "VALUE", "NAME", "WHAT", "PROGRAM", "PRIO",
    # capitals for emphasis
    "ALL", "AWAY", "IS", "NEXT", "WHICH",
    # names of C/C++ and tool artefacts: the C macro NAN, the library CLI11, a GCC bug-report
    # number ("GCC PR 105329"), a file name
    "NAN", "CLI11", "GCC", "PR", "README",
}
HEADER_DIRS = ["core", "components", "tools", "tests"]
HEADER_SUFFIXES = {".h", ".hpp"}
TERM_LINE = re.compile(r"^\s*[-*]\s+\*\*")
BOLD = re.compile(r"\*\*(.+?)\*\*")
TERM_WORD = re.compile(r"[A-Za-z0-9][A-Za-z0-9\-]*")


def headers(root):
    files = []
    for d in HEADER_DIRS:
        base = root / d
        if base.is_dir():
            files += [p for p in base.rglob("*")
                      if p.suffix in HEADER_SUFFIXES and p.is_file()
                      and not {"node_modules", ".git"} & set(p.relative_to(root).parts)]
    idl = root / "idl"
    if idl.is_dir():
        files += sorted(idl.rglob("*.idl"))
    return sorted(files)


def defined_terms(glossary_text):
    terms = set()
    for line in glossary_text.splitlines():
        if not TERM_LINE.match(line):
            continue
        for span in BOLD.findall(line):
            terms.update(TERM_WORD.findall(span))
    return terms


def abbreviations(text):
    found = set(m.group(1) for m in WORD.finditer(text))
    for word in MIXED_CASE:
        if re.search(r"(?<![A-Za-z0-9_])" + re.escape(word) + r"s?(?![A-Za-z0-9_])", text):
            found.add(word)
    return found


def check_tree(root):
    root = Path(root)
    glossary = root / "docs" / "glossary.md"
    if not glossary.is_file():
        return [f"{glossary}: missing"], 0
    terms = defined_terms(glossary.read_text(encoding="utf-8"))
    missing = {}
    for header in headers(root):
        for word in abbreviations(header.read_text(encoding="utf-8")):
            if word not in terms and word not in ALLOWED:
                missing.setdefault(word, []).append(str(header.relative_to(root)))
    problems = [f"{word}: used in {', '.join(sorted(files)[:3])}"
                + (f" and {len(files) - 3} more" if len(files) > 3 else "")
                for word, files in sorted(missing.items())]
    return problems, len(terms)


def self_test():
    with tempfile.TemporaryDirectory(prefix="etde_glossarycheck_") as scratch:
        root = Path(scratch)
        (root / "docs").mkdir()
        (root / "core").mkdir()
        (root / "docs" / "glossary.md").write_text(
            "- **SCS** — straight-pipe coordinate system\n"
            "- **ETDE / EDE / TDE** — the three processes\n"
            "- **ToF** — time of flight\n"
            "SPPE in running text is not a definition.\n")
        (root / "core" / "a.h").write_text(
            "// SCS points, ToF frames, EDE and TDE; DDS_RETCODE_OK is a name; see FILE.\n")
        problems, _ = check_tree(root)
        if problems:
            print(f"self-test FAILED: defined abbreviations flagged: {problems}")
            return 1
        (root / "core" / "b.h").write_text("// SPPE fit, QoS table, RU-EPD residual\n")
        problems, _ = check_tree(root)
        expected = {"SPPE", "QoS", "RU-EPD"}
        found = {p.split(":")[0] for p in problems}
        if found != expected:
            print(f"self-test FAILED: expected {sorted(expected)}, found {problems}")
            return 1
        print("self-test ok: undefined abbreviations found:\n  " + "\n  ".join(problems))
        return 0


def main(argv):
    return tree_check.run(
        argv, __doc__, self_test, check_tree,
        found="{count} abbreviation(s) used in headers but not defined in docs/glossary.md:",
        hint="Add a '- **TERM** — ...' entry to docs/glossary.md, or, for a word that is not an "
             "abbreviation, extend ALLOWED in tests/docs/check_glossary.py.",
        ok="every abbreviation in the headers is in docs/glossary.md ({summary} terms)")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
