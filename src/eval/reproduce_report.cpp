// `mortonplan reproduce`, phase 2: the report, step 3 (include/mortonplan/eval/detail/reproduce_figures.hpp):
// summary.json, figures.json and report.md rendered from the typed figures of compute_figures.
// Strings key a figure only here, where it is written.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/eval/detail/reproduce_figures.hpp"
#include "mortonplan/eval/reproduce.hpp"

namespace mortonplan {
namespace {

namespace fs = std::filesystem;
using detail::BaselineFigures;
using detail::kReproduceNaN;
using detail::ReproduceFigures;
using detail::SettingFigures;
using detail::StoreFigures;
using nlohmann::json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string fmt_x(double v) { return std::isfinite(v) ? format_fixed(v, 2) + "×" : "—"; }
std::string fmt_pct(double v) { return std::isfinite(v) ? format_fixed(100.0 * v, 1) + " %" : "—"; }

/// "paper-style baseline, paper's rules", "our baseline, our rules", ...
std::string setting_name(const std::string& baseline, const std::string& rules) {
  return std::string(baseline == "paper" ? "paper-style baseline" : "our baseline") + ", " +
         (rules == "paper" ? "paper's rules" : "our rules");
}

/// How the report explains a claim's difference from the paper.
enum class ClaimKind { Share, Length, Us101, Average, Other };

/// A claim of the paper's evaluation and our figure for it, read from a setting's figures.
struct Claim {
  const char* what;
  const char* paper_text;
  double paper;
  double (*value)(const SettingFigures&);
  ClaimKind kind;
  bool percent = false;
  /// For a best-configuration claim: where the best was measured.
  const std::string* (*where)(const SettingFigures&) = nullptr;
};

const std::vector<Claim>& claims() {
  using S = SettingFigures;
  static const std::vector<Claim> c = {
      {"Fig. 2: share of instructions in the software store (geometric mean)", "≈ 27 %", 0.27,
       [](const S& s) { return s.fig2_share; }, ClaimKind::Share, true},
      {"software store, native speedup (paper: Intel i7)", "1.96×", 1.96,
       [](const S& s) { return s.native_sw_speedup; }, ClaimKind::Average},
      {"software store, simulated speedup (average)", "2.28×", 2.28, [](const S& s) { return s.sw_linear.mean; },
       ClaimKind::Average},
      {"software store, simulated speedup (best configuration)", "6.74×", 6.74,
       [](const S& s) { return s.sw_linear.best; }, ClaimKind::Other, false,
       [](const S& s) { return &s.sw_linear.best_config; }},
      {"hashed software store, simulated speedup (not in the paper)", "—", kReproduceNaN,
       [](const S& s) { return s.sw_hashed.mean; }, ClaimKind::Other},
      {"hardware store, simulated speedup (average)", "8×", 8.0, [](const S& s) { return s.hw.mean; },
       ClaimKind::Average},
      {"hardware store, simulated speedup (best configuration)", "56.3×", 56.3, [](const S& s) { return s.hw.best; },
       ClaimKind::Other, false, [](const S& s) { return &s.hw.best_config; }},
      {"solution length vs baseline, software store", "1.42×", 1.42, [](const S& s) { return s.length_ratio_sw; },
       ClaimKind::Length},
      {"solution length vs baseline, hardware store", "1.65×", 1.65, [](const S& s) { return s.length_ratio_hw; },
       ClaimKind::Length},
      {"USA_US101-20_1_T-1, software store", "4.3×", 4.3, [](const S& s) { return s.us101_sw_speedup; },
       ClaimKind::Us101},
      {"USA_US101-20_1_T-1, hardware store", "35×", 35.0, [](const S& s) { return s.us101_hw_speedup; },
       ClaimKind::Us101},
      {"perfect-memo bound (`profile --free`, not in the paper)", "—", kReproduceNaN,
       [](const S& s) { return s.perfect_memo_bound; }, ClaimKind::Other},
  };
  return c;
}

// ---- summary.json and figures.json --------------------------------------------------------------------

/// A setting's block of summary.json (the keys of reproduce_summary_keys()).
json summary_block(const SettingFigures& f) {
  return {{"sw_linear_speedup", num(f.sw_linear.mean)},
          {"sw_hashed_speedup", num(f.sw_hashed.mean)},
          {"hw_speedup", num(f.hw.mean)},
          {"hw_speedup_best", num(f.hw.best)},
          {"fig2_share", num(f.fig2_share)},
          {"length_ratio_sw", num(f.length_ratio_sw)},
          {"length_ratio_hw", num(f.length_ratio_hw)},
          {"us101_sw_speedup", num(f.us101_sw_speedup)},
          {"us101_hw_speedup", num(f.us101_hw_speedup)},
          {"perfect_memo_bound", num(f.perfect_memo_bound)},
          {"native_sw_speedup", num(f.native_sw_speedup)},
          {"runs", f.runs},
          {"invalid_paths", f.invalid_paths}};
}

json summary_json(const ReproduceFigures& fig) {
  json S;
  S["machine"] = join(fig.meta.machines, "; ");
  S["quick"] = fig.meta.protocol.quick;
  S["baselines"] = json::object();
  S["paper_rules"] = json::object();
  for (const SettingFigures& f : fig.settings)
    (f.rules == "paper" ? S["paper_rules"] : S["baselines"])[f.baseline] = summary_block(f);
  return S;
}

json per_config(const std::map<std::string, double>& m) {
  json j = json::object();
  for (const auto& [c, v] : m) j[c] = num(v);
  return j;
}

json figures_json(const ReproduceFigures& fig) {
  json F;
  F["configs"] = fig.meta.protocol.configs;
  F["quick"] = fig.meta.protocol.quick;
  F["machine"] = join(fig.meta.machines, "; ");
  for (const ReproduceSetting& b : reproduce_baselines())
    F["baselines"].push_back({{"key", b.key}, {"title", b.title}});
  for (const ReproduceSetting& r : reproduce_rules()) F["rules"].push_back({{"key", r.key}, {"title", r.title}});
  F["paper"] = {{"fig2_share", 0.27},      {"native_sw_speedup", 1.96}, {"sw_linear_speedup", 2.28},
                {"hw_speedup", 8.0},       {"hw_speedup_best", 56.3},   {"length_ratio_sw", 1.42},
                {"length_ratio_hw", 1.65}, {"us101_sw_speedup", 4.3},   {"us101_hw_speedup", 35.0}};
  for (const BaselineFigures& b : fig.baselines) {
    F["perfect"][b.key] = per_config(b.perfect);
    F["instructions_per_iteration"][b.key] = per_config(b.instructions_per_iteration);
    F["native_time_ms"][b.key]["rrt"] = per_config(b.native_time_rrt);
  }
  for (const SettingFigures& f : fig.settings)
    for (const StoreFigures& s : f.stores) {
      F["modelled_speedup"][f.baseline][f.rules][s.store] = per_config(s.modelled_speedup);
      F["length_ratio"][f.baseline][f.rules][s.store] = per_config(s.length_ratio);
      F["store_share"][f.baseline][f.rules][s.store] = per_config(s.store_share);
      F["native_time_ms"][f.baseline][f.rules + ":" + s.store] = per_config(s.native_time_ms);
      F["native_speedup"][f.baseline][f.rules][s.store] = per_config(s.native_speedup);
      F["us101"][f.baseline][f.rules][s.store] = num(s.us101);
      F["us101_native"][f.baseline][f.rules][s.store] = num(s.us101_native);
    }
  F["sensitivity"] = json::array();
  for (const detail::SensitivityPoint& p : fig.sensitivity)
    F["sensitivity"].push_back({{"baseline", p.baseline},
                                {"rules", p.rules},
                                {"store", p.store},
                                {"config", p.config},
                                {"x", p.x},
                                {"y", p.y}});
  return F;
}

// ---- report.md -----------------------------------------------------------------------------------------

void write_header(std::ostream& md, const ReproduceFigures& fig) {
  const detail::ReproduceMeta& meta = fig.meta;
  const ReproduceProtocol& p = meta.protocol;
  const std::vector<std::string>& configs = p.configs;
  const auto& baselines = reproduce_baselines();
  const auto& rules = reproduce_rules();
  md << "# The paper's evaluation, reproduced\n\n";
  md << "Luo & Suh, \"Accelerating Path Planning for Autonomous Driving with Hardware-Assisted Memoization\": "
        "every figure and number of its evaluation, regenerated by `mortonplan reproduce"
     << (p.quick ? " --quick" : "") << "` (mortonplan " << meta.version << ").\n\n";
  md << "- machine: " << join(meta.machines, "; ") << "\n";
  auto list = [&](const std::vector<std::string>& l) {
    return l == configs ? std::string("every configuration") : l.empty() ? std::string("none") : join(l, ", ");
  };
  md << "- " << (p.quick ? "**quick run** (a reduced set: compare with a full run before quoting)" : "full run") << ": "
     << configs.size() << " configurations; native part " << p.native_scenarios << " scenario(s) × " << p.native_seeds
     << " seed(s) per configuration" << (p.native ? "" : " (not run)") << "; cycle-level part " << p.cycle_scenarios
     << " scenario(s) × " << p.cycle_seeds << " seed(s) on " << list(p.cycle_configs) << (p.cycles ? "" : " (not run)")
     << ", under the paper's rules on " << list(p.paper_rules_cycle_configs)
     << "; stores under the paper's rules: " << join(p.paper_rules_variants, ", ");
  md << "; USA_US101-20_1_T-1: " << (meta.us101.empty() ? std::string("not run (no file given)") : meta.us101) << "\n";
  if (meta.merged_from > 0) md << "- merged from " << meta.merged_from << " shards\n";
  md << "- wall time: " << format_fixed(meta.elapsed_s / 60.0, 1) << " min"
     << (meta.merged_from ? " (sum over shards)" : "") << "\n\n";
  md << "Two baselines: **" << baselines[0].title << "**, built as the paper describes its own, and **"
     << baselines[1].title << "**. Two rule sets for the memo: **" << rules[0].title << "** and **" << rules[1].title
     << "**. Simulated figures are modelled cycles on a 2 GHz in-order machine with the paper's caches "
        "(docs/hardware.md); native ones are medians of wall time on the machine above. Speedups are geometric means "
        "over configurations of per-run ratios against the same baseline's run of the same scenario and seed.\n\n";
}

void write_claims_table(std::ostream& md, const ReproduceFigures& fig) {
  md << "## The claims\n\n| claim | paper";
  for (const SettingFigures& f : fig.settings) md << " | " << setting_name(f.baseline, f.rules);
  md << " |\n|---|---";
  for (std::size_t i = 0; i < fig.settings.size(); ++i) md << "|---";
  md << "|\n";
  for (const Claim& c : claims()) {
    md << "| " << c.what << " | " << c.paper_text;
    for (const SettingFigures& f : fig.settings) md << " | " << (c.percent ? fmt_pct(c.value(f)) : fmt_x(c.value(f)));
    md << " |\n";
  }
  const std::pair<const char*, std::size_t SettingFigures::*> counts[] = {
      {"runs", &SettingFigures::runs},
      {"solved runs (the rest hit a limit)", &SettingFigures::solved},
      {"invalid paths (must be 0)", &SettingFigures::invalid_paths}};
  for (const auto& [label, field] : counts) {
    md << "| " << label << " | —";
    for (const SettingFigures& f : fig.settings) md << " | " << f.*field;
    md << " |\n";
  }
}

/// What the perfect-memo bound and the paper's rules say, once, before the claims.
void write_shared_differences(std::ostream& md, const ReproduceFigures& fig) {
  const double bound_paper = fig.setting("paper", "ours").perfect_memo_bound;
  const double bound_ours = fig.setting("ours", "ours").perfect_memo_bound;
  if (std::isfinite(bound_paper) || std::isfinite(bound_ours)) {
    md << "- **The perfect-memo bound** (every nearest-neighbour query and insertion and every exact motion check "
          "free): "
       << fmt_x(bound_paper) << " on the paper-style baseline, " << fmt_x(bound_ours)
       << " on ours (geometric means over the suite). No memo that keeps RRT's tree beats it; the gap between a "
          "store and the bound is what the store does not answer (samples far from the tree, cells not known free) "
          "and the iterations its answers add.\n";
  }
  const BaselineFigures &bp = fig.baseline("paper"), &bo = fig.baseline("ours");
  if (std::isfinite(bp.paper_rules_iterations) || std::isfinite(bo.paper_rules_iterations))
    md << "- **The paper's rules** (a cell's newest node for the nearest, shared cells, the final check only) cost "
          "iterations: their runs take a median "
       << fmt_x(bp.paper_rules_iterations) << " (paper-style baseline) and " << fmt_x(bo.paper_rules_iterations)
       << " (ours) the baseline's iterations on the same scenario and seed, since a failed final check removes "
          "its branch and the search goes on, and "
       << fmt_x(bp.paper_rules_instructions) << " and " << fmt_x(bo.paper_rules_instructions)
       << " its instructions, so each of their iterations costs more too. With them the hardware store's "
          "modelled speedup is "
       << fmt_x(fig.setting("paper", "paper").hw.mean) << " and " << fmt_x(fig.setting("ours", "paper").hw.mean)
       << ".\n";
}

/// The sentence on Fig. 2's share: it falls as the rest of an iteration gets dearer.
void write_share_difference(std::ostream& md, const ReproduceFigures& fig, const Claim& c) {
  const double sp = fig.setting("paper", "ours").fig2_share, so = fig.setting("ours", "ours").fig2_share;
  md << "The store's share falls as the rest of an iteration gets more expensive: with our rules " << fmt_pct(sp)
     << " on the paper-style baseline (" << format_fixed(fig.baseline("paper").instructions_per_iteration_mean, 0)
     << " instructions per baseline iteration) and " << fmt_pct(so) << " on ours ("
     << format_fixed(fig.baseline("ours").instructions_per_iteration_mean, 0) << "). ";
  if (std::isfinite(sp) && std::isfinite(so))
    md << ((c.paper - sp) * (c.paper - so) < 0
               ? "The paper's share lies between the two: its baseline's iterations cost less than the paper-style "
                 "one's here and more than ours."
               : (c.paper < std::min(sp, so) ? "The paper's share is below both: its baseline's iterations cost more "
                                               "than either here, or its store less."
                                             : "The paper's share is above both: its baseline's iterations cost less "
                                               "than either here, or its store more."));
}

/// One or two sentences per claim the paper gives a value for, from the numbers themselves.
void write_claim_difference(std::ostream& md, const ReproduceFigures& fig, const Claim& c, double bound_hi) {
  double lo = kReproduceNaN, hi = kReproduceNaN;
  const SettingFigures* highest = nullptr;
  for (const SettingFigures& f : fig.settings) {
    const double v = c.value(f);
    if (!std::isfinite(v)) continue;
    if (!(lo <= v)) lo = v;
    if (!(hi >= v)) hi = v, highest = &f;
  }
  md << "- **" << c.what << "** (paper " << c.paper_text << "): ";
  if (!highest) {
    md << "not measured in this run.\n";
    return;
  }
  auto show = [&](double v) { return c.percent ? fmt_pct(v) : fmt_x(v); };
  md << "here " << show(lo) << " to " << show(hi) << " (highest: " << setting_name(highest->baseline, highest->rules);
  if (c.where && !c.where(*highest)->empty()) md << ", on " << *c.where(*highest);
  md << "). ";
  if (c.kind == ClaimKind::Share) {
    write_share_difference(md, fig, c);
  } else if (c.kind == ClaimKind::Length) {
    md << (hi >= c.paper ? "The paper's longer paths are reproduced: they come from its rules (a cell's newest node "
                           "stands in for the nearest)."
                         : "Shorter than the paper's: here a failed final check removes the bad branch and the search "
                           "goes on, and with our rules the line's nearest earlier node is used, so the tree stays "
                           "close to the baseline's.");
  } else if (hi >= c.paper) {
    md << "The paper's value is reached under the setting named.";
  } else if (c.kind == ClaimKind::Us101) {
    md << "Below the paper's value under every setting. One real scenario over its seeds; the perfect memo runs "
          "on the suite only, so set it beside the suite's figure for the same store.";
  } else {
    md << "Below the paper's value under every setting" << (hi > 1 ? "" : ", and no faster than the baseline");
    // Only an average over the suite compares with the bound's average.
    if (c.kind == ClaimKind::Average && bound_hi > 0 && bound_hi < c.paper)
      md << "; even the perfect-memo bound is below the paper's figure: what holds the rest is the part of an "
            "iteration no memo removes (sampling, steering, the static checks, the tree's bookkeeping).";
    else
      md << "; the perfect-memo bound above is its ceiling.";
  }
  md << "\n";
}

void write_figures_and_bound(std::ostream& md, const ReproduceFigures& fig) {
  md << "\n## Figures\n\n";
  const std::pair<const char*, const char*> figs[] = {
      {"fig2_share.png", "Fig. 2: share of instructions in the software (linear) store, per configuration"},
      {"native_time.png", "Execution time of the baseline and the software stores, native, per configuration"},
      {"modelled_speedup.png", "Modelled speedups of the software and hardware stores, per configuration"},
      {"lengths.png", "Solution length relative to the baseline, per configuration"},
      {"us101.png", "USA_US101-20_1_T-1: modelled speedups"},
      {"sensitivity.png",
       "Sensitivity: memo speedup against the baseline's cost per iteration (one point per baseline, "
       "configuration and store), with the perfect-memo bound"},
  };
  for (const auto& [file, caption] : figs) md << "### " << caption << "\n\n![" << caption << "](" << file << ")\n\n";
  md << "## The perfect-memo bound and the baseline's cost per iteration\n\n"
     << "| baseline | instructions per iteration (rrt) | perfect-memo bound | hardware store, our rules | share of the "
        "bound's gain reached |\n|---|---|---|---|---|\n";
  for (const ReproduceSetting& b : reproduce_baselines()) {
    const double ipi = fig.baseline(b.key).instructions_per_iteration_mean;
    const SettingFigures& ours = fig.setting(b.key, "ours");
    const double bound = ours.perfect_memo_bound, hw = ours.hw.mean;
    // Gain as time removed: (1 - 1/hw) / (1 - 1/bound).
    const double reached =
        std::isfinite(bound) && std::isfinite(hw) && bound > 1 ? (1 - 1 / hw) / (1 - 1 / bound) : kReproduceNaN;
    md << "| " << b.title << " | " << (std::isfinite(ipi) ? format_fixed(ipi, 0) : "—") << " | " << fmt_x(bound)
       << " | " << fmt_x(hw) << " | " << fmt_pct(reached) << " |\n";
  }
  md << "\n## Files\n\n"
     << "- `runs.jsonl`: every run (native: bench's record without the path; cycle-level: profile's record), tagged "
        "with `part`, `baseline`, `rules`, `variant`\n"
     << "- `summary.json`: the outcome in the keys docs/reproduce.md lists; `figures.json`: what the figures draw\n"
     << "- `meta.json`: the protocol, machine(s) and version; `scenarios/`: the generated suite\n"
     << "- redraw without running: `mortonplan reproduce --from DIR`\n";
}

std::string report_markdown(const ReproduceFigures& fig) {
  std::ostringstream md;
  write_header(md, fig);
  write_claims_table(md, fig);
  // One or two sentences per difference, from the numbers themselves. What several claims share (the
  // perfect-memo bound; why the paper's rules lose) is said once, before them.
  md << "\n### What the differences say\n\n";
  write_shared_differences(md, fig);
  // The better baseline's bound, for the averages the paper's figures are set against.
  const double bp = fig.setting("paper", "ours").perfect_memo_bound,
               bo = fig.setting("ours", "ours").perfect_memo_bound;
  const double bound_hi = std::max(std::isfinite(bp) ? bp : 0.0, std::isfinite(bo) ? bo : 0.0);
  for (const Claim& c : claims())
    if (std::isfinite(c.paper)) write_claim_difference(md, fig, c, bound_hi);
  write_figures_and_bound(md, fig);
  return md.str();
}

}  // namespace

ReproduceReport render_report(const ReproduceFigures& figures) {
  ReproduceReport out;
  out.summary = summary_json(figures);
  out.figures = figures_json(figures);
  out.markdown = report_markdown(figures);
  return out;
}

ReproduceReport build_report(const fs::path& dir) {
  return render_report(detail::compute_figures(detail::read_run_records(dir)));
}

void write_report(const ReproduceReport& report, const fs::path& dir) {
  auto write = [&](const char* name, const std::string& text) {
    std::ofstream f(dir / name, std::ios::binary | std::ios::trunc);
    if (!f || !(f << text) || !f.flush()) throw InputError("--out: cannot write " + (dir / name).string());
  };
  write("summary.json", report.summary.dump(2) + "\n");
  write("figures.json", report.figures.dump(1) + "\n");
  write("report.md", report.markdown);
}

}  // namespace mortonplan
