# SPDX-License-Identifier: GPL-3.0-or-later
"""The documentation (docs/testing.md, "The documentation"): README.md and docs/*.md have no
broken link, anchor or figure without its command (scripts/check_docs.py); the user guide
builds with `mkdocs build --strict`, and its heading ids are the ones the checker computes;
Doxygen reads the public headers without a warning; the C++ page's links into the API
reference resolve in the built site. Everything is built in a temporary folder, never in
the source tree (a few seconds).

Without mkdocs or doxygen (Debian's packages, scripts/install-deps.sh) the tests that need
them are skipped, saying why; under CI (CI=true) they fail instead.
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(SOURCE_DIR / "scripts"))
import check_docs  # noqa: E402

PAGES = sorted(p.name for p in (SOURCE_DIR / "docs").glob("*.md"))


def need(tool):
    path = shutil.which(tool)
    if path:
        return path
    why = f"{tool} is not installed (Debian package {tool}; scripts/install-deps.sh installs it)"
    if os.environ.get("CI") == "true":
        pytest.fail(f"{why} (CI=true: it must be)")
    pytest.skip(why)


def build_site(out):
    mkdocs = need("mkdocs")
    p = subprocess.run([mkdocs, "build", "--strict", "-f", str(SOURCE_DIR / "mkdocs.yml"), "-d", str(out)],
                       capture_output=True, text=True, cwd=SOURCE_DIR)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "WARNING" not in p.stderr, p.stderr
    return out


def build_api(out):
    doxygen = need("doxygen")
    config = (SOURCE_DIR / "Doxyfile").read_text() + f"\nOUTPUT_DIRECTORY = {out}\n"
    p = subprocess.run([doxygen, "-"], input=config, capture_output=True, text=True, cwd=SOURCE_DIR)
    assert p.returncode == 0, p.stdout + p.stderr
    return p


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs") / "site"
    build_site(out)
    return out


def test_readme_and_docs_have_no_broken_link_anchor_or_bare_figure():
    starts = [SOURCE_DIR / "README.md"] + [SOURCE_DIR / "docs" / p for p in PAGES]
    problems, _, docs = check_docs.check([str(p) for p in starts])
    assert problems == []
    assert str(SOURCE_DIR / "BENCHMARKS.md") in docs  # linked, so checked too
    assert sum(1 for d in docs.values() for _ in d.links()) > 50


def test_the_checker_reports_each_kind_of_problem(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "other.md").write_text("# Other page\n\n## The `--top K` option\n\ntext\n")
    (tmp_path / "pic.svg").write_text("<svg/>")
    (tmp_path / "README.md").write_text(
        "# Title\n\n## A section\n\n"
        "[fine](docs/other.md#other-page) [fine too](#a-section)\n"
        "[missing file](docs/nothere.md) [missing anchor](docs/other.md#no-such-heading)\n"
        "[GitHub only](docs/other.md#the---top-k-option) [site only](docs/other.md#the-top-k-option)\n"
        "`[in code](nowhere.md)`\n\n"
        "```sh\n[in a block](nowhere.md)\n```\n\n"
        "## Pictures\n\n![no command](pic.svg)\n\n## With its command\n\n"
        "![has one](pic.svg)\n\n```sh\ndelfs estimate x.poly\n```\n")
    problems, _, _ = check_docs.check([str(tmp_path / "README.md")])
    text = "\n".join(problems)
    assert len(problems) == 5, text
    assert "README.md:6: the link docs/nothere.md names no file" in text
    assert "README.md:6: the anchor #no-such-heading of docs/other.md#no-such-heading names no heading" in text
    assert "#the---top-k-option of docs/other.md#the---top-k-option names a heading on GitHub only" in text
    assert "#the-top-k-option of docs/other.md#the-top-k-option names a heading in the site only" in text
    assert "README.md:16: the figure pic.svg has no command beside it" in text
    # The command line says the same, with exit code 1.
    p = subprocess.run([sys.executable, str(SOURCE_DIR / "scripts" / "check_docs.py"), str(tmp_path / "README.md")],
                       capture_output=True, text=True)
    assert p.returncode == 1 and p.stdout.count("\n") == 5, p.stdout + p.stderr


def test_the_site_builds_strict_with_the_ids_the_checker_computes(site):
    for page in PAGES:
        html = (site / page.replace(".md", ".html")).read_text()
        ids = set(re.findall(r'<h[1-6] id="([^"]*)"', html))
        assert ids == check_docs.Doc(str(SOURCE_DIR / "docs" / page)).mkdocs, page
    # The repository files the pages link to are in the site (scripts/mkdocs_hooks.py).
    assert (site / "BENCHMARKS.html").is_file()
    assert (site / "README.html").is_file() and "User guide" in (site / "index.html").read_text()
    assert (site / "bench" / "scaling.svg").is_file()
    nav = (SOURCE_DIR / "mkdocs.yml").read_text()
    for page in PAGES:
        assert f": {page}" in nav, f"{page} is not in mkdocs.yml's nav"


def test_every_link_of_the_built_site_resolves(site):
    # The links as mkdocs and the hook (scripts/mkdocs_hooks.py) rewrote them, in the HTML:
    # each relative href/src names a file of the site, and each #anchor an id of its page.
    ids, checked = {}, 0
    for page in sorted(site.rglob("*.html")):
        html = page.read_text(errors="replace")
        for m in re.finditer(r'\b(?:href|src)="([^"]*)"', html):
            url = m.group(1)
            if re.match(r"^[a-z][a-z0-9+.-]*:|^/", url) or url.startswith("api/"):
                continue
            path, _, anchor = url.partition("#")
            dest = (page.parent / path).resolve() if path else page
            assert dest.exists(), f"{page.relative_to(site)}: {url}"
            if anchor and dest.suffix == ".html":
                if dest not in ids:
                    ids[dest] = set(re.findall(r'\bid="([^"]*)"', dest.read_text(errors="replace")))
                assert anchor in ids[dest], f"{page.relative_to(site)}: {url}"
            checked += 1
    assert checked > 500


def test_doxygen_reads_the_public_headers_without_a_warning(tmp_path):
    p = build_api(tmp_path)
    assert (p.stdout + p.stderr).strip() == "", p.stdout + p.stderr  # QUIET: warnings only
    api = tmp_path / "api"
    assert (api / "index.html").is_file()
    for header in sorted((SOURCE_DIR / "include" / "delfs").glob("*.h")):
        page = api / (header.name.replace("_", "__").replace(".h", "_8h.html"))
        assert page.is_file(), f"no page for {header.name}"
    # A documented class with its documentation, not an empty page.
    assert "Algorithm4" in (api / "annotated.html").read_text()


def test_the_cpp_page_links_resolve_in_the_built_site(site):
    build_api(site)
    problems, unchecked, _ = check_docs.check([str(SOURCE_DIR / "docs" / "cpp.md")], str(site))
    assert problems == [] and unchecked == []
    assert re.search(r'href="api/index.html"', (site / "cpp.html").read_text())
