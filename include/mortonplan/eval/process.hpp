#pragma once
// Running a program as a child process without a shell (posix_spawnp): stdin from /dev/null,
// stdout and stderr into files, waiting for its end. Used by `mortonplan profile` (valgrind) and
// by the CLI's plots (python3). Thread-safe: concurrent calls from several threads are fine (the
// files are opened close-on-exec, so no child inherits another's).

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace mortonplan {

/// How a child process ended.
struct ProcessStatus {
  enum class Kind {
    Exited,      ///< it ran and exited; `code` is its exit status (0..255)
    NotStarted,  ///< posix_spawnp failed (program not found, not executable, ...); `code` is the errno
    Signalled,   ///< it was killed by a signal; `code` is the signal number
  };
  Kind kind = Kind::NotStarted;
  int code = 0;

  bool exited() const { return kind == Kind::Exited; }
  bool exited_with(int status) const { return exited() && code == status; }
  /// "exited with 3", "could not be started (No such file or directory)", "was killed by signal 9 (Killed)".
  std::string describe() const;
};

/// Runs argv[0] (searched in PATH when it has no '/', like execvp) with the arguments argv[1..] and
/// this process's environment; stdin reads /dev/null, stdout and stderr go to the files (created or
/// truncated, mode 0644; "/dev/null" discards). Waits for the child. Precondition: argv is not
/// empty. Throws InputError naming the file when an output file cannot be opened.
ProcessStatus run_process(std::span<const std::string> argv, const std::filesystem::path& stdout_file,
                          const std::filesystem::path& stderr_file);

/// The last line of `file` that holds a character outside `blank`, as read (without its line feed,
/// not trimmed); "" when there is none or the file cannot be read. For a child's error message.
std::string last_nonblank_line(const std::filesystem::path& file, std::string_view blank);

/// "fnv1a64:<16 hex digits>" (FNV-1a, 64 bits) of a file's bytes; "" when it cannot be read. Tells
/// one build of a program from another: `reproduce` keys its records by the digest of the mortonplan
/// binary, and `profile` checks that the binary it runs does not change while it runs.
std::string file_digest(const std::filesystem::path& file);

}  // namespace mortonplan
