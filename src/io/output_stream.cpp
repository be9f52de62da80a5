// SPDX-License-Identifier: GPL-3.0-or-later
// Byte sinks for the writers (output_stream.h) and the registry of the temporary files
// that are open, which a signal handler empties (outputs.h, remove_temporary_outputs).
#include "delfs/output_stream.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>
#include <utility>

#include "delfs/outputs.h"

namespace delfs {

namespace {

// The registry is plain static storage so that remove_temporary_outputs, called from a
// signal handler, only reads memory and calls unlink(2), both async-signal-safe. A slot
// is free (0), being filled (1: the handler skips it) or holds an open temporary (2).
constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;
struct Slot {
  std::atomic<int> state{0};
  char path[kPathBytes];
};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slots");
Slot g_slots[kSlots];
std::atomic<unsigned long long> g_temporaries{0};

enum : int { kFree = 0, kFilling = 1, kOpen = 2 };

int register_temporary(const std::string& path) {
  if (path.size() >= kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(kOpen, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_slots[slot].state.store(kFree, std::memory_order_release);
}

/// strerror's text, thread-safe (two files may be written at once, outputs.h).
std::string reason(int error) { return std::error_code(error, std::generic_category()).message(); }

/// The file a path names: a symbolic link is followed, so that writing through it
/// replaces the file it points to and keeps the link, as writing in place did.
std::string link_target(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
  char resolved[PATH_MAX];
  if (::realpath(path.c_str(), resolved) == nullptr) return path;
  return resolved;
}

}  // namespace

void remove_temporary_outputs() noexcept {
  for (Slot& slot : g_slots) {
    if (slot.state.load(std::memory_order_acquire) == kOpen) ::unlink(slot.path);
  }
}

// --- OutputStream ---

void OutputStream::write(std::string_view bytes) {
  if (failed()) return;
  if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) {
    fail("stopped");
    throw OutputStopped();
  }
  if (buffer_.size() + bytes.size() <= kBufferSize) {
    if (buffer_.capacity() < kBufferSize) buffer_.reserve(kBufferSize);
    buffer_.append(bytes);
    return;
  }
  flush();
  if (failed()) return;
  if (bytes.size() >= kBufferSize) {
    consume(bytes);
  } else {
    buffer_.append(bytes);
  }
}

void OutputStream::flush() {
  if (failed() || buffer_.empty()) return;
  consume(buffer_);
  buffer_.clear();
}

void OutputStream::fail(std::string why) {
  if (error_.empty()) error_ = why.empty() ? std::string("unknown error") : std::move(why);
  buffer_.clear();
  buffer_.shrink_to_fit();
}

// --- StringOutputStream ---

const std::string& StringOutputStream::str() {
  flush();
  return text_;
}

std::string StringOutputStream::take() {
  flush();
  return std::exchange(text_, {});
}

// --- AtomicFileStream ---

AtomicFileStream::AtomicFileStream(std::string path)
    : path_(std::move(path)), target_(link_target(path_)) {
  const std::string& target = target_;
  struct stat st;
  const bool exists = ::stat(target.c_str(), &st) == 0;
  if (exists && !S_ISREG(st.st_mode)) {
    // A device or a pipe: written in place (it cannot be replaced by a rename).
    fd_ = ::open(target.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) fail(reason(errno));
    return;
  }
  const std::size_t slash = target.rfind('/');
  const std::string folder = slash == std::string::npos ? "" : target.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? target : target.substr(slash + 1);
  temporary_ = folder + "." + name + ".tmp-" + std::to_string(::getpid()) + "-" +
               std::to_string(g_temporaries.fetch_add(1));
  // Registered before it exists, so that no moment has the file on disk and unknown to
  // the signal handler.
  slot_ = register_temporary(temporary_);
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    fail(reason(errno));
    unregister_temporary(std::exchange(slot_, -1));
    temporary_.clear();
  } else if (exists) {
    // The new file replaces the old one with the old one's permissions, as writing in
    // place kept them.
    ::fchmod(fd_, st.st_mode & 07777);
  }
}

AtomicFileStream::~AtomicFileStream() { abandon(); }

void AtomicFileStream::consume(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(reason(errno));
      return;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

std::string AtomicFileStream::commit() {
  flush();
  if (fd_ >= 0) {
    // Linux releases the descriptor even when close is interrupted.
    if (::close(fd_) != 0 && errno != EINTR && !failed()) fail(reason(errno));
    fd_ = -1;
  } else if (!failed()) {
    fail("the file was already committed");
  }
  if (!failed() && !temporary_.empty()) {
    if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
      fail(reason(errno));
    } else {
      temporary_.clear();
    }
  }
  abandon();
  return failed() ? "cannot write " + path_ + ": " + error() + "." : std::string();
}

void AtomicFileStream::abandon() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (!temporary_.empty()) {
    ::unlink(temporary_.c_str());
    temporary_.clear();
  }
  unregister_temporary(std::exchange(slot_, -1));
}

}  // namespace delfs
