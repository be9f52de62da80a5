// SPDX-License-Identifier: GPL-3.0-or-later
/// \file cancel.h
/// Stopping a run from Python: the cancel flag the library polls (RunHooks::cancel,
/// Estimate2dOptions::cancel, Estimate3dOptions::cancel; the run stops within a second
/// with RunStatus::kCancelled and a partial result), set by Ctrl-C or by the progress
/// callback.
///
/// Ctrl-C: while a run started from the main thread is in C++ (without the GIL), a C-level
/// SIGINT handler replaces Python's and sets the flag; Python's handler is restored when
/// the run returns. One Ctrl-C: the partial result, marked cancelled, and a RuntimeWarning
/// saying so. A second Ctrl-C (or one the run ended before acting on): KeyboardInterrupt
/// as soon as the run returns. Runs from other threads, and programs that installed a
/// SIGINT handler of their own, keep Python's handling (KeyboardInterrupt, or the
/// program's handler, once the run is over).
///
/// The progress callback, progress(step, vertices, queued, seconds), is called with the
/// GIL held. It returning False cancels the run the same way (no warning: the program
/// asked); an exception it raises cancels the run too and is raised when the run returns.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <memory>
#include <optional>
#include <utility>

#include "delfs/run.h"

namespace delfs::python {

namespace py = pybind11;

/// While alive, on the main thread and with Python's own SIGINT handling in place, SIGINT
/// sets `cancel` instead of raising KeyboardInterrupt. Made with the GIL held.
class SigintScope {
 public:
  explicit SigintScope(std::atomic<bool>& cancel);
  ~SigintScope();
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;
  /// Puts Python's handler back; returns how many SIGINTs arrived meanwhile.
  int restore();

 private:
  struct Saved;
  std::unique_ptr<Saved> saved_;  // null when nothing was installed
};

/// One run's cancel flag and progress callback, at addresses that stay put (the library's
/// options point at both). Made and used with the GIL held.
class CancelControl {
 public:
  /// `progress`: None or a callable (checked by the caller).
  explicit CancelControl(py::object progress) : callback_(std::move(progress)) {}
  CancelControl(const CancelControl&) = delete;
  CancelControl& operator=(const CancelControl&) = delete;

  /// Points the library's hooks or options (RunHooks, Estimate2dOptions or
  /// Estimate3dOptions) at the flag and the callback.
  template <class Options>
  void connect(Options& options) {
    options.cancel = &cancel_;
    if (!callback_.is_none()) options.progress = [this](const Progress& p) { report(p); };
  }

  /// body() without the GIL, Ctrl-C cancelling it meanwhile. Returns what body returns.
  template <class Body>
  auto run(Body&& body) {
    SigintScope sigint(cancel_);
    std::optional<decltype(body())> out;
    {
      py::gil_scoped_release nogil;
      out.emplace(body());
    }
    interrupts_ = sigint.restore();
    return std::move(*out);
  }

  /// After run(), once its result is kept: raises KeyboardInterrupt (a second Ctrl-C, or
  /// one the run did not act on), or the callback's exception; warns when one Ctrl-C
  /// cancelled the run. `status` is the run's status now.
  void conclude(RunStatus status);

 private:
  void report(const Progress& p);  // called by the library, without the GIL
  void stop();

  std::atomic<bool> cancel_{false};
  py::object callback_;
  std::unique_ptr<py::error_already_set> error_;  // raised by the callback
  bool stopped_by_callback_ = false;
  int interrupts_ = 0;
};

}  // namespace delfs::python
