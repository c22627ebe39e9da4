// `mortonplan plot` and `mortonplan demo`.
#include <iostream>

#include "cli_common.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/eval/plot_data.hpp"
#include "mortonplan/io/commonroad_reader.hpp"
#include "mortonplan/io/commonroad_writer.hpp"
#include "mortonplan/io/synthetic.hpp"
#include "mortonplan/planner/planner.hpp"
#include "mortonplan/service/result_json.hpp"

namespace mortonplan::cli {
namespace {

class PlotCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand("plot", "draw a scenario (and a result's path) to PNG/SVG/PDF with tools/plot.py");
    sub->add_option("scenario", scenario_, "CommonRoad XML file")->required();
    sub->add_option("result", result_, "result JSON whose path to draw (optional)");
    sub->add_option("-o,--output", out_, "output image: .png, .svg or .pdf")->required();
    problem_.add_to(*sub);
    limit_.add_to(*sub);
    radius_opt_ = sub->add_option("--radius", radius_,
                                  "vehicle radius drawn along the path [map units] (default: "
                                  "the result's, else 0)");
  }

  int run() override {
    check_plot_output(out_, "-o");
    std::vector<UsedFile> inputs{{scenario_, "the scenario"}};
    if (!result_.empty()) inputs.push_back({result_, "the result"});
    check_output_path(out_, "-o", inputs);
    std::optional<double> radius;
    if (radius_opt_->count()) radius = parse_real_in(radius_, "--radius", 0.0, 1e300);
    const std::optional<std::int64_t> flag_problem = problem_.id();
    const Scenario s = load_scenario(scenario_, limit_.bytes());
    ResultFile rf;
    if (!result_.empty()) rf = read_result_file(result_, limit_.bytes());
    std::optional<std::size_t> pi;
    if (!s.problems.empty() || flag_problem || rf.planning_problem)
      pi = choose_problem(s, flag_problem ? flag_problem : rf.planning_problem, scenario_);
    if (!radius) radius = rf.constraints ? rf.constraints->radius : 0.0;
    std::string title = s.info.benchmark_id.empty() ? scenario_ : s.info.benchmark_id;
    if (!rf.status.empty()) title += " (" + rf.status + ")";
    render_plot(make_plot_data(s, pi, rf.path, *radius, title), out_);
    std::cout << "wrote " << out_ << "\n";
    return 0;
  }

 private:
  std::string scenario_, result_, out_, radius_;
  CLI::Option* radius_opt_ = nullptr;
  ProblemFlag problem_;
  InputLimitFlag limit_;
};

class DemoCommand : public Command {
 public:
  void add_to(CLI::App& app) override {
    sub = app.add_subcommand("demo",
                             "quick start: generate a synthetic scenario (l=100, T=100, N=10), plan it with rrt, "
                             "write scenario.xml, result.json and path.png");
    sub->add_option("--out", out_, "output directory (default ./mortonplan-demo)");
    seed_opt_ = sub->add_option("--seed", seed_, "seed of the scenario and the planner, integer >= 0 (default 1)");
  }

  int run() override {
    const std::uint64_t seed = seed_opt_->count() ? parse_seed(seed_, "--seed") : 1;
    const std::filesystem::path dir(out_);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw InputError("--out: cannot create directory " + out_ + (ec ? " (" + ec.message() + ")" : ""));
    SyntheticConfig cfg;
    cfg.map_size = 100;
    cfg.time_steps = 100;
    cfg.obstacles = 10;
    cfg.seed = seed;
    const std::filesystem::path xml = dir / "scenario.xml", json = dir / "result.json", png = dir / "path.png";
    write_commonroad(generate_synthetic(cfg), xml);
    // Plan what is on disk, so that `mortonplan validate` on the written files agrees.
    const Scenario s = read_commonroad(xml);
    PlanOptions options;  // rrt at its defaults
    options.seed = seed;
    const PlanningRun run = plan(planning_request(s, options, resolve_planner(options), xml.string()));
    const PlanResult& result = run.result;
    write_json(run_to_json(result, run.record), json.string(), "--out");
    std::cout << summary_text(run);
    std::string plotted = ", " + png.string();
    try {
      render_plot(make_plot_data(s, run.problem_index, result.path, run.record.constraints.radius,
                                 s.info.benchmark_id + " (" + (run.solved() ? "solved" : "failed") + ")"),
                  png);
    } catch (const InputError& e) {
      std::cout << "note: path.png not written: " << e.what() << "\n";
      plotted.clear();
    }
    std::cout << "wrote " << xml.string() << ", " << json.string() << plotted << " (folder " << dir.string() << ")\n"
              << "check it: mortonplan validate " << xml.string() << " " << json.string() << "\n";
    return result.status == PlanStatus::Solved ? 0 : 1;
  }

 private:
  std::string out_ = "mortonplan-demo", seed_;
  CLI::Option* seed_opt_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_plot_command() { return std::make_unique<PlotCommand>(); }
std::unique_ptr<Command> make_demo_command() { return std::make_unique<DemoCommand>(); }

}  // namespace mortonplan::cli
