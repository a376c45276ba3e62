#!/usr/bin/env python3
"""Every relative link of the project's Markdown resolves: README.md, docs/, target-kfusion/,
results/ and bench/ (a link to a file or folder of the tree, with an optional #anchor that must
name a heading of the linked Markdown file). Prints each broken link as FILE:LINE: TARGET and
exits 1 when there is one. Usage: scripts/check-links.py [ROOT]"""
import os
import re
import sys

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^\s*(```|~~~)")


def anchors(path):
    """The GitHub-style anchors of a Markdown file's headings."""
    out = set()
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
            if m:
                text = re.sub(r"[`*_]", "", m.group(1)).strip().lower()
                text = re.sub(r"[^\w\- ]", "", text)
                out.add(text.replace(" ", "-"))
    return out


def links(path):
    """(line number, target) of each Markdown link outside code blocks and code spans."""
    fenced = False
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if FENCE.match(line):
                fenced = not fenced
                continue
            if fenced or line.startswith("    "):
                continue
            for m in LINK.finditer(re.sub(r"`[^`]*`", "", line)):
                yield n, m.group(1)


def broken(root, md):
    for n, target in links(md):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):
            continue  # http:, https:, mailto: ...
        file, _, anchor = target.partition("#")
        dest = os.path.normpath(os.path.join(os.path.dirname(md), file)) if file else md
        if not os.path.exists(dest):
            yield n, target, "no such file"
        elif anchor and dest.endswith(".md") and anchor.lower() not in anchors(dest):
            yield n, target, "no such heading"


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
    files = [os.path.join(root, "README.md")]
    for folder in ("docs", "target-kfusion", "results", "bench", "targets"):
        for base, _, names in os.walk(os.path.join(root, folder)):
            files += [os.path.join(base, x) for x in names if x.endswith(".md")]
    bad = 0
    for md in sorted(f for f in files if os.path.isfile(f)):
        for n, target, why in broken(root, md):
            print(f"{os.path.relpath(md, root)}:{n}: {target} ({why})")
            bad += 1
    print(f"check-links: {len(files)} Markdown files, {bad} broken link(s)", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
