// SPDX-License-Identifier: GPL-3.0-or-later
/// \file assert.h
/// Internal invariants. DELFS_ASSERT is always on and cheap; DELFS_EXPENSIVE_CHECK runs
/// only in debug builds (for example a triangulation's is_valid()). A failure is a bug in
/// delfs, never the user's input: it aborts with the place and the condition.
#pragma once

#include <cstdio>
#include <cstdlib>

#define DELFS_ASSERT(cond)                                                              \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "delfs: internal error at %s:%d: %s\n", __FILE__, __LINE__, \
                   #cond);                                                              \
      std::abort();                                                                     \
    }                                                                                   \
  } while (false)

#ifdef NDEBUG
#define DELFS_EXPENSIVE_CHECK(cond) \
  do {                              \
  } while (false)
#else
#define DELFS_EXPENSIVE_CHECK(cond) DELFS_ASSERT(cond)
#endif
