# SPDX-License-Identifier: GPL-3.0-or-later
# The user guide and reference (docs/*.md), built by `make docs` into build/docs with
# `mkdocs build --strict` (Debian's mkdocs 1.4); the C++ API reference (Doxygen, Doxyfile)
# goes into build/docs/api. The hook brings the repository files the pages link to
# (BENCHMARKS.md, bench/, examples/) into the site, so that the same relative links work
# on the repository's web view and in the built site (docs/testing.md, "The documentation").
site_name: delfs
site_description: Local feature size of 2D and 3D PLCs by Delaunay refinement (Rand and Walkington)
docs_dir: docs
theme:
  name: mkdocs
  highlightjs: false
use_directory_urls: false
hooks:
  - scripts/mkdocs_hooks.py
markdown_extensions:
  - toc:
      permalink: false
  - tables
  - fenced_code
nav:
  - Home: index.md
  - README, the five-minute tour: README.md
  - User guide:
      - Install and build: install.md
      - The command line: cli.md
      - Input formats: formats.md
      - Output files: outputs.md
      - The thin-spot report: report.md
      - Pictures and the viewer: pictures.md
      - Sizing function: sizing.md
      - Meshing with delfs's sizes: meshers.md
      - Using delfs from Python: python.md
      - Using delfs from C++: cpp.md
      - Errors and limits: errors.md
  - Reference:
      - Notes on the algorithm: algorithm.md
      - How delfs reads the paper: ALGORITHMS.md
      - Performance: performance.md
      - Benchmarks: BENCHMARKS.md
      - Tests: testing.md
