// coba verify | coba gantt
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/input.hpp"
#include "coba/io/number.hpp"
#include "coba/options.hpp"
#include "coba/model/load.hpp"
#include "coba/verify/check.hpp"
#include "coba/verify/gantt.hpp"
#include "coba/verify/json.hpp"

namespace coba::apps {
namespace {

struct VerifyOptions {
  std::string instance;
  std::string allocation;
  double epsilon = verify::CheckOptions{}.epsilon;
  bool json = false;
};

struct GanttOptions {
  std::string instance;
  std::string allocation;
  std::string output;
  double epsilon = verify::CheckOptions{}.epsilon;
};

/// The instance and allocation, both readable and the instance meaningful.
struct Inputs {
  model::Instance instance;
  model::Allocation allocation;
};

/// Loads both files; on failure reports why (exit 2) and returns nothing.
std::optional<Inputs> load_inputs(const std::string& instance_path, const std::string& allocation_path) {
  model::LoadResult loaded = model::load_instance(instance_path);
  if (!loaded.error.message.empty()) {
    std::cerr << "coba: " << loaded.error.describe() << '\n';
    return std::nullopt;
  }
  if (!loaded.problems.empty()) {
    std::cerr << "coba: " << io::source_name(instance_path) << ": instance is not meaningful: " << loaded.problems.size() << " problem"
              << (loaded.problems.size() == 1 ? "" : "s") << '\n';
    for (const model::Problem& p : loaded.problems) std::cerr << "  " << p.describe() << '\n';
    return std::nullopt;
  }
  model::AllocationRead read = model::read_allocation_file(allocation_path);
  if (!read.ok()) {
    std::cerr << "coba: " << read.error.describe() << '\n';
    return std::nullopt;
  }
  return Inputs{std::move(loaded.instance), std::move(read.allocation)};
}

int run_verify(const VerifyOptions& opt) {
  if (const std::string conflict = output_conflict({opt.instance, opt.allocation}, {}); !conflict.empty()) {
    std::cerr << "coba: " << conflict << '\n';
    return kExitBadInput;
  }
  const std::optional<Inputs> inputs = load_inputs(opt.instance, opt.allocation);
  if (!inputs) return kExitBadInput;
  const verify::Report report = verify::check_allocation(inputs->instance, inputs->allocation, {opt.epsilon});
  if (opt.json) {
    fmt::print("{}\n", verify::report_json(report).dump(2));
  } else {
    for (const verify::Violation& v : report.violations) fmt::print("{}\n", v.describe());
    const std::string cost = report.computed_total_cost ? fmt::format("total cost {}", io::human_number(*report.computed_total_cost, opt.epsilon))
                                                        : std::string("total cost unknown");
    if (report.valid()) {
      fmt::print("{}: valid ({} awards, {})\n", io::source_name(opt.allocation), inputs->allocation.awards.size(), cost);
    } else {
      fmt::print("{}: INVALID: {} violation{} ({} awards, {})\n", io::source_name(opt.allocation), report.violations.size(),
                 report.violations.size() == 1 ? "" : "s", inputs->allocation.awards.size(), cost);
    }
  }
  return report.valid() ? kExitOk : kExitNegative;
}

int run_gantt(const GanttOptions& opt) {
  OpenedOutputs outputs = open_outputs({opt.instance, opt.allocation}, {opt.output});
  if (!outputs.ok()) {
    std::cerr << "coba: " << outputs.error << '\n';
    return kExitBadInput;
  }
  const std::optional<Inputs> inputs = load_inputs(opt.instance, opt.allocation);
  if (!inputs) return kExitBadInput;
  const verify::Report report = verify::check_allocation(inputs->instance, inputs->allocation, {opt.epsilon});
  if (!finish_output(*outputs.files[0], [&](std::ostream& o) {
        o << verify::render_gantt_svg(inputs->instance, inputs->allocation, report);
      })) {
    return kExitBadInput;
  }
  // The chart shows an invalid allocation as well: that is not a failure of this command.
  fmt::print("{}: {} ({})\n", opt.output, report.valid() ? "valid" : "INVALID",
             report.valid() ? "no violations" : fmt::format("{} violations drawn", report.violations.size()));
  return kExitOk;
}

CLI::Option* add_epsilon(CLI::App* cmd, double& epsilon) {
  return cmd->add_option("--epsilon", epsilon,
                         "Tolerance of every comparison (a <= b means a <= b + epsilon): a number from 0 to 1, for "
                         "rounding, not a slack")
      ->check(between(0, 1))
      ->capture_default_str();
}

}  // namespace

void add_verify_commands(CLI::App& app, int& exit_code) {
  auto vopt = std::make_shared<VerifyOptions>();
  CLI::App* verify_cmd = app.add_subcommand(
      "verify", "Check an allocation against its instance, every rule; exit 0 valid, 1 invalid, 2 unreadable");
  verify_cmd->add_option("instance", vopt->instance, "Instance file (coba-instance 1; -: standard input)")->required();
  verify_cmd->add_option("allocation", vopt->allocation, "Allocation file (coba-allocation 1; -: standard input)")->required();
  add_epsilon(verify_cmd, vopt->epsilon);
  verify_cmd->add_flag("--json", vopt->json, "Print the report as JSON");
  verify_cmd->callback([vopt, &exit_code] { exit_code = run_verify(*vopt); });

  auto gopt = std::make_shared<GanttOptions>();
  CLI::App* gantt = app.add_subcommand(
      "gantt", "Draw an allocation as a Gantt chart (SVG), violations in red; exit 0 written, 2 unreadable");
  gantt->add_option("instance", gopt->instance, "Instance file (coba-instance 1; -: standard input)")->required();
  gantt->add_option("allocation", gopt->allocation, "Allocation file (coba-allocation 1; -: standard input)")->required();
  gantt->add_option("-o,--output", gopt->output, "SVG file to write (-: standard output)")->required();
  add_epsilon(gantt, gopt->epsilon);
  gantt->callback([gopt, &exit_code] { exit_code = run_gantt(*gopt); });
}

}  // namespace coba::apps
