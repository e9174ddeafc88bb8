// Errors carry what went wrong and where. The CLI prints what() as one line.
#pragma once

#include <stdexcept>
#include <string>

namespace rvd {

// A configuration problem: message is "file:line:column: key.path <problem>".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A problem found while running (bad state, I/O failure, ...).
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output could not be written (disk full, file-size limit, permission):
// the message names the file and the system's reason. The programs exit
// with code 4 on it.
class IoError : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

}  // namespace rvd
