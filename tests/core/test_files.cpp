// Files in and out (core/files.hpp): bounded reads, outputs written whole or not at all, and the
// checks of a destination before any work.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/files.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

namespace fs = std::filesystem;

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mortonplan-files-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name) const { return dir_ / name; }
  void put(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// Whether a temporary file of an OutputFile is left in the directory.
  bool temporaries_left() const {
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().rfind(".tmp-", 0) == 0) return true;
    return false;
  }
  fs::path dir_;
};

TEST_F(Files, ReadsAWholeFileUpToItsLimit) {
  put("a.txt", "hello");
  EXPECT_EQ(read_input_file(file("a.txt"), "a text", "P: "), "hello");
  EXPECT_EQ(read_input_file(file("a.txt"), "a text", "P: ", 5), "hello");
  EXPECT_THROWS_MESSAGE(read_input_file(file("a.txt"), "a text", "P: ", 4), InputError,
                        testing::StrEq("P: 5 bytes, over the input limit of 4 bytes (--max-input-bytes)"));
  put("empty.txt", "");
  EXPECT_EQ(read_input_file(file("empty.txt"), "a text", "P: "), "");
  EXPECT_THROWS_MESSAGE(read_input_file(file("missing.txt"), "a text", "P: "), InputError,
                        testing::StrEq("P: cannot be opened for reading (No such file or directory)"));
  EXPECT_THROWS_MESSAGE(read_input_file(dir_, "a text", "P: "), InputError,
                        testing::StrEq("P: is a directory, expected a text"));
  EXPECT_THROWS_MESSAGE(read_input_file(fs::path(std::string("a\0b", 3)), "a text", "P: "), InputError,
                        testing::StrEq("P: the file name holds a NUL byte"));
  EXPECT_EQ(shown_path(fs::path(std::string("/tmp/a\0b.xml", 12))), "/tmp/a\\0b.xml");
}

TEST_F(Files, ANulByteIsRefusedAtItsOffset) {
  put("nul.txt", std::string("abc\0def", 7));
  EXPECT_THROWS_MESSAGE(read_input_file(file("nul.txt"), "a text", "P: "), InputError,
                        testing::StrEq("P: a NUL byte at offset 3: not a text"));
  EXPECT_THROWS_MESSAGE(read_input_file("/dev/zero", "a text", "P: "), InputError,
                        testing::StrEq("P: a NUL byte at offset 0: not a text"));
}

TEST_F(Files, AnEndlessStreamIsCutAtTheLimit) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  std::thread writer([w = fds[1]] {
    std::signal(SIGPIPE, SIG_IGN);
    const std::string chunk(4096, 'a');
    while (::write(w, chunk.data(), chunk.size()) > 0) {
    }
    ::close(w);
  });
  const fs::path stream = "/proc/self/fd/" + std::to_string(fds[0]);
  EXPECT_THROWS_MESSAGE(read_input_file(stream, "a text", "P: ", 100000), InputError,
                        testing::StrEq("P: more than 100000 bytes, over the input limit of 100000 bytes "
                                       "(--max-input-bytes)"));
  ::close(fds[0]);  // the writer's next write fails (EPIPE), and it ends
  writer.join();
}

TEST_F(Files, AnOutputReplacesTheFileOnlyWhenComplete) {
  put("out.txt", "old");
  {
    OutputFile out(file("out.txt"), "--json");
    out.write("new text");
    EXPECT_EQ(slurp(file("out.txt")), "old");  // not yet
    EXPECT_TRUE(temporaries_left());
    out.commit();
  }
  EXPECT_EQ(slurp(file("out.txt")), "new text");
  EXPECT_FALSE(temporaries_left());
  {
    OutputFile out(file("out.txt"), "--json");
    out.write("abandoned");
  }  // destroyed without commit: the old file stays, the temporary goes
  EXPECT_EQ(slurp(file("out.txt")), "new text");
  EXPECT_FALSE(temporaries_left());
  write_output_file(file("fresh.txt"), "x", "--json");
  EXPECT_EQ(slurp(file("fresh.txt")), "x");
}

