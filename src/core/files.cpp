#include "mortonplan/core/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "mortonplan/core/error.hpp"

namespace mortonplan {
namespace fs = std::filesystem;
namespace {

/// Closes a file descriptor on every way out of the scope.
struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

bool holds_nul(const fs::path& p) { return p.native().find('\0') != std::string::npos; }

/// What an output at `file` replaces: `file` itself, or the file a symbolic link there points to
/// (which need not exist yet), so that the link survives the rename.
fs::path replaced_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_symlink(fs::symlink_status(file, ec))) return file;
  if (const fs::path c = fs::canonical(file, ec); !ec) return c;
  fs::path to = fs::read_symlink(file, ec);  // dangling: the link's text, relative to the link's directory
  if (ec) return file;
  return to.is_absolute() ? to : file.parent_path() / to;
}

/// ".tmp-PID-N-NAME" beside `target`: unique to this process and call, hidden, and with the
/// destination's extension (a tool that writes it by name picks its format by the extension). The
/// PID has a fixed width (10 digits), so the name's length, and with it the heap's state for what
/// follows, does not depend on the PID: `profile` compares the instruction counts of two runs.
fs::path temporary_beside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  char pid[16];
  std::snprintf(pid, sizeof pid, "%010ld", static_cast<long>(::getpid()));
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "." + std::string.
  std::string name(".tmp-");
  name.append(pid).append(1, '-').append(std::to_string(counter++)).append(1, '-');
  name.append(target.filename().string());
  return target.parent_path() / name;
}

/// Creates `temp` exclusively (mode 0666 less the umask, as any new file); returns errno or 0.
int create_exclusive(const fs::path& temp) {
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return errno;
  ::close(fd);
  return 0;
}

}  // namespace

std::string shown_path(const fs::path& file) {
  std::string s;
  for (const char c : file.native()) {
    if (c == '\0')
      s += "\\0";
    else
      s += c;
  }
  return s;
}

std::string read_input_file(const fs::path& file, std::string_view expected, std::string_view prefix,
                            std::uint64_t max_bytes) {
  const auto fail = [&](const std::string& why) { throw InputError(std::string(prefix) + why); };
  if (holds_nul(file)) fail("the file name holds a NUL byte");
  // Non-blocking for the open only: a FIFO without a writer opens at once instead of waiting for one.
  const Fd in(::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (in.fd < 0) fail(std::string("cannot be opened for reading (") + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(in.fd, &st) != 0) fail(std::string("cannot be read (") + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) fail("is a directory, expected " + std::string(expected));
  if (const int flags = ::fcntl(in.fd, F_GETFL); flags >= 0) ::fcntl(in.fd, F_SETFL, flags & ~O_NONBLOCK);
  const auto over = [&](const std::string& size) {
    fail(size + " bytes, over the input limit of " + std::to_string(max_bytes) + " bytes (--max-input-bytes)");
  };
  const bool regular = S_ISREG(st.st_mode);
  if (regular && static_cast<std::uint64_t>(st.st_size) > max_bytes) over(std::to_string(st.st_size));
  // A regular file in one read of its size (as fast as the disk gives it); a pipe or a device in
  // chunks, so that at most max_bytes + one chunk are ever held.
  std::string text;
  const std::size_t chunk = std::size_t{1} << 16;
  std::size_t size = 0;
  text.resize(regular ? static_cast<std::size_t>(st.st_size) + 1 : chunk);
  for (;;) {
    if (size == text.size()) text.resize(std::min<std::uint64_t>(text.size() + chunk, max_bytes + chunk));
    const ssize_t n = ::read(in.fd, text.data() + size, text.size() - size);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(std::string("read error (") + std::strerror(errno) + ")");
    }
    if (n == 0) break;
    if (const void* nul = std::memchr(text.data() + size, '\0', static_cast<std::size_t>(n)))
      fail("a NUL byte at offset " + std::to_string(static_cast<const char*>(nul) - text.data()) + ": not " +
           std::string(expected));
    size += static_cast<std::size_t>(n);
    if (size > max_bytes) over("more than " + std::to_string(max_bytes));
  }
  text.resize(size);
  return text;
}

