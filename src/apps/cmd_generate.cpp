// `mortonplan generate`.
#include <iostream>

#include "cli_common.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/files.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "mortonplan/io/synthetic.hpp"

namespace mortonplan::cli {
namespace {

class GenerateCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand(
        "generate", "write the paper's synthetic scenarios (one file, or the 12-config suite), or styled variants");
    map_opt_ = sub->add_option("--map-size", map_size_, "map edge l [map units], in (0, 1e6] (default 100)");
    steps_opt_ = sub->add_option("--time-steps", steps_, "horizon T [time steps], 1..100000 (default 10)");
    obst_opt_ = sub->add_option("--obstacles", obstacles_, "number of moving boxes N, 0..100000 (default 5)");
    seed_opt_ = sub->add_option("--seed", seed_, "random seed, integer >= 0 (default 1)");
    out_opt_ = sub->add_option("-o,--output", out_, "output CommonRoad XML file (single scenario)");
    suite_opt_ = sub->add_option("--suite", suite_, "write the 12 paper configurations x --seeds into DIR");
    seeds_opt_ = sub->add_option("--seeds", seeds_, "with --suite: seeds 1..M per configuration, 1..10000 (default 1)");
    style_opt_ = sub->add_option("--style", style_,
                                 "what the map holds besides the boxes: " + choice_list(kSyntheticStyleChoices, ", ") +
                                     " (docs/commonroad.md, \"Synthetic styles\"; default paper)");
    gap_opt_ = sub->add_option("--gap", gap_,
                               "gate and corridor styles: width of the openings [map units], in (0, l/2) (default: "
                               "gate l/20, corridor l/50)");
    window_opt_ =
        sub->add_option("--window", window_, "gate style: time steps the door is open, 1..T-2 (default max(1, T/10))");
    sub->add_flag("--exact-time-goal", exact_time_goal_, "the goal's time is exactly T instead of [0, T]");
  }

  /// The options given, by flag name; with `all` false only the style options (allowed with --suite).
  ParamOverrides given(bool all) const {
    ParamOverrides out;
    const std::pair<CLI::Option*, const std::string*> opts[] = {
        {map_opt_, &map_size_}, {steps_opt_, &steps_}, {obst_opt_, &obstacles_}, {seed_opt_, &seed_},
        {style_opt_, &style_},  {gap_opt_, &gap_},     {window_opt_, &window_}};
    for (const auto& [o, v] : opts)
      if (o->count() && (all || (o != map_opt_ && o != steps_opt_ && o != obst_opt_ && o != seed_opt_)))
        out.emplace_back(o->get_name().substr(2), *v);
    if (exact_time_goal_) out.emplace_back("exact-time-goal", "true");
    return out;
  }

  int run() override {
    if (suite_opt_->count()) {
      for (CLI::Option* o : {out_opt_, map_opt_, steps_opt_, obst_opt_, seed_opt_})
        if (o->count()) throw InputError(o->get_name() + ": not allowed with --suite");
      const long long m = seeds_opt_->count() ? parse_integer_in(seeds_, "--seeds", 1, 10000) : 1;
      std::error_code ec;
      std::filesystem::create_directories(suite_, ec);
      if (ec || !std::filesystem::is_directory(suite_))
        throw InputError("--suite: cannot create directory " + suite_ + (ec ? " (" + ec.message() + ")" : ""));
      std::size_t n = 0;
      for (SyntheticConfig c : paper_suite_configs()) {
        apply_synthetic_options(c, given(false));
        for (long long s = 1; s <= m; ++s) {
          c.seed = static_cast<std::uint64_t>(s);
          write_commonroad(generate_synthetic(c), std::filesystem::path(suite_) / (synthetic_name(c) + ".xml"));
          ++n;
        }
      }
      std::cout << "wrote " << n << " scenarios to " << suite_ << "\n";
      return 0;
    }
    if (seeds_opt_->count()) throw InputError("--seeds: only with --suite (use --seed for one scenario)");
    if (!out_opt_->count()) throw InputError("generate: expected -o FILE.xml or --suite DIR");
    SyntheticConfig c;
    apply_synthetic_options(c, given(true));
    check_output_path(out_, "-o");
    const Scenario scenario = generate_synthetic(c);
    try {
      write_commonroad(scenario, out_);
    } catch (const InputError& e) {
      throw InputError("-o: " + std::string(e.what()));
    }
    std::cout << "wrote " << synthetic_name(c) << " to " << out_ << "\n";
    return 0;
  }

 private:
  std::string map_size_, steps_, obstacles_, seed_, out_, suite_, seeds_, style_, gap_, window_;
  bool exact_time_goal_ = false;
  CLI::Option *map_opt_ = nullptr, *steps_opt_ = nullptr, *obst_opt_ = nullptr, *seed_opt_ = nullptr,
              *out_opt_ = nullptr, *suite_opt_ = nullptr, *seeds_opt_ = nullptr, *style_opt_ = nullptr,
              *gap_opt_ = nullptr, *window_opt_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_generate_command() { return std::make_unique<GenerateCommand>(); }

}  // namespace mortonplan::cli
