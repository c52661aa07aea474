"""The command line both tree checks share (check_references.py, check_glossary.py):
`SCRIPT ROOT` checks the tree at ROOT, `SCRIPT --self-test` runs the script's own self-test."""


def run(argv, usage, self_test, check_tree, found, hint, ok):
    """check_tree(root) returns (problems, summary). Prints `found` with the count and the
    problems and `hint`, and returns 1; prints `ok` with the summary and returns 0 when none;
    2 (with `usage`) for a wrong command line."""
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 2:
        print(usage)
        return 2
    problems, summary = check_tree(argv[1])
    if problems:
        print(found.format(count=len(problems)))
        for p in problems:
            print("  " + p)
        if hint:
            print(hint)
        return 1
    print(ok.format(summary=summary))
    return 0
