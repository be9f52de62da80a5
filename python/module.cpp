// SPDX-License-Identifier: GPL-3.0-or-later
// The Python module `delfs` (pybind11): PLCs in and results out as numpy arrays, errors as
// Python exceptions carrying the command line's sentence. docs/python.md, "Using delfs from
// Python", lists the API. The module only converts between Python and the library's public
// headers (include/delfs/*.h) and decides nothing about geometry; each part is a file of
// its own (bindings.h).
//
// Threads: estimate, the steps of a step run, check and report run without the GIL; the
// progress callback takes it back for the duration of each call. The library keeps no
// global state, so several estimates may run at once in different Python threads.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "delfs/version.h"

PYBIND11_MODULE(delfs, m) {
  using namespace delfs::python;
  m.doc() =
      "Local feature size of piecewise linear complexes by Delaunay refinement (Rand and "
      "Walkington): PLCs in, numpy arrays out. See docs/python.md, 'Using delfs from Python'.";
  m.attr("__version__") = DELFS_VERSION_STRING;
  bind_errors(m);
  bind_plc(m);
  bind_result(m);
  bind_run(m);
  bind_steps(m);
  bind_check(m);
  bind_report(m);
}
