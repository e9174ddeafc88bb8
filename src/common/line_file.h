// Output files that are whole at every instant.
//
// LineFile: a text file written line by line from a buffer of its own with
// write(2), only ever whole lines (a line reaches the file when it is ended
// and the buffer is written: when it holds kFlushBytes, on flush() and on
// close()). Every write and the close are checked: a failure throws IoError
// naming the file and the system's reason, after cutting the file back to
// its last whole line (a write that fills the disk or meets the file-size
// limit half-way leaves no half row). A run that stops on an error or a
// signal calls abandon() (or lets the destructor do it): the lines ended so
// far are written when the disk allows, the unfinished one is dropped.
//
// write_file_atomically: a whole file under a temporary name in the same
// folder ("NAME.tmp.PID"), renamed over NAME when complete, so NAME is
// either absent, the old file or the new one.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "common/error.h"

namespace rvd {

class LineFile {
 public:
  // Buffered bytes that trigger a write: large enough that the system calls
  // cost nothing next to the formatting, small enough to lose little on a
  // SIGKILL.
  static constexpr std::size_t kFlushBytes = 64 * 1024;

  LineFile() = default;
  LineFile(LineFile&& other) noexcept;
  LineFile& operator=(LineFile&& other) noexcept;
  LineFile(const LineFile&) = delete;
  LineFile& operator=(const LineFile&) = delete;
  ~LineFile();  // abandon()

  // Creates or truncates the file; IoError if it cannot.
  void open(const std::filesystem::path& path);
  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

  // Text of the current line; nothing reaches the file before end_line().
  void append(std::string_view text) { buffer_.append(text); }
  void append(char c) { buffer_.push_back(c); }
  // True while the current line has no text yet.
  bool line_empty() const { return buffer_.size() == line_start_; }
  void end_line() {
    buffer_.push_back('\n');
    line_start_ = buffer_.size();
    if (line_start_ >= kFlushBytes) write_lines();
  }

  // Writes every ended line now.
  void flush() { write_lines(); }
  // flush(), then close(2), both checked.
  void close();
  // On an error path: writes the ended lines if it can, drops an unfinished
  // one, closes; never throws.
  void abandon() noexcept;

 private:
  void write_lines();
  [[noreturn]] void fail(const std::string& doing, int err);

  int fd_ = -1;
  std::string path_;
  std::string buffer_;
  std::size_t line_start_ = 0;  // end of the last ended line in buffer_
  off_t written_ = 0;           // bytes in the file, every one of them a whole line
  bool failed_ = false;         // after an error nothing more is written
};

// The name a file is written under before its rename ("NAME.tmp.PID").
std::filesystem::path temporary_name(const std::filesystem::path& file);

// Writes `text` to `file` (created or truncated) and closes it, checked:
// IoError on any failure.
void write_file(const std::filesystem::path& file, std::string_view text);

// Writes `text` to temporary_name(file), then renames it over `file`;
// IoError (and no temporary left) on any failure.
void write_file_atomically(const std::filesystem::path& file, std::string_view text);

// "PATH: cannot DOING (REASON)" as an IoError, REASON from errno value err.
IoError io_error(const std::string& path, const std::string& doing, int err);

}  // namespace rvd
