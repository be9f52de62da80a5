# SPDX-License-Identifier: GPL-3.0-or-later
"""mkdocs hooks (mkdocs.yml, `hooks:`): the repository files the pages link to, in the site.

The pages live in docs/ and link to the repository's other files with relative links
(`../BENCHMARKS.md`, `../examples/2d/comb.poly`), which work on the repository's web view.
mkdocs only knows the files under docs/, so with --strict such a link would fail the build.
These hooks give every file a place in the site, docs/X at X and any other repository file
P at P (so BENCHMARKS.md sits beside the pages, and its own links, such as
bench/scaling.svg and docs/ALGORITHMS.md, keep working), add the linked files (and, for a
linked Markdown file, the files it links to) to the site, and rewrite each relative link of
a page to its target's place in the site. Links are not checked here: scripts/check_docs.py
does that on the sources, and mkdocs --strict on the site.
"""
import os
import posixpath
import re

from mkdocs.structure.files import File

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# [text](target) and ![alt](target), outside code; the target up to a space or ')'.
LINK = re.compile(r"(!?\[[^\]]*\]\()([^)\s]+)")
FENCE = re.compile(r"^\s*```")


def _site_path(repo_path):
    """Where a repository file (a path relative to ROOT, '/'-separated) sits in the site."""
    return repo_path[len("docs/"):] if repo_path.startswith("docs/") else repo_path


def _relative_targets(text):
    """(match, target path, #fragment) of the relative links of a Markdown text, outside
    fenced code blocks and inline code."""
    fence = False
    for line in text.split("\n"):
        if FENCE.match(line):
            fence = not fence
            continue
        if fence:
            continue
        unquoted = re.sub(r"`[^`]*`", lambda m: " " * len(m.group(0)), line)
        for m in LINK.finditer(unquoted):
            target = m.group(2)
            if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith(("#", "/")):
                continue
            path, _, fragment = target.partition("#")
            yield path, fragment


def _repo_path(page_repo_path, target):
    return posixpath.normpath(posixpath.join(posixpath.dirname(page_repo_path), target))


def on_files(files, config):
    known = {f.src_uri for f in files}
    todo = ["docs/" + f.src_uri for f in files if f.src_uri.endswith(".md")]
    seen = set(todo)
    while todo:
        page = todo.pop()
        with open(os.path.join(ROOT, page), encoding="utf-8") as f:
            text = f.read()
        for path, _ in _relative_targets(text):
            repo = _repo_path(page, path)
            if repo.startswith("..") or not os.path.isfile(os.path.join(ROOT, repo)):
                continue  # outside the repository, or missing: check_docs.py reports it
            site = _site_path(repo)
            if site not in known:
                f = File(site, ROOT if site == repo else config["docs_dir"],
                         config["site_dir"], config["use_directory_urls"])
                if posixpath.basename(site) == "README.md":
                    # mkdocs makes every README.md an index.html: the top README would
                    # replace the home page (docs/index.md). It is README.html instead.
                    f.name = "README"
                    f.dest_uri = f.url = site[:-len(".md")] + ".html"
                    f.abs_dest_path = os.path.normpath(os.path.join(config["site_dir"], f.dest_uri))
                files.append(f)
                known.add(site)
            if repo.endswith(".md") and repo not in seen:
                seen.add(repo)
                todo.append(repo)
    return files


def on_page_markdown(markdown, page, config, files):
    abs_src = os.path.abspath(page.file.abs_src_path)
    page_repo = os.path.relpath(abs_src, ROOT).replace(os.sep, "/")
    page_site = _site_path(page_repo)

    def rewrite(m):
        path, _, fragment = m.group(2).partition("#")
        if re.match(r"^[a-z][a-z0-9+.-]*:", m.group(2)) or not path or path.startswith("/"):
            return m.group(0)
        site = _site_path(_repo_path(page_repo, path))
        new = posixpath.relpath(site, posixpath.dirname(page_site) or ".")
        return m.group(1) + new + ("#" + fragment if fragment else "")

    out, fence = [], False
    for line in markdown.split("\n"):
        if FENCE.match(line):
            fence = not fence
        elif not fence and "`" not in line:
            line = LINK.sub(rewrite, line)
        elif not fence:
            # Rewrite outside inline code only.
            pieces = re.split(r"(`[^`]*`)", line)
            line = "".join(p if p.startswith("`") else LINK.sub(rewrite, p) for p in pieces)
        out.append(line)
    return "\n".join(out)
