// SPDX-License-Identifier: GPL-3.0-or-later
/// \file output_stream.h
/// Where the writers of write.h put their bytes (delfs::io): an OutputStream is a buffered
/// byte sink. Two sinks come with delfs: StringOutputStream (the bytes in memory, for the
/// string-returning writers) and AtomicFileStream (a file that appears under its name only
/// once complete). A writer streams, so a file of any size is written without holding it
/// in memory.
#pragma once

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace delfs {

/// Thrown by OutputStream::write once the stream's stop flag is set (stop_when): the
/// writer of a large file ends at once instead of formatting it to the end.
struct OutputStopped : std::runtime_error {
  OutputStopped() : std::runtime_error("stopped") {}
};

/// A buffered byte sink. write() collects bytes in a buffer and hands them to the sink
/// (consume) in large pieces; a piece at least as large as the buffer goes to the sink
/// directly, without a copy. A sink that fails records why (error()) and drops every
/// later byte, so a writer need not check after every write: the owner of the sink asks
/// once, at the end.
class OutputStream {
 public:
  OutputStream(const OutputStream&) = delete;
  OutputStream& operator=(const OutputStream&) = delete;
  virtual ~OutputStream() = default;

  /// Appends `bytes` (any bytes: text or binary).
  void write(std::string_view bytes);
  /// Hands the buffered bytes to the sink.
  void flush();
  /// Once *flag is true, the next write() fails the stream ("stopped") and throws
  /// OutputStopped (later writes, as after any failure, do nothing). nullptr: never.
  void stop_when(const std::atomic<bool>* flag) { stop_ = flag; }
  /// True once the sink failed; error() then says why (strerror's text, e.g. "No space
  /// left on device").
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

 protected:
  OutputStream() = default;
  /// Receives the next bytes, in order. Called only while the sink has not failed; a sink
  /// that cannot take them calls fail().
  virtual void consume(std::string_view bytes) = 0;
  /// Records the sink's failure (the first reason is kept) and drops the buffered bytes.
  void fail(std::string reason);

 private:
  static constexpr std::size_t kBufferSize = std::size_t{1} << 16;
  std::string buffer_;
  std::string error_;
  const std::atomic<bool>* stop_ = nullptr;
};

/// The bytes in memory.
class StringOutputStream final : public OutputStream {
 public:
  StringOutputStream() = default;
  /// Everything written so far (flushes first).
  const std::string& str();
  /// Everything written so far, moved out; the stream is then empty.
  std::string take();

 protected:
  void consume(std::string_view bytes) override { text_.append(bytes); }

 private:
  std::string text_;
};

/// A file written atomically. The bytes go to a temporary file in the same folder, hidden
/// and unique to the process (DIR/.NAME.tmp-PID-N for DIR/NAME); commit() closes it and
/// renames it onto `path` only when every byte was written and the file closed without an
/// error. On any error (full disk, file size limit, I/O error) and when the stream is
/// destroyed without commit(), the temporary is removed and the file at `path`, if any, is
/// left as it was. So a reader of `path` sees either the old complete file or the new
/// complete one, never a truncated one, also when the process is killed while writing
/// (rename(2) is atomic on POSIX; a Ctrl-C handler calls remove_temporary_outputs(),
/// outputs.h, so that no temporary is left behind either).
///
/// No fsync: the promise covers a killed process and a full disk, not a power cut (after
/// which the new name may hold an incomplete file on some file systems).
///
/// A `path` that exists and is not a regular file (/dev/stdout, a pipe) is written
/// directly, without a temporary: it cannot be replaced.
class AtomicFileStream final : public OutputStream {
 public:
  /// Opens the temporary (failed() when it could not be created).
  explicit AtomicFileStream(std::string path);
  ~AtomicFileStream() override;
  /// Finishes the file: flushes, closes and renames the temporary onto path(). Returns
  /// the empty string, or one sentence naming the file and the reason ("cannot write
  /// out/part.vtu: No space left on device."), the temporary then removed. Once only.
  std::string commit();
  /// Gives up: removes the temporary (the destructor does this too).
  void abandon();
  const std::string& path() const { return path_; }
  /// The temporary's name (empty when writing directly, or once committed or abandoned).
  const std::string& temporary_path() const { return temporary_; }

 protected:
  void consume(std::string_view bytes) override;

 private:
  std::string path_, target_, temporary_;  // target_: path_ with a symbolic link followed
  int fd_ = -1;
  int slot_ = -1;  // in the registry of open temporaries (remove_temporary_outputs)
};

}  // namespace delfs
