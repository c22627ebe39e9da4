// `mortonplan generate`.
#include <iostream>

#include "cli_common.hpp"
#include "mortonplan/core/error.hpp"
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

  /// The style options (allowed with and without --suite) applied to c.
  void apply_style(SyntheticConfig& c) const {
    if (style_opt_->count()) c.style = parse_choice(kSyntheticStyleChoices, style_, "--style");
    if (gap_opt_->count() && c.style != SyntheticStyle::Gate && c.style != SyntheticStyle::Corridor)
      throw InputError("--gap: only with --style gate or corridor");
    if (window_opt_->count() && c.style != SyntheticStyle::Gate) throw InputError("--window: only with --style gate");
    if (gap_opt_->count()) c.gap = parse_real_in(gap_, "--gap", 1e-9, 1e6);
    if (window_opt_->count()) c.window = static_cast<int>(parse_integer_in(window_, "--window", 1, 100000));
    c.exact_time_goal = exact_time_goal_;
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
        apply_style(c);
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
    if (map_opt_->count()) c.map_size = parse_real_in(map_size_, "--map-size", 1e-9, 1e6);
    if (steps_opt_->count()) c.time_steps = static_cast<int>(parse_integer_in(steps_, "--time-steps", 1, 100000));
    if (obst_opt_->count()) c.obstacles = static_cast<int>(parse_integer_in(obstacles_, "--obstacles", 0, 100000));
    if (seed_opt_->count()) c.seed = parse_seed(seed_, "--seed");
    apply_style(c);
    write_commonroad(generate_synthetic(c), out_);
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
