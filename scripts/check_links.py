#!/usr/bin/env python3
"""Checks that every relative link in README.md, CHANGELOG.md and docs/*.md resolves.

A link is [text](target) or ![alt](target) outside code. Web links (a scheme such as https:)
are not fetched. A relative target must name an existing file or folder, relative to the page;
a #fragment must be a heading of the target page (GitHub's anchors: lower case, punctuation
dropped, spaces as hyphens). Prints every broken link as page:line: target and exits 1 if
there is one.

    scripts/check_links.py [ROOT]      # ROOT: the checkout (default: this script's parent's parent)
"""
import pathlib
import re
import sys

LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def strip_code(text):
    """The text with fenced code blocks and inline code blanked, line numbers kept."""
    out, fenced = [], False
    for line in text.split("\n"):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            out.append("")
            continue
        out.append("" if fenced else re.sub(r"`[^`]*`", "", line))
    return out


def anchors(page):
    """GitHub's heading anchors of a markdown page (repeated headings get -1, -2, ...)."""
    seen, result = {}, set()
    for line in strip_code(page.read_text(encoding="utf-8")):
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        result.add(slug if n == 0 else f"{slug}-{n}")
    return result


def check_page(page, root):
    problems = []
    raw = page.read_text(encoding="utf-8")
    for number, line in enumerate(strip_code(raw), start=1):
        for target in LINK.findall(line):
            if SCHEME.match(target):
                continue
            path_part, _, fragment = target.partition("#")
            dest = page if not path_part else (page.parent / path_part).resolve()
            where = f"{page.relative_to(root)}:{number}: {target}"
            if not dest.exists():
                problems.append(f"{where} (no such file)")
            elif fragment and dest.suffix == ".md" and fragment not in anchors(dest):
                problems.append(f"{where} (no heading #{fragment} in {dest.relative_to(root)})")
    return problems


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[1])
    root = root.resolve()
    pages = [root / "README.md", root / "CHANGELOG.md"] + sorted((root / "docs").glob("*.md"))
    pages = [p for p in pages if p.exists()]
    problems = [p for page in pages for p in check_page(page, root)]
    for p in problems:
        print(p)
    print(f"{len(pages)} pages, {len(problems)} broken links", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
