// Fuzz target: the result-JSON reader (read_result_file, read_result_path: what `validate` and
// `plot` read). The input is the file's bytes; the readers take a path, so each input is written
// to one scratch file in a directory of this process's own. Findings besides crashes and sanitizer
// reports:
//  - an exception other than InputError (nlohmann's own exceptions must not escape), or an
//    InputError whose message is not one line or does not name the file;
//  - the two readers disagreeing: read_result_path must accept exactly the files whose path
//    read_result_file accepts and return the same path (read_result_file only checks more fields);
//  - an accepted waypoint that is not finite, or constraints outside their documented ranges.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "fuzz_support.hpp"
#include "mortonplan/service/result_json.hpp"

namespace mortonplan::fuzz {
namespace {

/// A directory of this process's own under TMPDIR, removed at exit (not after a crash).
struct ScratchDir {
  std::filesystem::path dir;
  ScratchDir() {
    std::string d = (std::filesystem::temp_directory_path() / "mortonplan-fuzz-json-XXXXXX").string();
    if (::mkdtemp(d.data()) == nullptr) finding("cannot make a scratch directory " + d);
    dir = d;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

const std::filesystem::path& scratch_file() {
  static const ScratchDir scratch;
  static const std::filesystem::path file = scratch.dir / "result.json";
  return file;
}

void check_names_file(const InputError& e, const std::filesystem::path& file) {
  if (std::string(e.what()).rfind(file.string() + ": ", 0) != 0)
    finding(std::string("InputError that does not start with the file name: ") + e.what());
}

void one_input(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& file = scratch_file();
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) finding("cannot write the scratch file " + file.string());
  }

  std::optional<ResultFile> full;
  std::optional<Path> path_only;
  try {
    full = read_result_file(file);
  } catch (const InputError& e) {
    check_message(e);
    check_names_file(e, file);
  }
  try {
    path_only = read_result_path(file);
  } catch (const InputError& e) {
    check_message(e);
    check_names_file(e, file);
  }
  if (full && !path_only) finding("read_result_file accepts a file whose path read_result_path rejects");
  if (full && *path_only != full->path) finding("read_result_file and read_result_path read different paths");

  const Path& path = full ? full->path : (path_only ? *path_only : Path{});
  for (const StateXYT& s : path)
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.t)) finding("accepted a non-finite waypoint");
  if (full && full->constraints) {
    const Constraints& c = *full->constraints;
    if (!(std::isfinite(c.radius) && c.radius >= 0.0 && std::isfinite(c.max_speed) && c.max_speed >= 0.0))
      finding("accepted constraints with a negative or non-finite radius or max_speed");
  }
}

}  // namespace
}  // namespace mortonplan::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mortonplan::fuzz::clean([&] { mortonplan::fuzz::one_input(data, size); });
  return 0;
}
