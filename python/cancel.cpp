// SPDX-License-Identifier: GPL-3.0-or-later
// Ctrl-C and the progress callback cancelling a run (cancel.h).
#include "cancel.h"

#include <csignal>
#include <string>
#include <utility>

#if defined(__unix__) || defined(__APPLE__)
#include <signal.h>
#define DELFS_PYTHON_SIGACTION 1
#endif

namespace delfs::python {

namespace {

// What the signal handler touches: lock-free atomics only (async-signal-safe).
std::atomic<std::atomic<bool>*> g_cancel{nullptr};
std::atomic<int> g_interrupts{0};
static_assert(std::atomic<std::atomic<bool>*>::is_always_lock_free);
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

void on_sigint(int) {
  g_interrupts.fetch_add(1, std::memory_order_relaxed);
  if (std::atomic<bool>* cancel = g_cancel.load(std::memory_order_relaxed)) {
    cancel->store(true, std::memory_order_relaxed);
  }
}

/// Python runs signal handlers on the main thread only: a run on another thread leaves
/// Ctrl-C to whatever the main thread is doing.
bool on_main_thread() {
  py::object main = py::module_::import("threading").attr("main_thread")();
  return PyThread_get_thread_ident() == main.attr("ident").cast<unsigned long>();
}

/// Python's own handler is in place (not SIG_IGN, SIG_DFL or the program's handler).
bool python_handles_sigint() {
  py::module_ signal = py::module_::import("signal");
  return signal.attr("getsignal")(SIGINT).is(signal.attr("default_int_handler"));
}

}  // namespace

#ifdef DELFS_PYTHON_SIGACTION

struct SigintScope::Saved {
  struct sigaction python_action {};
  std::atomic<bool>* outer_cancel = nullptr;  // a run nested in a progress callback's
  int outer_interrupts = 0;
};

SigintScope::SigintScope(std::atomic<bool>& cancel) {
  if (!on_main_thread() || !python_handles_sigint()) return;
  auto saved = std::make_unique<Saved>();
  saved->outer_cancel = g_cancel.exchange(&cancel);
  saved->outer_interrupts = g_interrupts.exchange(0);
  struct sigaction action {};
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  if (sigaction(SIGINT, &action, &saved->python_action) != 0) {
    g_cancel.store(saved->outer_cancel);
    g_interrupts.store(saved->outer_interrupts);
    return;
  }
  saved_ = std::move(saved);
}

int SigintScope::restore() {
  if (!saved_) return 0;
  sigaction(SIGINT, &saved_->python_action, nullptr);
  const int interrupts = g_interrupts.exchange(saved_->outer_interrupts);
  g_cancel.store(saved_->outer_cancel);
  saved_.reset();
  return interrupts;
}

#else  // no sigaction: Python's handling throughout

struct SigintScope::Saved {};
SigintScope::SigintScope(std::atomic<bool>&) {}
int SigintScope::restore() { return 0; }

#endif

SigintScope::~SigintScope() { restore(); }

void CancelControl::stop() {
  stopped_by_callback_ = true;
  cancel_.store(true);
}

void CancelControl::report(const Progress& p) {
  if (stopped_by_callback_) return;
  py::gil_scoped_acquire gil;
  try {
    // A signal Python itself handles (a run off the main thread, a program's own handler).
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    py::object go_on = callback_(std::string(p.step), p.vertices, p.queued, p.seconds);
    if (go_on.ptr() == Py_False) stop();
  } catch (py::error_already_set& e) {
    error_ = std::make_unique<py::error_already_set>(std::move(e));
    stop();
  }
}

void CancelControl::conclude(RunStatus status) {
  const int interrupts = std::exchange(interrupts_, 0);
  const bool cancelled = status == RunStatus::kCancelled;
  if (interrupts >= 2 || (interrupts == 1 && !cancelled)) {
    // Not (only) a request to stop the run: Python's KeyboardInterrupt, now. A flag the
    // run did not act on must not stop a later step of the same run.
    if (!cancelled && !stopped_by_callback_) cancel_.store(false);
    error_.reset();
    PyErr_SetInterrupt();
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  if (error_) {
    py::error_already_set e = std::move(*error_);
    error_.reset();
    throw e;
  }
  if (interrupts == 1 && cancelled &&
      PyErr_WarnEx(PyExc_RuntimeWarning,
                                      "delfs: interrupted (Ctrl-C): the run stopped early and "
                                      "the result is partial (status 'cancelled'); a second "
                                      "Ctrl-C raises KeyboardInterrupt",
                                      1) != 0) {
    throw py::error_already_set();
  }
}

}  // namespace delfs::python
