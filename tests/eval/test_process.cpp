#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mortonplan/core/error.hpp"
#include "mortonplan/eval/process.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

class Process : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mortonplan_process_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path file(const std::string& name) const { return dir_ / name; }
  static std::string slurp(const std::filesystem::path& f) {
    std::ifstream in(f);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
  }
  ProcessStatus sh(const std::string& script) {
    const std::vector<std::string> argv{"sh", "-c", script};
    return run_process(argv, file("out"), file("err"));
  }
  std::filesystem::path dir_;
};

TEST_F(Process, ExitStatusAndOutputFiles) {
  const ProcessStatus st = sh("echo to-out; echo to-err >&2; exit 3");
  EXPECT_EQ(st.kind, ProcessStatus::Kind::Exited);
  EXPECT_TRUE(st.exited_with(3));
  EXPECT_FALSE(st.exited_with(0));
  EXPECT_EQ(st.describe(), "exited with 3");
  EXPECT_EQ(slurp(file("out")), "to-out\n");
  EXPECT_EQ(slurp(file("err")), "to-err\n");
  EXPECT_TRUE(sh("true").exited_with(0));  // the files are truncated
  EXPECT_EQ(slurp(file("out")), "");
}

TEST_F(Process, StdinIsEmpty) {
  EXPECT_TRUE(sh("cat; read x && exit 1; exit 0").exited_with(0));
  EXPECT_EQ(slurp(file("out")), "");
}

TEST_F(Process, NotStartedAndSignalledAreToldApart) {
  const std::vector<std::string> missing{"/nonexistent/program", "x"};
  const ProcessStatus a = run_process(missing, file("out"), file("err"));
  EXPECT_EQ(a.kind, ProcessStatus::Kind::NotStarted);
  EXPECT_EQ(a.code, ENOENT);
  EXPECT_FALSE(a.exited());
  EXPECT_EQ(a.describe(), "could not be started (No such file or directory)");
  const std::vector<std::string> not_in_path{"mortonplan-no-such-program"};
  EXPECT_EQ(run_process(not_in_path, file("out"), file("err")).kind, ProcessStatus::Kind::NotStarted);

  const ProcessStatus b = sh("kill -KILL $$");
  EXPECT_EQ(b.kind, ProcessStatus::Kind::Signalled);
  EXPECT_EQ(b.code, SIGKILL);
  EXPECT_FALSE(b.exited_with(137));  // not the shell's 128 + signal convention
  EXPECT_EQ(b.describe().rfind("was killed by signal 9", 0), 0u) << b.describe();
}

TEST_F(Process, UnwritableOutputNamesTheFile) {
  const std::vector<std::string> argv{"true"};
  EXPECT_THROWS_MESSAGE(run_process(argv, dir_ / "no" / "such" / "out", file("err")), InputError,
                        testing::StartsWith((dir_ / "no" / "such" / "out").string() + ": cannot open"));
}

TEST_F(Process, LastNonblankLine) {
  std::ofstream(file("e")) << "first\n  second \t\n \t\n\r\n";
  EXPECT_EQ(last_nonblank_line(file("e"), " \t\r"), "  second \t");  // as read, not trimmed
  EXPECT_EQ(last_nonblank_line(file("e"), " \t"), "\r");             // "\r" is not blank here
  std::ofstream(file("e")) << "no newline at the end";
  EXPECT_EQ(last_nonblank_line(file("e"), " \t"), "no newline at the end");
  EXPECT_EQ(last_nonblank_line(file("missing"), " \t"), "");
}

}  // namespace
}  // namespace mortonplan
