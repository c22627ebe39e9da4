#pragma once
// What counts as a finding in the fuzz targets (docs/reliability.md, "Fuzzing"). A target rejects
// bad input the way the CLI does, with an InputError (a ConfigError is one) whose message is one
// non-empty line; everything else (another exception type, a broken invariant) is reported through
// finding(), which aborts so that libFuzzer saves the input as a crash.

#include <cxxabi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <typeinfo>

#include "mortonplan/core/error.hpp"
#ifdef MORTONPLAN_HAVE_OMPL  // defined for the targets that link the OMPL peers (params, plan)
#include "mortonplan/peers/ompl_rrt.hpp"
#endif

namespace mortonplan::fuzz {

/// Prints "mortonplan fuzz finding: WHAT" and aborts (libFuzzer: "deadly signal", input saved).
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "mortonplan fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline std::string type_name(const std::type_info& type) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> name(abi::__cxa_demangle(type.name(), nullptr, nullptr, &status), std::free);
  return status == 0 && name ? std::string(name.get()) : std::string(type.name());
}

/// Registers the OMPL peer planners where the target links them, so that it sees every planner the
/// CLI has (LLVMFuzzerInitialize).
inline void register_peer_planners() {
#ifdef MORTONPLAN_HAVE_OMPL
  register_ompl_planners();
#endif
}

/// An InputError's message is what the CLI prints: one line, not empty.
inline void check_message(const InputError& e) {
  const std::string what = e.what();
  if (what.empty()) finding("InputError with an empty message");
  if (what.find_first_of("\r\n") != std::string::npos) finding("InputError message of more than one line: " + what);
}

/// Runs `body`. Returns true when it returned, false when it threw an InputError (an expected
/// rejection, message checked); any other exception is a finding.
template <class F>
bool clean(F&& body) {
  try {
    body();
    return true;
  } catch (const InputError& e) {
    check_message(e);
    return false;
  } catch (const std::exception& e) {
    finding("unexpected exception " + type_name(typeid(e)) + ": " + e.what());
  } catch (...) {
    finding("unexpected exception of a type not derived from std::exception");
  }
}

}  // namespace mortonplan::fuzz
