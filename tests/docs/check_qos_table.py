#!/usr/bin/env python3
"""Fails when the QoS table in the documents is not the one in the code (docs/README.md,
"Checks").

The code's table is kQosTable (components/common/include/etde/dds/qos.h), as
`etde-pose --qos-table` prints it for the default configuration (10 Hz). deploy/README.md holds
it once, between the lines `<!-- qos-table: etde-pose --qos-table -->` and
`<!-- end qos-table -->`; that block must equal the printed table line for line. No other
Markdown file may repeat a row of it (a row starting `| etde/frame |` and the like): they point
to deploy/README.md instead, so the table is written once.

Usage: check_qos_table.py --pose ETDE_POSE --config CONFIG ROOT
                                      check the tree at ROOT against ETDE_POSE's table
       check_qos_table.py --self-test  check that a changed row, a missing block and a copy of
                                      a row elsewhere are each found
"""

import re
import subprocess
import sys
import tempfile
from pathlib import Path

BEGIN = "<!-- qos-table: etde-pose --qos-table -->"
END = "<!-- end qos-table -->"
HOME = Path("deploy/README.md")
TOPIC_ROW = re.compile(r"^\|\s*(etde/[a-z/{},*]+)")


def block(text):
    """The lines between BEGIN and END, or None when the markers are missing."""
    lines = text.splitlines()
    try:
        start = lines.index(BEGIN)
        end = lines.index(END, start)
    except ValueError:
        return None
    return lines[start + 1:end]


def check(root, printed):
    root = Path(root)
    problems = []
    table = [line for line in printed.splitlines() if line.strip()]
    topics = {m.group(1) for line in table if (m := TOPIC_ROW.match(line))}
    if not topics:
        return [f"the printed table has no topic rows:\n{printed}"]
    home = root / HOME
    shown = block(home.read_text(encoding="utf-8")) if home.is_file() else None
    if shown is None:
        problems.append(f"{HOME}: no block between '{BEGIN}' and '{END}'")
    else:
        shown = [line for line in shown if line.strip()]
        for i in range(max(len(shown), len(table))):
            want = table[i] if i < len(table) else "(nothing)"
            got = shown[i] if i < len(shown) else "(nothing)"
            if want != got:
                problems.append(f"{HOME}, table line {i + 1}: '{got}', the code prints '{want}'")
    for md in sorted(root.rglob("*.md")):
        rel = md.relative_to(root)
        if rel == HOME or {".git", "node_modules"} & set(rel.parts) or rel.parts[0].startswith(
                "build"):
            continue
        for number, line in enumerate(md.read_text(encoding="utf-8").splitlines(), 1):
            m = TOPIC_ROW.match(line)
            if m and m.group(1) in topics and line.count("|") >= 6:
                problems.append(f"{rel}:{number}: repeats the QoS row of {m.group(1)} "
                                f"(point to {HOME} instead)")
    return problems


def self_test():
    printed = ("| topic | type | reliability |\n|---|---|---|\n"
               "| etde/frame | F | reliable | keep-last 2 | a | b | c |\n"
               "| etde/pose | P | reliable | keep-last 8 | a | b | c |\n")
    good = f"# Deploy\n\n{BEGIN}\n{printed}{END}\n"
    cases = {
        "clean": (good, None, 0),
        "changed row": (good.replace("keep-last 8", "keep-last 9"), None, 1),
        "missing block": ("# Deploy\n" + printed, None, 1),
        "copied row": (good, "| etde/pose | P | reliable | keep-last 8 | a | b | c |\n", 1),
    }
    failures = []
    for name, (home_text, other, expected) in cases.items():
        with tempfile.TemporaryDirectory(prefix="etde_qoscheck_") as scratch:
            root = Path(scratch)
            (root / "deploy").mkdir()
            (root / HOME).write_text(home_text)
            (root / "README.md").write_text("See deploy/README.md, etde/pose in text is fine.\n"
                                            + (other or ""))
            found = check(root, printed)
            if (len(found) > 0) != (expected > 0):
                failures.append(f"{name}: expected {'a finding' if expected else 'none'}, "
                                f"got {found}")
    if failures:
        print("self-test FAILED:\n  " + "\n  ".join(failures))
        return 1
    print(f"self-test ok: {len(cases) - 1} planted mismatches found, the clean tree passes")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 6 or argv[1] != "--pose" or argv[3] != "--config":
        print(__doc__)
        return 2
    pose, config, root = argv[2], argv[4], argv[5]
    run = subprocess.run([pose, "--config", config, "--qos-table"], capture_output=True, text=True)
    if run.returncode != 0:
        print(f"'{pose} --qos-table' exited {run.returncode}:\n{run.stderr}")
        return 1
    problems = check(root, run.stdout)
    if problems:
        print(f"{len(problems)} difference(s) between kQosTable and the documents:")
        for p in problems:
            print("  " + p)
        print(f"Paste the output of 'etde-pose --qos-table' between the markers in {HOME}.")
        return 1
    print(f"{HOME} shows kQosTable as etde-pose prints it; no other document repeats it")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