TEST_F(Files, AFailedWriteLeavesTheOldFile) {
  put("big.txt", "good");
  // A file-size limit fails a write (EFBIG) as a full disk does (ENOSPC).
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 1000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    OutputFile out(file("big.txt"), "--json");
    out.write(std::string(100000, 'x'));
    out.commit();
  } catch (const InputError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_EQ(message, "--json: cannot write " + file("big.txt").string() + " (File too large)");
  EXPECT_EQ(slurp(file("big.txt")), "good");
  EXPECT_FALSE(temporaries_left());
}

TEST_F(Files, LinksDevicesAndPermissionsAreKept) {
  put("target.txt", "old");
  ::chmod(file("target.txt").c_str(), 0640);
  fs::create_symlink("target.txt", file("link.txt"));  // relative: resolved in the link's directory
  write_output_file(file("link.txt"), "through", "-o");
  EXPECT_TRUE(fs::is_symlink(file("link.txt")));
  EXPECT_EQ(slurp(file("target.txt")), "through");
  struct stat st {};
  ASSERT_EQ(::stat(file("target.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  fs::create_symlink(file("not-yet.txt"), file("dangling.txt"));
  write_output_file(file("dangling.txt"), "made", "-o");
  EXPECT_EQ(slurp(file("not-yet.txt")), "made");
  write_output_file("/dev/null", "discarded", "-o");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_FALSE(temporaries_left());
  EXPECT_THROWS_MESSAGE(write_output_file(file("nodir/x.txt"), "x", "-o"), InputError,
                        testing::StartsWith("-o: cannot write " + file("nodir/x.txt").string() + " ("));
  EXPECT_THROWS_MESSAGE(write_output_file(dir_, "x", ""), InputError,
                        testing::StrEq("cannot write " + dir_.string() + " (it is a directory)"));
}

TEST_F(Files, ADestinationIsCheckedBeforeAnyWork) {
  put("in.xml", "<a/>");
  const UsedFile used[] = {{file("in.xml"), "the scenario"}, {file("a.json"), "the --json output"}};
  EXPECT_NO_THROW(check_output_path(file("b.json").string(), "--solution", used));
  EXPECT_FALSE(fs::exists(file("b.json")));  // the probe is removed
  EXPECT_FALSE(temporaries_left());
  EXPECT_NO_THROW(check_output_path("-", "--json", used, true));
  EXPECT_THROWS_MESSAGE(check_output_path("-", "--solution", used), InputError,
                        "--solution: expected a file name, found \"-\"");
  EXPECT_THROWS_MESSAGE(check_output_path("", "--json", used, true), InputError,
                        testing::StrEq("--json: expected a file name, found \"\""));
  EXPECT_THROWS_MESSAGE(check_output_path(dir_.string(), "--json"), InputError,
                        testing::StrEq("--json: cannot write " + dir_.string() + " (it is a directory)"));
  EXPECT_THROWS_MESSAGE(check_output_path(file("no/x.json").string(), "--json"), InputError,
                        testing::StrEq("--json: cannot write " + file("no/x.json").string() + " (no directory " +
                                       file("no").string() + ")"));
  EXPECT_THROWS_MESSAGE(
      check_output_path(file("in.xml").string(), "--json", used), InputError,
      testing::StrEq("--json: " + file("in.xml").string() + " is the scenario too: refusing to overwrite it"));
  // The same file under another name: a relative path with "..", a hard link, a symbolic link.
  const std::string roundabout = (dir_ / ".." / dir_.filename() / "in.xml").string();
  EXPECT_THROWS_MESSAGE(check_output_path(roundabout, "--json", used), InputError, "is the scenario too");
  fs::create_hard_link(file("in.xml"), file("hard.xml"));
  EXPECT_THROWS_MESSAGE(check_output_path(file("hard.xml").string(), "--json", used), InputError,
                        "is the scenario too");
  fs::create_symlink(file("in.xml"), file("soft.xml"));
  EXPECT_THROWS_MESSAGE(check_output_path(file("soft.xml").string(), "--json", used), InputError,
                        "is the scenario too");
  // Two outputs on one name that does not exist yet.
  EXPECT_THROWS_MESSAGE(check_output_path(file("a.json").string(), "--solution", used), InputError,
                        "--solution: " + file("a.json").string() + " is the --json output too");
  EXPECT_NO_THROW(check_output_path("/dev/null", "--json", used));
}

}  // namespace
}  // namespace mortonplan
