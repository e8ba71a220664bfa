// coba check INSTANCE: validate() and the static check of the task tree.
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/input.hpp"
#include "coba/io/number.hpp"
#include "coba/options.hpp"
#include "coba/model/indexed.hpp"
#include "coba/model/load.hpp"
#include "coba/model/tree_network.hpp"

namespace coba::apps {
namespace {

struct CheckOptions {
  std::string instance;
  std::string proof;
  std::string expand;
  bool json = false;
  bool stats = false;
  std::uint64_t choice_limit = 100000;
};

nlohmann::json choice_json(const std::vector<std::pair<std::string, std::string>>& choice) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [o, c] : choice) out[o] = c;
  return out;
}

int run_check(const CheckOptions& opt) {
  OpenedOutputs outputs = open_outputs({opt.instance}, {opt.expand, opt.proof});
  if (!outputs.ok()) {
    std::cerr << "coba: " << outputs.error << '\n';
    return kExitBadInput;
  }
  AtomicFile* const proof = outputs.files[1].get();
  const model::LoadResult loaded = model::load_instance(opt.instance);
  if (!loaded.error.message.empty()) {
    std::cerr << "coba: " << loaded.error.describe() << '\n';
    return kExitBadInput;
  }
  nlohmann::json report;
  report["instance"] = io::source_name(opt.instance);
  if (!loaded.problems.empty()) {
    report["valid"] = false;
    report["problems"] = nlohmann::json::array();
    for (const model::Problem& p : loaded.problems) report["problems"].push_back({{"path", p.path}, {"message", p.message}});
    if (opt.json) {
      std::cout << report.dump(2) << '\n';
    } else {
      fmt::print("{}: not a meaningful instance ({} problem{}):\n", io::source_name(opt.instance), loaded.problems.size(),
                 loaded.problems.size() == 1 ? "" : "s");
      for (const model::Problem& p : loaded.problems) fmt::print("  {}\n", p.describe());
    }
    return kExitNegative;
  }
  const model::Instance& inst = loaded.instance;
  if (outputs.files[0] != nullptr &&
      !finish_output(*outputs.files[0], [&](std::ostream& o) { model::write_instance(o, inst); })) {
    return kExitBadInput;
  }
  const model::IndexedInstance ix = model::index_instance(inst);
  std::size_t or_nodes = 0, indirect = 0, dropped = 0;
  for (const model::IndexedNode& n : ix.nodes) or_nodes += n.kind == model::NodeKind::Or ? 1 : 0;
  for (const model::IndexedBid& b : ix.bids) {
    indirect += b.executor >= 0 ? 1 : 0;
    dropped += b.usable() ? 0 : 1;
  }

  model::TreeCheckOptions tco;
  tco.choice_limit = opt.choice_limit;
  const model::TreeCheck tree = model::check_tree(ix, tco, proof != nullptr ? &proof->stream() : nullptr);
  if (proof != nullptr && tree.status == temporal::SolveStatus::Inconsistent) {
    std::string error;
    if (!proof->commit(error)) {
      std::cerr << "coba: " << error << '\n';
      return kExitBadInput;
    }
  }

  report["valid"] = true;
  report["robots"] = inst.robots.size();
  report["nodes"] = inst.tree.nodes.size();
  report["bids"] = inst.bids.size();
  report["bids_from_cost_model"] = loaded.bids_from_model;
  report["tree"] = temporal::to_string(tree.status);
  if (tree.status == temporal::SolveStatus::Consistent) report["or_choice"] = choice_json(tree.choice);
  if (tree.status == temporal::SolveStatus::Unknown) report["reason"] = tree.reason;
  report["refutations"] = nlohmann::json::array();
  for (const model::Refutation& r : tree.refutations) {
    report["refutations"].push_back({{"choice", choice_json(r.choices)}, {"core", r.core}, {"explanation", r.explanation}});
  }
  report["stats"] = {{"choices", tree.stats.choices}, {"refuted", tree.stats.refuted}, {"solves", tree.stats.solves},
                     {"seconds", tree.stats.seconds}};
  if (opt.json) {
    std::cout << report.dump(2) << '\n';
  } else {
    const auto count = [](std::size_t n, const char* noun) {
      return io::count_of(static_cast<long long>(n), noun, std::string(noun) + "s");
    };
    fmt::print("{}: valid instance: {}, {}, {}, {} ({} OR), {} ({} indirect, {} dropped before clearing){}, {}\n",
               io::source_name(opt.instance), count(inst.robots.size(), "robot"), count(inst.types.size(), "type"),
               count(inst.subnetworks.size(), "sub-network"), count(inst.tree.nodes.size(), "node"), or_nodes,
               count(inst.bids.size(), "bid"), indirect, dropped, loaded.bids_from_model ? " from the cost model" : "",
               count(inst.auction.reserves.size(), "reserve"));
    switch (tree.status) {
      case temporal::SolveStatus::Consistent: {
        std::string choice;
        for (const auto& [o, c] : tree.choice) choice += (choice.empty() ? "" : ", ") + o + " -> " + c;
        fmt::print("task tree: temporally consistent{}\n", choice.empty() ? "" : " (choosing " + choice + ")");
        break;
      }
      case temporal::SolveStatus::Inconsistent:
        fmt::print("task tree: temporally INCONSISTENT for every choice of OR branches ({} refuted)\n", tree.stats.refuted);
        for (const model::Refutation& r : tree.refutations) {
          if (!r.explanation.empty()) fmt::print("  {}\n", r.explanation);
        }
        if (tree.stats.refuted > tree.refutations.size()) {
          fmt::print("  ... and {} more\n", tree.stats.refuted - tree.refutations.size());
        }
        if (proof != nullptr) fmt::print("proof written to {} (check it with: coba proof check {})\n", opt.proof, opt.proof);
        break;
      case temporal::SolveStatus::Unknown:
        fmt::print("task tree: unknown ({})\n", tree.reason);
        break;
    }
    if (opt.stats) {
      fmt::print("choices: {}\nrefuted: {}\nsolves: {}\nseconds: {}\n", tree.stats.choices, tree.stats.refuted,
                 tree.stats.solves, io::human_number(tree.stats.seconds));
    }
  }
  switch (tree.status) {
    case temporal::SolveStatus::Consistent: return kExitOk;
    case temporal::SolveStatus::Inconsistent: return kExitNegative;
    case temporal::SolveStatus::Unknown: return kExitUnknown;
  }
  return kExitNegative;
}

}  // namespace

void add_check_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<CheckOptions>();
  CLI::App* check = app.add_subcommand(
      "check", "Validate an instance and check its task tree's temporal constraints; exit 0 consistent, 1 problems "
               "or inconsistent, 2 unreadable, 3 undecided within the limit");
  check->add_option("instance", opt->instance, "Instance file (JSON, docs/instance-format.md)")->required();
  check->add_option("--proof", opt->proof, "Write the refutation of an inconsistent tree (qcn-proof 1)");
  check->add_option("--expand", opt->expand,
                    "Write the instance with every default made explicit (the cost model's bids and reserves)");
  check->add_flag("--json", opt->json, "Print the report as JSON");
  check->add_flag("--stats", opt->stats, "Print search statistics");
  check->add_option("--choice-limit", opt->choice_limit, "Partial OR choices explored before giving up")
      ->check(at_least(1));
  check->callback([opt, &exit_code] { exit_code = run_check(*opt); });
}

}  // namespace coba::apps
