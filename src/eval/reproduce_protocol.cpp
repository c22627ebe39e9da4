// `mortonplan reproduce`'s protocol: the baselines and rule sets it compares, its shards, and what
// runs in a full and in a quick run (include/mortonplan/eval/reproduce.hpp).
#include <algorithm>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/detail/reproduce_files.hpp"
#include "mortonplan/eval/reproduce.hpp"
#include "mortonplan/io/synthetic.hpp"

namespace mortonplan {

namespace detail {

const std::vector<std::string>& suite_config_keys() {
  static const std::vector<std::string> configs = [] {
    std::vector<std::string> c;
    for (const SyntheticConfig& s : paper_suite_configs()) c.push_back(synthetic_config_key(s));
    return c;
  }();
  return configs;
}

}  // namespace detail

const std::vector<ReproduceSetting>& reproduce_baselines() {
  static const std::vector<ReproduceSetting> b = {
      {"paper", "paper-style baseline (classic kd-tree, FCL)", {{"nn", "classic"}, {"collision", "fcl"}}},
      {"ours", "our baseline (nanoflann kd-tree, BVH)", {}},
  };
  return b;
}

const std::vector<ReproduceSetting>& reproduce_rules() {
  static const std::vector<ReproduceSetting> r = {
      {"paper",
       "the paper's memo rules (newest node, shared cells, final check only)",
       {{"memo-nn", "newest"}, {"col-mask-bits", "-1"}, {"verify", "goal"}}},
      {"ours", "our memo rules (the defaults)", {}},
  };
  return r;
}

Shard parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  const std::string t(text);
  auto number = [&](std::string_view part) -> long long {
    if (part.empty() || part.size() > 5 ||
        !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw InputError("--shard: expected I/N with 1 <= I <= N <= 10000, got '" + t + "'");
    return std::stoll(std::string(part));
  };
  if (slash == std::string_view::npos) number("");
  const long long i = number(text.substr(0, slash)), n = number(text.substr(slash + 1));
  if (i < 1 || n < 1 || n > 10000 || i > n)
    throw InputError("--shard: expected I/N with 1 <= I <= N <= 10000, got '" + t + "'");
  return {unsigned(i), unsigned(n)};
}

ReproduceProtocol ReproduceProtocol::full() {
  ReproduceProtocol p;
  p.configs = p.cycle_configs = p.paper_rules_cycle_configs = detail::suite_config_keys();
  return p;
}

ReproduceProtocol ReproduceProtocol::quick_set() {
  ReproduceProtocol p;
  p.quick = true;
  p.configs = detail::suite_config_keys();
  // Native: one scenario per configuration (the paper-style baseline under the paper's rules takes
  // 2-10 s a run, half of the native part's time).
  p.native_scenarios = 1;
  p.native_seeds = 2;
  // Cycle-level: every configuration once; the paper's rules (whose runs under the paper-style
  // baseline take minutes to hours under valgrind) on the smallest map with 10 obstacles only, with
  // the two stores the paper evaluates.
  p.cycle_configs = detail::suite_config_keys();
  p.cycle_scenarios = 1;
  p.cycle_seeds = 1;
  p.paper_rules_cycle_configs = {"l100_T10_N10"};
  p.paper_rules_variants = {"sw-linear", "hw-cam"};
  p.us101_native_seeds = 3;
  p.us101_cycle_seeds = 1;
  p.us101_paper_rules_cycles = false;
  return p;
}

void ReproduceProtocol::restrict_to(const std::vector<std::string>& subset) {
  for (const std::string& c : subset)
    if (!std::count(configs.begin(), configs.end(), c))
      throw InputError("--configs: unknown configuration '" + c + "' (known: " + join(configs, ", ") + ")");
  auto keep = [&](std::vector<std::string>& list) {
    std::erase_if(list, [&](const std::string& c) { return !std::count(subset.begin(), subset.end(), c); });
  };
  keep(configs);
  keep(cycle_configs);
  keep(paper_rules_cycle_configs);
  if (cycle_configs.empty() && !configs.empty()) cycle_configs = {configs.front()};
}

nlohmann::json ReproduceProtocol::to_json() const {
  return {{"quick", quick},
          {"native", native},
          {"cycles", cycles},
          {"configs", configs},
          {"native_scenarios", native_scenarios},
          {"native_seeds", native_seeds},
          {"cycle_configs", cycle_configs},
          {"cycle_scenarios", cycle_scenarios},
          {"cycle_seeds", cycle_seeds},
          {"paper_rules_cycle_configs", paper_rules_cycle_configs},
          {"paper_rules_variants", paper_rules_variants},
          {"us101_native_seeds", us101_native_seeds},
          {"us101_cycle_seeds", us101_cycle_seeds},
          {"us101_paper_rules_cycles", us101_paper_rules_cycles},
          {"us101_max_speed_mps", us101_max_speed_mps}};
}

ReproduceProtocol ReproduceProtocol::from_json(const nlohmann::json& j) {
  ReproduceProtocol p;
  p.quick = j.at("quick").get<bool>();
  p.native = j.at("native").get<bool>();
  p.cycles = j.at("cycles").get<bool>();
  p.configs = j.at("configs").get<std::vector<std::string>>();
  p.native_scenarios = j.at("native_scenarios").get<unsigned>();
  p.native_seeds = j.at("native_seeds").get<unsigned>();
  p.cycle_configs = j.at("cycle_configs").get<std::vector<std::string>>();
  p.cycle_scenarios = j.at("cycle_scenarios").get<unsigned>();
  p.cycle_seeds = j.at("cycle_seeds").get<unsigned>();
  p.paper_rules_cycle_configs = j.at("paper_rules_cycle_configs").get<std::vector<std::string>>();
  p.paper_rules_variants = j.at("paper_rules_variants").get<std::vector<std::string>>();
  p.us101_native_seeds = j.at("us101_native_seeds").get<unsigned>();
  p.us101_cycle_seeds = j.at("us101_cycle_seeds").get<unsigned>();
  p.us101_paper_rules_cycles = j.at("us101_paper_rules_cycles").get<bool>();
  p.us101_max_speed_mps = j.at("us101_max_speed_mps").get<double>();
  return p;
}

}  // namespace mortonplan
