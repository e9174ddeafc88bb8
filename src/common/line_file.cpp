#include "common/line_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>
#include <utility>

namespace rvd {

namespace {

// Writes all of data to fd, looping over partial writes and EINTR. Returns
// 0, or the errno of the failure with `done` the bytes that did go out.
int write_all(int fd, const char* data, std::size_t size, std::size_t& done) {
  done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    // write(2) returning 0 for a non-empty buffer makes no progress: the
    // device is full in all but name.
    return n < 0 ? errno : ENOSPC;
  }
  return 0;
}

int open_for_writing(const std::string& path) {
  for (;;) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EINTR) return fd;
  }
}

}  // namespace

IoError io_error(const std::string& path, const std::string& doing, int err) {
  return IoError(path + ": cannot " + doing + " (" + std::generic_category().message(err) + ")");
}

// --- LineFile ----------------------------------------------------------------

LineFile::LineFile(LineFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      path_(std::move(other.path_)),
      buffer_(std::move(other.buffer_)),
      line_start_(std::exchange(other.line_start_, 0)),
      written_(std::exchange(other.written_, 0)),
      failed_(std::exchange(other.failed_, false)) {}

LineFile& LineFile::operator=(LineFile&& other) noexcept {
  if (this != &other) {
    abandon();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    buffer_ = std::move(other.buffer_);
    line_start_ = std::exchange(other.line_start_, 0);
    written_ = std::exchange(other.written_, 0);
    failed_ = std::exchange(other.failed_, false);
  }
  return *this;
}

LineFile::~LineFile() {
  abandon();
}

void LineFile::open(const std::filesystem::path& path) {
  abandon();
  path_ = path.string();
  buffer_.clear();
  buffer_.reserve(kFlushBytes + 4096);
  line_start_ = 0;
  written_ = 0;
  failed_ = false;
  fd_ = open_for_writing(path_);
  if (fd_ < 0) throw io_error(path_, "open for writing", errno);
}

void LineFile::fail(const std::string& doing, int err) {
  failed_ = true;
  throw io_error(path_, doing, err);
}

void LineFile::write_lines() {
  if (fd_ < 0 || failed_ || line_start_ == 0) return;
  std::size_t done = 0;
  const int err = write_all(fd_, buffer_.data(), line_start_, done);
  if (err != 0) {
    // Keep the whole lines that made it and cut the rest, so the file
    // still ends with a whole line (shrinking needs no space).
    const std::size_t last_newline = done == 0 ? std::string::npos : buffer_.rfind('\n', done - 1);
    const std::size_t keep = last_newline == std::string::npos ? 0 : last_newline + 1;
    written_ += static_cast<off_t>(keep);
    (void)::ftruncate(fd_, written_);
    fail("write", err);
  }
  written_ += static_cast<off_t>(line_start_);
  buffer_.erase(0, line_start_);
  line_start_ = 0;
}

void LineFile::close() {
  if (fd_ < 0) return;
  write_lines();
  const int fd = std::exchange(fd_, -1);
  // close(2) may report a deferred write error; it is not retried on EINTR
  // (Linux has released the descriptor by then).
  if (::close(fd) != 0 && errno != EINTR) fail("close", errno);
  buffer_.clear();
  line_start_ = 0;
}

void LineFile::abandon() noexcept {
  if (fd_ < 0) return;
  try {
    write_lines();
  } catch (...) {
    // The error path that called this reports its own error.
  }
  ::close(std::exchange(fd_, -1));
  buffer_.clear();
  line_start_ = 0;
}

// --- Whole files -------------------------------------------------------------

std::filesystem::path temporary_name(const std::filesystem::path& file) {
  return file.string() + ".tmp." + std::to_string(::getpid());
}

namespace {

// 0, or the errno of the first failure of the write or the close.
int write_and_close(const std::string& path, std::string_view text, int& open_error) {
  open_error = 0;
  const int fd = open_for_writing(path);
  if (fd < 0) {
    open_error = errno;
    return open_error;
  }
  std::size_t done = 0;
  int err = write_all(fd, text.data(), text.size(), done);
  if (::close(fd) != 0 && err == 0 && errno != EINTR) err = errno;
  return err;
}

}  // namespace

void write_file(const std::filesystem::path& file, std::string_view text) {
  int open_error = 0;
  if (const int err = write_and_close(file.string(), text, open_error)) {
    throw io_error(file.string(), open_error ? "open for writing" : "write", err);
  }
}

void write_file_atomically(const std::filesystem::path& file, std::string_view text) {
  const std::string tmp = temporary_name(file).string();
  int open_error = 0;
  if (const int err = write_and_close(tmp, text, open_error)) {
    if (open_error) throw io_error(tmp, "open for writing", err);
    ::unlink(tmp.c_str());
    throw io_error(file.string(), "write", err);
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw io_error(file.string(),
                   "rename " + std::filesystem::path(tmp).filename().string() + " to it", err);
  }
}

}  // namespace rvd
