# SPDX-License-Identifier: GPL-3.0-or-later
"""The driver of `make bench` (bench/run.py), by concern:

- cli: the command line, the Config it makes, and the run's flow (measure, resume, redo,
  report only);
- config: the Config every other module is given (paths, binaries, options);
- process: running one measured process (wall time, peak memory);
- inputs: the inputs measured and how each is made;
- binaries: the delfs-bench and delfs binaries measured, and the before build;
- measure: one input's row (every figure of it);
- figures: reading delfs-bench's JSON and the rows;
- fits: fitted and interpolated figures (time exponent, oracle ratio);
- goals: issue 11's goal figures and their verdicts;
- formats, tables: table cells and tables;
- profiles: perf and heaptrack profiles;
- svg: bench/scaling.svg;
- report: BENCHMARKS.md, from the pieces of bench/BENCHMARKS.md.in.
"""
