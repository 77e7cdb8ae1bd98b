#!/usr/bin/env python3
"""Fail when reference text carries record: a commit hash, a calendar date or
a clock time outside results/ (git keeps history; results/ keeps provenance).

  check_no_history.py REPO_ROOT

Looks at every tracked text file except results/ and data files. A commit
hash is a word of 7 to 40 hexadecimal characters with at least one digit and
one letter a-f (hex constants written 0x..., checksums of 64 characters and
plain numbers do not match); a date is YYYY-MM-DD; a clock time is HH:MM
followed by UTC or written as a range HH:MM-HH:MM."""
import os
import re
import subprocess
import sys

HASH = re.compile(r"(?<![0-9A-Za-z_x./-])(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}(?![0-9A-Za-z_])")
DATE = re.compile(r"\b20[0-9]{2}-[01][0-9]-[0-3][0-9]\b")
CLOCK = re.compile(r"\b[0-2][0-9]:[0-5][0-9](?::[0-5][0-9])?\s*(?:UTC|-\s*[0-2][0-9]:[0-5][0-9])")
SKIP_DIRS = ("results/", ".ci/")
SKIP_EXT = (".dat", ".csv", ".json", ".png", ".restart", ".txt.gz")
# this file names the patterns it looks for
SELF = "tests/check_no_history.py"


def tracked(root):
    out = subprocess.run(["git", "-C", root, "ls-files"], check=True, capture_output=True, text=True).stdout
    return [p for p in out.splitlines()
            if not p.startswith(SKIP_DIRS) and not p.endswith(SKIP_EXT) and p != SELF]


def findings(root):
    found = []
    for rel in tracked(root):
        path = os.path.join(root, rel)
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.readlines()
        except (UnicodeDecodeError, FileNotFoundError, IsADirectoryError):
            continue
        for n, line in enumerate(lines, 1):
            for kind, rx in (("commit hash", HASH), ("date", DATE), ("clock time", CLOCK)):
                m = rx.search(line)
                if m:
                    found.append(f"{rel}:{n}: {kind} '{m.group(0)}': {line.strip()[:120]}")
    return found


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    found = findings(root)
    for line in found:
        print(line)
    if found:
        print(f"{len(found)} line(s) carry history outside results/: move the record to results/ "
              "(provenance files) and say what is, in the present tense", file=sys.stderr)
        return 1
    print("no commit hash, date or clock time outside results/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
