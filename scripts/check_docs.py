#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Checks the Markdown of README.md and docs/*.md (and the repository's Markdown files they
link to, such as BENCHMARKS.md): every relative link resolves, every #anchor names a heading
of its target as both GitHub and mkdocs name it, and every figure has the command that
produced it beside it.

Usage: scripts/check_docs.py [--site DIR] [FILE.md ...]
  FILE.md   the files to start from (default: README.md and docs/*.md); the repository's
            Markdown files they link to are checked too.
  --site    the built site (`make docs`: build/docs): links into the parts of the site that
            only the build makes (the Doxygen reference, api/) are checked there; without
            it they are listed as not checked.

Rules (docs/testing.md, "The documentation"):
- A relative link (`[text](path)`, `![alt](path)`, or an HTML `href`/`src`) outside code must
  name an existing file or folder, relative to the file it is in.
- `path#anchor` (or `#anchor` alone) into a Markdown file must be the id of one of its
  headings under both slug rules: GitHub's (lower case, punctuation removed, each space a
  hyphen) and Python-Markdown's toc, which mkdocs uses (ASCII only, punctuation removed,
  runs of spaces and hyphens one hyphen); or an explicit `<a id="...">`/`<a name="...">`.
  A link must work on the repository's web view and in the site alike.
- A figure (`![alt](path)` or `<img>`) must have a fenced code block (the command that made
  it) within 15 lines above or below it, with no heading in between.

Exit code 0 when everything holds, 1 with one line per problem (FILE:LINE: what is wrong).
"""
import argparse
import os
import re
import sys
import unicodedata

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILT_ONLY = ("api/",)  # the parts of the site that `make docs` builds (Doxygen)
FIGURE_REACH = 15

FENCE = re.compile(r"^\s*(```|~~~)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
MD_LINK = re.compile(r"(!?)\[((?:[^\[\]]|\[[^\]]*\])*)\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
HTML_LINK = re.compile(r"<(a|img)\b[^>]*?\b(href|src)\s*=\s*\"([^\"]*)\"", re.I)
HTML_ID = re.compile(r"<a\b[^>]*?\b(?:id|name)\s*=\s*\"([^\"]*)\"", re.I)
SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def heading_text(raw):
    """The text of a heading as rendered: code spans keep their content, links their text,
    emphasis and HTML tags go."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", raw)
    text = re.sub(r"<[^>]+>", "", text)
    text = re.sub(r"`([^`]*)`", r"\1", text)
    text = re.sub(r"(\*\*|__|\*|_(?=\W)|(?<=\W)_)", "", text)
    return text.strip()


def slug_github(text):
    """github-slugger: lower case; drop what is not a letter, digit, mark, '-', '_' or space;
    every space a hyphen."""
    out = []
    for ch in text.lower():
        cat = unicodedata.category(ch)
        if ch in "-_ " or cat[0] in "LNM":
            out.append("-" if ch == " " else ch)
    return "".join(out)


def slug_mkdocs(text):
    """Python-Markdown's toc.slugify (mkdocs' default): NFKD to ASCII, drop what is not a word
    character, space or hyphen, lower case, runs of spaces and hyphens one hyphen."""
    value = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode("ascii")
    value = re.sub(r"[^\w\s-]", "", value).strip().lower()
    return re.sub(r"[-\s]+", "-", value)


def unique(slug, seen, sep):
    """The id of a repeated heading: GitHub appends -1, -2, ...; Python-Markdown _1, _2."""
    if slug not in seen:
        seen.add(slug)
        return slug
    n = 1
    while f"{slug}{sep}{n}" in seen:
        n += 1
    seen.add(f"{slug}{sep}{n}")
    return f"{slug}{sep}{n}"


class Doc:
    """A Markdown file: its lines outside code, headings and anchors."""

    def __init__(self, path):
        self.path = path
        with open(path, encoding="utf-8") as f:
            self.lines = f.read().split("\n")
        self.code = []          # per line: inside a fenced code block (fences included)
        fence = None
        for line in self.lines:
            m = FENCE.match(line)
            if fence is None and m:
                fence = m.group(1)
                self.code.append(True)
            elif fence is not None:
                self.code.append(True)
                if line.strip().startswith(fence):
                    fence = None
            else:
                self.code.append(False)
        self.headings = []      # (line number, text)
        gh_seen, md_seen = set(), set()
        self.github, self.mkdocs, self.explicit = set(), set(), set()
        for i, line in enumerate(self.lines):
            if self.code[i]:
                continue
            m = HEADING.match(line)
            if m:
                text = heading_text(m.group(2))
                self.headings.append((i + 1, text))
                self.github.add(unique(slug_github(text), gh_seen, "-"))
                self.mkdocs.add(unique(slug_mkdocs(text), md_seen, "_"))
            for a in HTML_ID.finditer(line):
                self.explicit.add(a.group(1))

    def prose(self, i):
        """Line i (0-based) with inline code blanked out (its links are not links)."""
        return re.sub(r"`[^`]*`", lambda m: " " * len(m.group(0)), self.lines[i])

    def links(self):
        """(line number, is figure, target) of every link and figure outside code."""
        for i in range(len(self.lines)):
            if self.code[i]:
                continue
            line = self.prose(i)
            for m in MD_LINK.finditer(line):
                yield i + 1, m.group(1) == "!", m.group(3)
            for m in HTML_LINK.finditer(line):
                yield i + 1, m.group(1).lower() == "img", m.group(3)

    def anchor_problem(self, anchor):
        if anchor in self.explicit:
            return None
        on_github, in_site = anchor in self.github, anchor in self.mkdocs
        if on_github and in_site:
            return None
        if not on_github and not in_site:
            return "names no heading"
        return ("names a heading on GitHub only (mkdocs makes another id of it)" if on_github
                else "names a heading in the site only (GitHub makes another id of it)")


def check(starts, site=None):
    problems, unchecked = [], []
    docs, todo = {}, [os.path.abspath(p) for p in starts]
    while todo:
        path = todo.pop(0)
        if path in docs:
            continue
        doc = docs[path] = Doc(path)
        rel = os.path.relpath(path, ROOT)
        heading_lines = {n for n, _ in doc.headings}
        for n, figure, target in doc.links():
            where = f"{rel}:{n}"
            if figure:
                ok = False
                for step in (-1, 1):
                    j = n - 1 + step
                    while 0 <= j < len(doc.lines) and abs(j - (n - 1)) <= FIGURE_REACH:
                        if (j + 1) in heading_lines:
                            break
                        if doc.code[j]:
                            ok = True
                            break
                        j += step
                if not ok:
                    problems.append(f"{where}: the figure {target} has no command beside it "
                                    f"(a fenced code block within {FIGURE_REACH} lines, no "
                                    "heading in between)")
            if SCHEME.match(target) or target.startswith("/"):
                continue
            file_part, _, anchor = target.partition("#")
            file_part = re.sub(r"%20", " ", file_part)
            if file_part.startswith(BUILT_ONLY) and os.path.dirname(path) == os.path.join(ROOT, "docs"):
                if site is None:
                    unchecked.append(f"{where}: {target} (built by make docs; pass --site)")
                elif not os.path.exists(os.path.join(site, file_part)):
                    problems.append(f"{where}: {target} is not in the built site {site}")
                continue
            dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
            if not os.path.exists(dest):
                problems.append(f"{where}: the link {target} names no file ({os.path.relpath(dest, ROOT)})")
                continue
            if not os.path.relpath(dest, ROOT).startswith(".."):
                if dest.endswith(".md") and dest not in docs:
                    todo.append(dest)
            if anchor:
                if not dest.endswith(".md"):
                    problems.append(f"{where}: the link {target} has an anchor into a file that is not Markdown")
                    continue
                target_doc = docs.get(dest) or Doc(dest)
                why = target_doc.anchor_problem(anchor)
                if why:
                    problems.append(f"{where}: the anchor #{anchor} of {target} {why}")
    return problems, unchecked, docs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--site", help="the built site (build/docs), for the links into api/")
    ap.add_argument("files", nargs="*")
    args = ap.parse_args(argv)
    files = args.files or [os.path.join(ROOT, "README.md")] + sorted(
        os.path.join(ROOT, "docs", f) for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))
    problems, unchecked, docs = check(files, args.site)
    for p in problems:
        print(p)
    for u in unchecked:
        print(f"not checked: {u}")
    links = sum(1 for d in docs.values() for _ in d.links())
    print(f"check_docs: {len(docs)} files, {links} links and figures, {len(problems)} problem(s)",
          file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
