// LineFile and write_file_atomically: every write checked, files whole at
// every instant (common/line_file.h).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/error.h"
#include "common/line_file.h"
#include "support/test_support.h"

namespace rvd {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir() {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path dir = fs::temp_directory_path() / ("rvdsim_line_file_" + test);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

using test::slurp;

TEST(LineFile, WritesWholeLinesOnly) {
  const fs::path dir = fresh_dir();
  LineFile f;
  f.open(dir / "a.csv");
  f.append("x,y");
  f.end_line();
  f.append("1,2");
  f.end_line();
  f.append("3,");  // never ended: never written
  f.flush();
  EXPECT_EQ(slurp(dir / "a.csv"), "x,y\n1,2\n");
  f.abandon();
  EXPECT_EQ(slurp(dir / "a.csv"), "x,y\n1,2\n");
  fs::remove_all(dir);
}

TEST(LineFile, AFullDeviceIsAnIoErrorNamingTheFile) {
  // /dev/full accepts the open and fails every write with ENOSPC: before
  // the LineFile the ofstream lost it silently.
  LineFile f;
  f.open("/dev/full");
  f.append("time_s,x");
  f.end_line();
  try {
    f.close();
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "/dev/full: cannot write (No space left on device)");
  }
}

TEST(LineFile, TheBufferIsWrittenWhenFull) {
  const fs::path dir = fresh_dir();
  LineFile f;
  f.open(dir / "big.csv");
  const std::string row(99, 'r');
  std::size_t rows = 0;
  while (rows * 100 < LineFile::kFlushBytes) {
    f.append(row);
    f.end_line();
    ++rows;
  }
  // Written without a flush, every line whole.
  EXPECT_EQ(fs::file_size(dir / "big.csv"), rows * 100);
  f.close();
  fs::remove_all(dir);
}

TEST(LineFile, AFileSizeLimitLeavesTheLastWholeLine) {
  // In a child (the limit is per process): a 10 000-byte limit with SIGXFSZ
  // ignored makes write(2) write part of the buffer, then fail with EFBIG.
  const fs::path dir = fresh_dir();
  const fs::path file = dir / "limited.csv";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{10000, 10000};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    int code = 1;
    try {
      LineFile f;
      f.open(file);
      for (int i = 0; i < 1000; ++i) {
        f.append("row " + std::to_string(i) + ",some,fields,to,fill,the,line");
        f.end_line();
      }
      f.close();
    } catch (const IoError& e) {
      code =
          std::string(e.what()).find("cannot write (File too large)") != std::string::npos ? 0 : 2;
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: no error, 2: another error";
  const std::string text = slurp(file);
  ASSERT_FALSE(text.empty());
  EXPECT_LE(text.size(), 10000u);
  EXPECT_EQ(text.back(), '\n');  // cut back to the last whole line
  std::istringstream in(text);
  std::string line;
  int i = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(line, "row " + std::to_string(i++) + ",some,fields,to,fill,the,line");
  }
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, ReplacesTheFileWhole) {
  const fs::path dir = fresh_dir();
  write_file_atomically(dir / "summary.json", "{}\n");
  write_file_atomically(dir / "summary.json", "{\"a\": 1}\n");
  EXPECT_EQ(slurp(dir / "summary.json"), "{\"a\": 1}\n");
  // No temporary name left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(WriteFile, WritesTheWholeTextOrFails) {
  const fs::path dir = fresh_dir();
  write_file(dir / "dispersions.json", "{\n  \"a\": 1\n}\n");
  EXPECT_EQ(slurp(dir / "dispersions.json"), "{\n  \"a\": 1\n}\n");
  EXPECT_THROW(write_file("/dev/full", "{}\n"), IoError);
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, AFolderThatIsNotThereIsAnIoError) {
  const fs::path dir = fresh_dir();
  EXPECT_THROW(write_file_atomically(dir / "missing" / "summary.json", "{}\n"), IoError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rvd