void check_output_path(const std::string& file, const std::string& flag, std::span<const UsedFile> used,
                       bool allow_stdout) {
  const auto fail = [&](const std::string& why) { throw InputError(flag + ": " + why); };
  if (file.empty()) fail("expected a file name, found \"\"");
  if (file == "-") {
    if (allow_stdout) return;
    fail("expected a file name, found \"-\" (this output cannot go to standard output)");
  }
  const fs::path p(file);
  if (holds_nul(p)) fail("the file name " + shown_path(p) + " holds a NUL byte");
  const fs::path target = replaced_file(p);
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);
  if (fs::is_directory(st)) fail("cannot write " + file + " (it is a directory)");
  const fs::path dir = target.parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec)) fail("cannot write " + file + " (no directory " + dir.string() + ")");
  // The same file under any name: by inode where both exist, else by their canonical names (an
  // output named twice that does not exist yet).
  for (const UsedFile& u : used) {
    std::error_code e1, e2, e3;
    const bool same = fs::exists(st) && fs::exists(u.path, e1)
                          ? fs::equivalent(u.path, target, e2) && !e2
                          : fs::weakly_canonical(u.path, e2) == fs::weakly_canonical(target, e3) && !e2 && !e3;
    if (same) fail(file + " is " + u.role + " too: refusing to overwrite it");
  }
  if (fs::exists(st) && !fs::is_regular_file(st)) {  // a device or FIFO, written directly
    if (::access(target.c_str(), W_OK) != 0) fail("cannot write " + file + " (" + std::strerror(errno) + ")");
    return;
  }
  if (fs::exists(st) && ::access(target.c_str(), W_OK) != 0)
    fail("cannot write " + file + " (" + std::strerror(errno) + ")");
  const fs::path probe = temporary_beside(target);
  if (const int err = create_exclusive(probe)) fail("cannot write " + file + " (" + std::strerror(err) + ")");
  fs::remove(probe, ec);
}

OutputFile::OutputFile(fs::path file, std::string flag) : file_(std::move(file)), flag_(std::move(flag)) {
  if (file_ == "-") {
    os_ = &std::cout;
    return;
  }
  if (file_.empty()) fail("expected a file name, found \"\"");
  if (holds_nul(file_)) fail("the file name holds a NUL byte");
  target_ = replaced_file(file_);
  std::error_code ec;
  const fs::file_status st = fs::status(target_, ec);
  if (fs::is_directory(st)) fail("it is a directory");
  if (fs::exists(st) && !fs::is_regular_file(st)) {  // /dev/null, a FIFO: nothing to rename over
    out_.open(target_, std::ios::binary);
    if (!out_) fail(std::strerror(errno));
    os_ = &out_;
    return;
  }
  temp_ = temporary_beside(target_);
  if (const int err = create_exclusive(temp_)) {
    temp_.clear();
    fail(std::strerror(err));
  }
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {  // the destructor does not run for a constructor that throws
    const int err = errno;
    fs::remove(temp_, ec);
    temp_.clear();
    fail(std::strerror(err));
  }
  os_ = &out_;
}

OutputFile::~OutputFile() {
  if (committed_ || temp_.empty()) return;
  out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void OutputFile::fail(const std::string& reason) {
  const std::string shown = file_ == "-" ? std::string("standard output") : shown_path(file_);
  throw InputError((flag_.empty() ? "" : flag_ + ": ") + "cannot write " + shown +
                   (reason.empty() ? "" : " (" + reason + ")"));
}

void OutputFile::write(std::string_view text) {
  errno = 0;
  if (!os_->write(text.data(), static_cast<std::streamsize>(text.size())))
    fail(errno ? std::strerror(errno) : "write error");
}

void OutputFile::commit() {
  if (committed_) return;
  errno = 0;
  if (!os_->flush()) fail(errno ? std::strerror(errno) : "write error");
  if (os_ == &std::cout) {
    committed_ = true;
    return;
  }
  out_.close();
  if (out_.fail()) fail(errno ? std::strerror(errno) : "write error");
  if (!temp_.empty()) {
    // A replaced file keeps its permission bits (a new one has the umask's, as any new file).
    struct stat st {};
    if (::stat(target_.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::chmod(temp_.c_str(), st.st_mode & 07777);
    if (::rename(temp_.c_str(), target_.c_str()) != 0) fail(std::strerror(errno));
  }
  committed_ = true;
}

void write_output_file(const fs::path& file, std::string_view text, const std::string& flag) {
  OutputFile out(file, flag);
  out.write(text);
  out.commit();
}

}  // namespace mortonplan
