// A CSV file written row by row; fields are formatted with %.10g so the same
// run gives the same bytes. A row goes to the file whole (end_row), so a run
// that stops on an error leaves complete lines once the stream is closed or
// destroyed.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"
#include "common/types.h"

namespace rvd {

class CsvWriter {
 public:
  CsvWriter() = default;
  void open(const std::filesystem::path& path, const std::string& header) {
    out_.open(path, std::ios::binary | std::ios::trunc);
    if (!out_) throw RuntimeError(path.string() + ": cannot open for writing");
    out_ << header << '\n';
  }
  bool is_open() const { return out_.is_open(); }
  CsvWriter& field(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return raw(buf);
  }
  CsvWriter& field(const std::string& s) { return raw(s); }
  CsvWriter& vec(const Vec3& v) { return field(v.x()).field(v.y()).field(v.z()); }
  void end_row() {
    out_ << line_ << '\n';
    line_.clear();
  }
  void close() {
    out_.flush();
    out_.close();
  }

 private:
  CsvWriter& raw(const std::string& s) {
    if (!line_.empty()) line_ += ',';
    line_ += s;
    return *this;
  }
  std::ofstream out_;
  std::string line_;
};

// "r_x_m,r_y_m,r_z_m" for xyz("r", "m").
inline std::string xyz(const std::string& stem, const std::string& unit) {
  return stem + "_x_" + unit + "," + stem + "_y_" + unit + "," + stem + "_z_" + unit;
}

}  // namespace rvd
