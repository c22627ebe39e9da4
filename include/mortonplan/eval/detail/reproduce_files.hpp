#pragma once
// Internals of `mortonplan reproduce` shared by its run, report and merge: the variants of a
// baseline and the run directory's meta.json. Not installed API.

#include <filesystem>
#include <string>
#include <vector>

#include "mortonplan/eval/reproduce.hpp"

namespace mortonplan::detail {

inline constexpr const char* kRunsFile = "runs.jsonl";
inline constexpr const char* kMetaFile = "meta.json";
/// Where meta.json is written before it is renamed over the old one.
inline constexpr const char* kMetaPartFile = "meta.json.part";

/// The keys of the paper's suite configurations ("l100_T10_N10", ...), in paper_suite_configs() order.
const std::vector<std::string>& suite_config_keys();

/// One column of the evaluation under one baseline.
struct ReproduceVariant {
  std::string label;     ///< rrt, sw-linear, sw-hashed, hw-cam, perfect
  std::string baseline;  ///< a reproduce_baselines() key
  std::string rules;     ///< a reproduce_rules() key, or "-" for the baseline's own runs (rrt, perfect)
  std::string planner;
  ParamOverrides params;                    ///< the baseline's, the rules', the store's
  std::vector<std::string> free_functions;  ///< the perfect memo: what it makes free
  bool cycles_only = false;                 ///< a what-if that exists only under callgrind

  /// "rrt", "perfect", "paper:sw-linear", "ours:hw-cam": unique within a baseline.
  std::string key() const { return rules == "-" ? label : rules + ":" + label; }
  /// For progress lines: "sw-linear, paper's rules".
  std::string title() const { return rules == "-" ? label : label + ", " + rules + " rules"; }
};

/// rrt, then per rule set sw-linear, sw-hashed, hw-cam, then perfect (the baseline with every
/// nearest-neighbour query and insertion and every exact motion check free).
std::vector<ReproduceVariant> reproduce_variants(const std::string& baseline_key);

/// Callgrind patterns of what the perfect memo makes free for a baseline (checked against the
/// binary's symbols by a test).
std::vector<std::string> perfect_memo_functions(const std::string& baseline_key);

struct ReproduceMeta {
  std::string version;
  std::vector<std::string> machines;
  ReproduceProtocol protocol;
  Shard shard;
  unsigned merged_from = 0;  ///< shards merged into this directory (0: a single run)
  std::string us101;         ///< the US101 file, "" when not run
  std::string binary;        ///< digest of the mortonplan binary that ran it ("" when unknown)
  bool complete = false;
  double elapsed_s = 0.0;
};

void write_meta(const ReproduceMeta& meta, const std::filesystem::path& dir);
/// Throws InputError naming dir/meta.json when it is missing or malformed.
ReproduceMeta read_meta(const std::filesystem::path& dir);

}  // namespace mortonplan::detail
