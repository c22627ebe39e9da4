#pragma once
// Helpers shared by the io tests: fixture/shared-data paths, file slurping, xmllint.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace mortonplan::test {

inline std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(MORTONPLAN_FIXTURES) / name;
}

inline std::filesystem::path shared_commonroad() {
  return std::filesystem::path(MORTONPLAN_SHARED_DATA) / "commonroad";
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// All *.xml scenario files under shared/data/commonroad/scenarios/<version>, sorted.
inline std::vector<std::filesystem::path> shared_scenarios(const std::string& version) {
  std::vector<std::filesystem::path> out;
  const auto dir = shared_commonroad() / "scenarios" / version;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".xml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// A fresh path in the temp directory, unique per process and call.
inline std::filesystem::path temp_file(const std::string& stem) {
  static int counter = 0;
  return std::filesystem::temp_directory_path() /
         ("mortonplan_io_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + stem + ".xml");
}

inline std::filesystem::path commonroad_io_schema() {
  return shared_commonroad() / "schema" / "commonroad-io" / "XML_commonRoad_XSD.xsd";
}

inline bool have_xmllint() { return std::system("command -v xmllint >/dev/null 2>&1") == 0; }

/// Runs xmllint --schema; returns "" when the file validates, else xmllint's output.
inline std::string xmllint_errors(const std::filesystem::path& file, const std::filesystem::path& schema) {
  const auto log = temp_file("xmllint_log");
  const std::string cmd =
      "xmllint --noout --schema '" + schema.string() + "' '" + file.string() + "' >'" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::string out = slurp(log);
  std::filesystem::remove(log);
  return rc == 0 ? std::string() : (out.empty() ? std::string("xmllint failed") : out);
}

}  // namespace mortonplan::test
