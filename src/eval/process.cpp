#include "mortonplan/eval/process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"

extern char** environ;

namespace mortonplan {
namespace {

/// A file descriptor closed on destruction.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

Fd open_or_throw(const std::filesystem::path& file, int flags) {
  const int fd = ::open(file.c_str(), flags | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(file.string() + ": cannot open (" + std::strerror(errno) + ")");
  return Fd(fd);
}

}  // namespace

std::string ProcessStatus::describe() const {
  switch (kind) {
    case Kind::Exited:
      return "exited with " + std::to_string(code);
    case Kind::NotStarted:
      return std::string("could not be started (") + std::strerror(code) + ")";
    case Kind::Signalled:
      return "was killed by signal " + std::to_string(code) + " (" + ::strsignal(code) + ")";
  }
  return "?";
}

ProcessStatus run_process(std::span<const std::string> argv, const std::filesystem::path& stdout_file,
                          const std::filesystem::path& stderr_file) {
  const Fd in = open_or_throw("/dev/null", O_RDONLY);
  const Fd out = open_or_throw(stdout_file, O_WRONLY | O_CREAT | O_TRUNC);
  const Fd err = open_or_throw(stderr_file, O_WRONLY | O_CREAT | O_TRUNC);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // dup2 onto 0, 1, 2 clears close-on-exec there; the originals close at exec.
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in.get(), 0);
  posix_spawn_file_actions_adddup2(&fa, out.get(), 1);
  posix_spawn_file_actions_adddup2(&fa, err.get(), 2);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return {ProcessStatus::Kind::NotStarted, rc};
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return {ProcessStatus::Kind::NotStarted, errno};  // not our child: cannot happen
  }
  if (WIFEXITED(status)) return {ProcessStatus::Kind::Exited, WEXITSTATUS(status)};
  return {ProcessStatus::Kind::Signalled, WIFSIGNALED(status) ? WTERMSIG(status) : 0};
}

std::string last_nonblank_line(const std::filesystem::path& file, std::string_view blank) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!is_blank(line, blank)) last = line;
  return last;
}

std::string file_digest(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  std::uint64_t h = 0xcbf29ce484222325ull;
  std::vector<char> buf(1 << 16);
  while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i)
      h = (h ^ static_cast<unsigned char>(buf[static_cast<std::size_t>(i)])) * 0x100000001b3ull;
    if (!in) break;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + hex;
}

}  // namespace mortonplan
