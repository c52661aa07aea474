#!/usr/bin/env python3
"""Fails on a reference from the repository to a file outside it (docs/README.md, "Checks").

Scans every text file git knows or would add (`git ls-files --cached --others
--exclude-standard`; without git, every file under ROOT except .git, build* and node_modules)
and reports, with file and line:
  - a path into the parent directory's shared sources (dot-dot, "shared");
  - an absolute path of the development machine (a "/work/" path; a topic name such as
    "etde/work/elbow" is not one);
  - the shared conventions or reference notes by name: "shared/conventions", any
    "reference.md", and a "conventions.md" that is not "docs/conventions.md" (in Markdown, a
    link such as [conventions.md](conventions.md) is judged by where it resolves instead);
  - in Markdown files, a relative link or image whose target does not exist in the tree (or
    lies outside it).
This file is the one file exempt from the name rules (it has to spell them out).

Usage: check_references.py ROOT      check the tree, exit 1 with a list when anything is found
       check_references.py --self-test
                                     plant each kind of bad reference in a scratch tree and
                                     check that every one is found and a clean tree passes
"""

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import tree_check  # noqa: E402  (after the line above)

SELF = Path("tests/docs/check_references.py")

# (regex, what is wrong). Each is matched per line.
NAME_RULES = [
    (re.compile(r"\.\./+shared\b"), "path to sources outside the repository"),
    (re.compile(r"(?<![\w.\-/])/work/"), "absolute path on the development machine"),
    (re.compile(r"shared/conventions"), "the shared conventions outside the repository"),
    (re.compile(r"reference\.md"), "reference notes outside the repository"),
]
CONVENTIONS = re.compile(r"conventions\.md")
MD_LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.\-]*:")
SKIP_DIRS = {".git", "node_modules"}


def tracked_files(root):
    try:
        # Tracked files and new ones not yet added (but not what .gitignore ignores: build/).
        out = subprocess.run(["git", "-C", str(root), "ls-files", "-z", "--cached", "--others",
                              "--exclude-standard"], check=True, capture_output=True).stdout
        return [Path(p) for p in out.decode().split("\0") if p]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for dirpath, dirnames, filenames in os.walk(root):
            dirnames[:] = [d for d in dirnames
                           if d not in SKIP_DIRS and not d.startswith("build")]
            for name in filenames:
                files.append(Path(dirpath, name).relative_to(root))
        return files


def read_text(path):
    try:
        data = path.read_bytes()
    except OSError:
        return None
    if b"\0" in data:
        return None  # binary (images)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def link_findings(root, rel, line):
    """Relative Markdown links on `line` of `rel` whose target is missing. Returns (findings,
    spans of the links) so the name rules leave links alone: a link is judged by its target."""
    findings, spans = [], []
    for m in MD_LINK.finditer(line):
        target = m.group(1)
        spans.append(m.span())  # text and target: the link is judged by where it resolves
        if SCHEME.match(target) or target.startswith("#"):
            continue
        path_part = target.split("#", 1)[0]
        if not path_part:
            continue
        if path_part.startswith("/"):
            findings.append(f"link target '{target}' is an absolute path")
            continue
        resolved = (root / rel.parent / path_part).resolve()
        try:
            inside = resolved.relative_to(root.resolve())
        except ValueError:
            findings.append(f"link target '{target}' lies outside the repository")
            continue
        if not resolved.exists():
            findings.append(f"link target '{target}' does not exist ({inside})")
    return findings, spans


def check_text(root, rel, text):
    findings = []
    is_md = rel.suffix.lower() == ".md"
    in_fence = False
    for number, line in enumerate(text.splitlines(), 1):
        spans = []
        if is_md:
            if line.lstrip().startswith("```"):
                in_fence = not in_fence
            elif not in_fence:
                links, spans = link_findings(root, rel, line)
                findings += [(number, f) for f in links]
        if rel == SELF:
            continue
        for rule, what in NAME_RULES:
            for m in rule.finditer(line):
                findings.append((number, f"{what}: '{m.group(0)}'"))
        for m in CONVENTIONS.finditer(line):
            if any(a <= m.start() < b for a, b in spans):
                continue  # inside a Markdown link: judged by where it resolves
            start = m.start()
            if line[max(0, start - 5):start] == "docs/":
                continue
            findings.append((number, "'conventions.md' that is not docs/conventions.md"))
    return findings


def check_tree(root):
    root = Path(root)
    problems = []
    for rel in tracked_files(root):
        text = read_text(root / rel)
        if text is None:
            continue
        for number, what in check_text(root, rel, text):
            problems.append(f"{rel}:{number}: {what}")
    return problems


def self_test():
    """Each planted reference must be found; the clean files must pass."""
    with tempfile.TemporaryDirectory(prefix="etde_refcheck_") as scratch:
        root = Path(scratch)
        (root / "docs").mkdir()
        (root / "core").mkdir()
        (root / "docs" / "conventions.md").write_text("# Conventions\n")
        (root / "docs" / "glossary.md").write_text("see [conventions](conventions.md)\n")
        clean = {
            "README.md": "See [docs](docs/README.md)... [c](docs/conventions.md#frames), "
                         "[web](https://example.org/x.md) and [here](#top).\n",
            "docs/README.md": "[glossary](glossary.md) [up](../README.md)\n",
            "core/a.h": "// Frames: docs/conventions.md \"Frames\"; topic etde/work/elbow.\n",
        }
        dot = "."
        bad = {
            "core/b.h": "// see " + dot + "./shared/conventions" + dot + "md\n",
            "core/c.h": "// the paper: /wor" + "k/shared/seed/000.txt\n",
            "core/d.cc": "// Helios2 defaults (reference" + dot + "md)\n",
            "core/e.h": "// frames as in conventions" + dot + "md\n",
            "tools.md": "[gone](docs/missing.md) and [out](../../outside.md)\n",
            "docs/f.md": "[abs](/etc/passwd)\n",
        }
        for rel, text in {**clean, **bad}.items():
            (root / rel).write_text(text)
        (root / "docs" / "README.md").write_text(clean["docs/README.md"])
        problems = check_tree(root)
        failures = []
        for rel in clean:
            if any(p.startswith(rel + ":") for p in problems):
                failures.append(f"clean file {rel} was flagged: {problems}")
        expected = {"core/b.h": 3, "core/c.h": 1, "core/d.cc": 1, "core/e.h": 1,
                    "tools.md": 2, "docs/f.md": 1}
        for rel, count in expected.items():
            found = [p for p in problems if p.startswith(rel + ":")]
            if len(found) != count:
                failures.append(f"{rel}: expected {count} finding(s), got {found}")
        if failures:
            print("self-test FAILED:\n  " + "\n  ".join(failures))
            return 1
        print(f"self-test ok: {len(problems)} planted references found, clean files pass")
        for p in problems:
            print("  " + p)
        return 0


def main(argv):
    return tree_check.run(
        argv, __doc__, self_test, lambda root: (check_tree(root), None),
        found="{count} reference(s) outside the repository or to missing files:",
        hint="Point them at docs/ (docs/conventions.md, docs/glossary.md) or cite the paper "
             "(Nguyen et al., Appl. Sci. 2025, 15(6), 3397).",
        ok="no reference outside the repository")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
