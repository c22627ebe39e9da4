#pragma once
// Files in and out, for every area that reads or writes one (docs/reliability.md, "Bad inputs and
// lost files"):
// - read_input_file reads a whole input with a size limit, so an endless or huge input is refused
//   at once instead of filling memory (a regular file by its size before any byte is read, a pipe
//   or device after at most the limit; a NUL byte, which no text input holds, at its offset);
// - OutputFile writes an output whole or not at all: to a temporary file beside the destination,
//   renamed over it when complete, so a full disk or a failed write leaves an existing file as it
//   was and never a truncated one;
// - check_output_path checks a destination before any work is done.
// Errors are InputError, one line. Thread safety: the functions are; an OutputFile is one writer's.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

namespace mortonplan {

/// The default input size limit [bytes] (256 MiB): about 170 times the largest real CommonRoad
/// scenario here (USA_US101-13_5_T-1, 1.5 MB) and 4 times a synthetic map of 2000 boxes over 100
/// steps (63 MB); a parsed document takes 2-4 times its text in memory, so a refused input never
/// costs more than about a gigabyte.
inline constexpr std::uint64_t kDefaultMaxInputBytes = std::uint64_t{256} << 20;
/// The largest limit one can ask for [bytes] (1 TiB).
inline constexpr std::uint64_t kMaxInputBytesLimit = std::uint64_t{1} << 40;

/// A file name as messages show it: a NUL byte (which no file name can hold) as "\0".
std::string shown_path(const std::filesystem::path& file);

/// The whole file `file` as bytes, at most `max_bytes` of them. Throws InputError
/// "<prefix><reason>", `prefix` being how the caller's messages begin ("FILE:0: file: "), for: a file
/// name holding a NUL byte; a directory ("is a directory, expected <expected>"); a file that cannot be
/// opened ("cannot be opened for reading (<errno text>)"); one over the limit ("N bytes, over the input
/// limit of M bytes (--max-input-bytes)", decided by its size for a regular file, after M + 1 bytes
/// for a pipe or device); a NUL byte ("a NUL byte at offset K: not <expected>"); a read error.
std::string read_input_file(const std::filesystem::path& file, std::string_view expected, std::string_view prefix,
                            std::uint64_t max_bytes = kDefaultMaxInputBytes);

/// A file a command already uses (an input, or another output), and what it is there ("the
/// scenario", "the --json output").
struct UsedFile {
  std::filesystem::path path;
  std::string role;
};

/// Checks before any work that `file` can be written as an output named by `flag` ("--json") in
/// messages: not "" ("FLAG: expected a file name, found \"\""), "-" (standard output) only where
/// `allow_stdout`, not a directory, in a directory that exists, none of `used` (the same file under
/// any name: "FLAG: FILE is the scenario too: refusing to overwrite it"), and a file this process may
/// create beside it (a temporary file is made and removed) or, where it exists and is not a regular
/// file (/dev/null), one it may open for writing. Throws InputError "FLAG: ...".
void check_output_path(const std::string& file, const std::string& flag, std::span<const UsedFile> used = {},
                       bool allow_stdout = false);

/// An output written whole or not at all. The text goes to a temporary file in the destination's
/// directory (".tmp-PID-N-NAME", created exclusively), which commit() closes, checks and renames over
/// the destination: a reader sees the old file or the complete new one, never a part. Destroyed
/// without a successful commit(), the temporary is removed and the destination is untouched. A
/// destination that is a symbolic link is written through it (the link stays); one that exists and is
/// not a regular file (/dev/null, a FIFO) is written directly; "-" is standard output (commit()
/// flushes it). A replaced file keeps its permission bits. Every failure (open, write, flush, close,
/// rename) throws InputError "FLAG: cannot write FILE (<reason>)" ("cannot write FILE (<reason>)"
/// for an empty `flag`). Another program may write the output instead of stream(): it writes
/// written_path() (which keeps the destination's extension), and commit() renames it.
class OutputFile {
 public:
  OutputFile(std::filesystem::path file, std::string flag);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();

  /// Where to write the text (the temporary file, the device, or std::cout).
  std::ostream& stream() { return *os_; }
  /// Appends `text`; throws when the stream has failed.
  void write(std::string_view text);
  /// Finishes the output: flushes, closes and renames the temporary over the destination. Throws
  /// InputError when any step fails (the destination is then untouched).
  void commit();
  const std::filesystem::path& file() const { return file_; }
  /// The file being written: the temporary, or the destination where it is written directly
  /// ("" for standard output).
  const std::filesystem::path& written_path() const { return temp_.empty() ? target_ : temp_; }

 private:
  [[noreturn]] void fail(const std::string& reason);

  std::filesystem::path file_;    ///< as given
  std::filesystem::path target_;  ///< what is replaced (symbolic links resolved)
  std::filesystem::path temp_;    ///< "" when written directly
  std::string flag_;
  std::ofstream out_;
  std::ostream* os_ = nullptr;
  bool committed_ = false;
};

/// `text` written to `file` as one OutputFile (whole or not at all).
void write_output_file(const std::filesystem::path& file, std::string_view text, const std::string& flag);

}  // namespace mortonplan
