// coba gen: random instances (model/include/coba/model/generate.hpp).
#include <fmt/format.h>
#include <iostream>
#include <memory>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/options.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/json_io.hpp"

namespace coba::apps {
namespace {

struct GenCommandOptions {
  model::GenerateOptions generate;
  int count = 1;
  std::string output;  ///< a file (count 1) or a folder prefix (count > 1); empty: stdout
};

int run_gen(const GenCommandOptions& opt) {
  if (const std::string bad = model::check_options(opt.generate); !bad.empty()) {
    std::cerr << "coba gen: " << bad << '\n';
    return kExitBadInput;
  }
  const bool to_stdout = opt.output.empty() || opt.output == kStdoutName;
  if (opt.count > 1 && to_stdout) {
    std::cerr << "coba gen: --count > 1 needs -o PREFIX (files PREFIX-<seed>.json)\n";
    return kExitBadInput;
  }
  for (int k = 0; k < opt.count; ++k) {
    model::GenerateOptions g = opt.generate;
    g.seed = opt.generate.seed + static_cast<std::uint64_t>(k);
    const model::Instance inst = model::generate_instance(g);
    if (to_stdout) {
      model::write_instance(std::cout, inst);
      continue;
    }
    const std::string path = opt.count == 1 ? opt.output : fmt::format("{}-{}.json", opt.output, g.seed);
    AtomicFile out(path);
    if (!out.is_open()) {
      std::cerr << "coba gen: " << path << ": cannot write\n";
      return kExitBadInput;
    }
    model::write_instance(out.stream(), inst);
    std::string error;
    if (!out.commit(error)) {
      std::cerr << "coba gen: " << error << '\n';
      return kExitBadInput;
    }
  }
  return kExitOk;
}

}  // namespace

/// The generator's options, shared by every command that generates instances.
void add_generate_options(CLI::App& cmd, model::GenerateOptions& g) {
  cmd.add_option("--seed", g.seed, "Seed (instance k of --count uses seed + k)")->capture_default_str();
  cmd.add_option("--robots", g.robots, fmt::format("Robots (the first, a0, is the auctioneer), at most {}", model::kMaxGeneratedRobots))->capture_default_str();
  cmd.add_option("--types", g.types, fmt::format("Robot types, at most {}", model::kMaxGeneratedTypes))->capture_default_str();
  cmd.add_option("--subnetworks", g.subnetworks, "Sub-networks (the auctioneer is in N1)")->capture_default_str();
  cmd.add_option("--depth", g.depth, fmt::format("Tree depth, at most {}", model::kMaxGeneratedDepth))->capture_default_str();
  cmd.add_option("--min-branching", g.min_branching, "Fewest children of an inner node")->capture_default_str();
  cmd.add_option("--max-branching", g.max_branching, fmt::format("Most children of an inner node, at most {}", model::kMaxGeneratedBranching))->capture_default_str();
  cmd.add_option("--max-nodes", g.max_nodes, fmt::format("Most tree nodes, at most {}", model::kMaxGeneratedNodes))->capture_default_str();
  cmd.add_option("--or-share", g.or_share, "Share of inner nodes that are OR")->capture_default_str();
  cmd.add_option("--constraint-density", g.constraint_density, "Share of AND sibling pairs constrained")->capture_default_str();
  cmd.add_option("--tightness", g.tightness, "Share of the non-planted basic relations a set excludes")->capture_default_str();
  cmd.add_option("--point-constraints", g.point_constraint_share, "Share of AND nodes with an interval-point constraint")
      ->capture_default_str();
  cmd.add_option("--windows", g.window_share, "Share of nodes with a window")->capture_default_str();
  cmd.add_option("--window-slack", g.window_slack, "Window slack, as a share of the horizon")->capture_default_str();
  cmd.add_option("--acquaintance-density", g.acquaintance_density, "Share of acquaintance degrees > 0")->capture_default_str();
  cmd.add_option("--bid-density", g.bid_density, "Share of cost-model direct leaf bids kept")->capture_default_str();
  cmd.add_option("--absent", g.absent_share, "Share of leaves nobody bids on directly")->capture_default_str();
  cmd.add_option("--indirect", g.indirect_share, "Share of cost-model indirect bids kept")->capture_default_str();
  cmd.add_option("--inner-bids", g.inner_bid_share, "Share of cost-model inner-node bids kept")->capture_default_str();
  cmd.add_option("--auctioneer-relays", g.auctioneer_relay_share,
                 "Share of the auctioneer's cost-model indirect bids kept (on leaves it cannot do and keeps no reserve on)")
      ->capture_default_str();
  cmd.add_option("--reserve", g.reserve_share, "Share of the auctioneer's reserves kept")->capture_default_str();
  cmd.add_option("--reserve-markup", g.reserve_markup, "Reserve cost = own cost x markup")->capture_default_str();
  cmd.add_option("--cost-noise", g.cost_noise, "Bid cost x U(1-noise, 1+noise)")->capture_default_str();
  cmd.add_option("--arena", g.arena, "Side of the square arena")->capture_default_str();
  cmd.add_option("--horizon", g.horizon, "Span of the hidden schedule")->capture_default_str();
}

void add_gen_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<GenCommandOptions>();
  model::GenerateOptions& g = opt->generate;
  CLI::App* gen = app.add_subcommand("gen", "Write random instances (planted, consistent task trees; cost-model bids)");
  add_generate_options(*gen, g);
  gen->add_option("--count", opt->count, "Number of instances")->check(at_least(1))->capture_default_str();
  gen->add_option("-o,--output", opt->output, "Output file; with --count > 1 a prefix (PREFIX-<seed>.json); default (or -): standard output");
  gen->callback([opt, &exit_code] { exit_code = run_gen(*opt); });
}

}  // namespace coba::apps
