#!/usr/bin/env python3
"""Counts durable reference lines and journal lines of the reference pages.

A page's non-blank lines are grouped into paragraphs (runs of non-blank lines;
a table or a fenced block is one paragraph). A paragraph is journal when one of
its lines names a date (2026-12-14), a time of day in UTC, a load average, a
session, "this change", or a commit-hash-like token (7 to 40 hex digits with a
digit and a letter), or when it pastes the output of `spanrod verify` (half of
its lines or more occur verbatim in docs/verification/verify.txt). Every other
non-blank line is durable reference. Run from the repository root, optionally
with a git revision to count the pages as they were there:

    python3 docs/count_journal.py [REV]
"""

import re
import subprocess
import sys

PAGES = [
    "docs/theory.md", "docs/discretisation.md", "docs/scene.md", "docs/solver.md",
    "docs/verification.md", "docs/landing-string.md", "docs/guide.md",
    "benches/README.md",
]
MARK = re.compile(
    r"(?<!\d)\d{4}-\d\d-\d\d(?!\d)|\bUTC\b|load average|\bsessions?\b|this change"
    r"|(?<![.\w])(?=[0-9a-f]*\d)(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}(?![\w])",
    re.I,
)
HEX = re.compile(r"(?<![.\w])(?=[0-9a-f]*\d)(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}(?!\w)")


def show(rev, path):
    if rev is None:
        try:
            return open(path, encoding="utf-8").read()
        except FileNotFoundError:
            return None
    r = subprocess.run(["git", "show", f"{rev}:{path}"], capture_output=True, text=True)
    return r.stdout if r.returncode == 0 else None


def journal_line(line):
    for m in MARK.finditer(line):
        t = m.group(0)
        if re.fullmatch(r"[0-9a-f]{7,40}", t, re.I):
            # a hash must be lowercase and not a number such as 12345e6
            if t != t.lower() or re.fullmatch(r"\d+e\d+", t) or not HEX.search(line):
                continue
        return True
    return False


def main():
    rev = sys.argv[1] if len(sys.argv) > 1 else None
    verify = show(rev, "docs/verification/verify.txt") or ""
    pasted = {l.strip() for l in verify.splitlines() if len(l.strip()) > 20}
    tot_ref = tot_jour = 0
    print(f"{'page':28} {'reference':>9} {'journal':>8}")
    for page in PAGES:
        text = show(rev, page)
        if text is None:
            print(f"{page:28} {'-':>9} {'-':>8}")
            continue
        paras, cur, fence = [], [], False
        for line in text.splitlines():
            if line.lstrip().startswith("```"):
                fence = not fence
            if line.strip() or fence:
                cur.append(line)
            elif cur:
                paras.append(cur)
                cur = []
        if cur:
            paras.append(cur)
        ref = jour = 0
        for p in paras:
            p = [l for l in p if l.strip()]
            hits = sum(1 for l in p if l.strip() in pasted)
            if any(journal_line(l) for l in p) or hits * 2 >= len(p) and hits > 0:
                jour += len(p)
            else:
                ref += len(p)
        tot_ref += ref
        tot_jour += jour
        print(f"{page:28} {ref:9} {jour:8}")
    print(f"{'total':28} {tot_ref:9} {tot_jour:8}")


if __name__ == "__main__":
    main()
