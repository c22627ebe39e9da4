// `mortonplan reproduce`'s run directory: the variants of a baseline, meta.json, the merge of
// shard directories and the summary's keys (include/mortonplan/eval/detail/reproduce_files.hpp,
// include/mortonplan/eval/reproduce.hpp).
#include "mortonplan/eval/detail/reproduce_files.hpp"

#include <algorithm>
#include <fstream>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/reproduce.hpp"

namespace mortonplan {

namespace fs = std::filesystem;

namespace detail {

std::vector<std::string> perfect_memo_functions(const std::string& baseline_key) {
  const std::string index = baseline_key == "paper" ? "ClassicKdIndex" : "KdTreeIndex";
  // Planners check motions through motion_fault; the final validation of a path through check_motion.
  return {"mortonplan::" + index + "::nearest_before*", "mortonplan::" + index + "::add*",
          "mortonplan::MotionValidator::motion_fault(*", "mortonplan::MotionValidator::check_motion(*"};
}

std::vector<ReproduceVariant> reproduce_variants(const std::string& baseline_key) {
  const auto& bs = reproduce_baselines();
  const auto b = std::find_if(bs.begin(), bs.end(), [&](const ReproduceSetting& s) { return s.key == baseline_key; });
  if (b == bs.end()) throw InputError("reproduce: unknown baseline '" + baseline_key + "'");
  std::vector<ReproduceVariant> out;
  out.push_back({"rrt", b->key, "-", "rrt", b->params, {}, false});
  const std::pair<const char*, const char*> stores[] = {
      {"sw-linear", "linear"}, {"sw-hashed", "hashed"}, {"hw-cam", "cam"}};
  for (const ReproduceSetting& r : reproduce_rules()) {
    for (const auto& [label, store] : stores) {
      ParamOverrides p = b->params;
      p.insert(p.end(), r.params.begin(), r.params.end());
      p.emplace_back("store", store);
      out.push_back({label, b->key, r.key, "rrt-morton", p, {}, false});
    }
  }
  out.push_back({"perfect", b->key, "-", "rrt", b->params, perfect_memo_functions(b->key), true});
  return out;
}

void write_meta(const ReproduceMeta& m, const std::filesystem::path& dir) {
  const nlohmann::json j = {{"version", m.version},
                            {"machines", m.machines},
                            {"protocol", m.protocol.to_json()},
                            {"shard", std::to_string(m.shard.index) + "/" + std::to_string(m.shard.count)},
                            {"merged_from", m.merged_from},
                            {"us101", m.us101},
                            {"binary", m.binary},
                            {"complete", m.complete},
                            {"elapsed_s", m.elapsed_s}};
  // Written beside and renamed over meta.json, so that a run killed while writing it leaves the
  // last whole one (--resume reads it).
  const auto file = dir / kMetaFile, part = dir / kMetaPartFile;
  {
    std::ofstream f(part, std::ios::binary | std::ios::trunc);
    if (!f || !(f << j.dump(2) << '\n') || !f.flush()) throw InputError("--out: cannot write " + part.string());
  }
  std::error_code ec;
  std::filesystem::rename(part, file, ec);
  if (ec) throw InputError("--out: cannot write " + file.string() + ": " + ec.message());
}

ReproduceMeta read_meta(const std::filesystem::path& dir) {
  const auto file = dir / kMetaFile;
  std::ifstream f(file, std::ios::binary);
  if (!f) throw InputError(file.string() + ": cannot read (not a reproduce run directory?)");
  try {
    const nlohmann::json j = nlohmann::json::parse(f);
    ReproduceMeta m;
    m.version = j.at("version").get<std::string>();
    m.machines = j.at("machines").get<std::vector<std::string>>();
    m.protocol = ReproduceProtocol::from_json(j.at("protocol"));
    m.shard = parse_shard(j.at("shard").get<std::string>());
    m.merged_from = j.at("merged_from").get<unsigned>();
    m.us101 = j.at("us101").get<std::string>();
    m.binary = j.value("binary", "");
    m.complete = j.at("complete").get<bool>();
    m.elapsed_s = j.at("elapsed_s").get<double>();
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": malformed (" + one_line(e.what()) + ")");
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

}  // namespace detail

void merge_shards(std::span<const fs::path> dirs, const fs::path& out) {
  if (dirs.empty()) throw InputError("reproduce merge: no shard directories given");
  std::vector<detail::ReproduceMeta> metas;
  for (const fs::path& d : dirs) {
    std::error_code ec;
    if (fs::exists(out, ec) && fs::equivalent(d, out, ec))
      throw InputError("reproduce merge: --out " + out.string() + " is one of the shards");
    metas.push_back(detail::read_meta(d));
    if (!metas.back().complete)
      throw InputError("reproduce merge: " + d.string() + ": the run did not finish (meta.json: complete false)");
  }
  const unsigned n = metas[0].shard.count;
  std::vector<int> by_index(n + 1, -1);
  for (std::size_t i = 0; i < metas.size(); ++i) {
    const detail::ReproduceMeta& m = metas[i];
    if (m.shard.count != n || !(m.protocol == metas[0].protocol) ||
        fs::path(m.us101).filename() != fs::path(metas[0].us101).filename())
      throw InputError("reproduce merge: " + dirs[i].string() +
                       " belongs to another run (shard count, protocol or "
                       "US101 file differ from " +
                       dirs[0].string() + ")");
    if (by_index[m.shard.index] >= 0)
      throw InputError("reproduce merge: shard " + std::to_string(m.shard.index) + "/" + std::to_string(n) +
                       " given twice (" + dirs[by_index[m.shard.index]].string() + ", " + dirs[i].string() + ")");
    by_index[m.shard.index] = int(i);
  }
  for (unsigned k = 1; k <= n; ++k)
    if (by_index[k] < 0)
      throw InputError("reproduce merge: shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (!fs::is_directory(out)) throw InputError("--out: cannot create directory " + out.string());
  std::ofstream runs(out / detail::kRunsFile, std::ios::binary | std::ios::trunc);
  detail::ReproduceMeta merged = metas[0];
  merged.machines.clear();
  merged.shard = {1, 1};
  merged.merged_from = n;
  merged.elapsed_s = 0;
  for (const detail::ReproduceMeta& m : metas)
    if (m.binary != merged.binary) merged.binary = "several builds";
  for (unsigned k = 1; k <= n; ++k) {
    const detail::ReproduceMeta& m = metas[by_index[k]];
    for (const std::string& machine : m.machines)
      if (std::find(merged.machines.begin(), merged.machines.end(), machine) == merged.machines.end())
        merged.machines.push_back(machine);
    merged.elapsed_s += m.elapsed_s;
    std::ifstream in(dirs[by_index[k]] / detail::kRunsFile, std::ios::binary);
    if (!in) throw InputError("reproduce merge: cannot read " + (dirs[by_index[k]] / detail::kRunsFile).string());
    if (in.peek() != std::char_traits<char>::eof()) runs << in.rdbuf();
  }
  if (!runs.flush()) throw InputError("--out: cannot write " + (out / detail::kRunsFile).string());
  detail::write_meta(merged, out);
}

const std::vector<std::string>& reproduce_summary_keys() {
  static const std::vector<std::string> k = {"sw_linear_speedup",  "sw_hashed_speedup", "hw_speedup",
                                             "hw_speedup_best",    "fig2_share",        "length_ratio_sw",
                                             "length_ratio_hw",    "us101_sw_speedup",  "us101_hw_speedup",
                                             "perfect_memo_bound", "native_sw_speedup", "runs",
                                             "invalid_paths"};
  return k;
}

}  // namespace mortonplan
