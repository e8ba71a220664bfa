// coba merge: the shards of one study (`coba gap --shard K/N`) or of one
// sweep (`coba sweep --shard K/N`) into what the single run prints and
// writes (docs/distributed.md). The kind comes from the files' "format".
#include <fmt/format.h>

#include <iostream>
#include <map>
#include <memory>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/gap_report.hpp"
#include "coba/io/input.hpp"
#include "coba/io/json.hpp"
#include "coba/study/shard.hpp"
#include "coba/sweep_shard.hpp"

namespace coba::apps {
namespace {

struct MergeCommandOptions {
  std::vector<std::string> shards;
  std::string csv;   ///< gap shards: as coba gap --csv
  std::string plot;  ///< gap shards: as coba gap --plot
  std::string out;   ///< sweep shards: the folder, as coba sweep --out
  bool no_plot = false;  ///< sweep shards: as coba sweep --no-plot
};

int merge_gap(const MergeCommandOptions& opt, const std::vector<std::string>& texts) {
  if (!opt.out.empty() || opt.no_plot) {
    std::cerr << "coba merge: --out and --no-plot are for sweep shards; gap shards take --csv and --plot\n";
    return kExitBadInput;
  }
  std::vector<study::StudyShard> shards;
  for (std::size_t k = 0; k < texts.size(); ++k) {
    study::ShardRead read = study::parse_shard(texts[k], io::source_name(opt.shards[k]));
    if (!read.shard) {
      std::cerr << "coba merge: " << read.error << '\n';
      return kExitBadInput;
    }
    shards.push_back(std::move(*read.shard));
  }
  const study::MergedStudy merged = study::merge_shards(std::move(shards), opt.shards);
  if (!merged.error.empty()) {
    std::cerr << "coba merge: " << merged.error << '\n';
    return kExitBadInput;
  }
  OpenedOutputs outputs = open_outputs(opt.shards, {opt.csv, opt.plot});
  if (!outputs.ok()) {
    std::cerr << "coba merge: " << outputs.error << '\n';
    return kExitBadInput;
  }
  const study::StudyResult& result = merged.result;
  if (!report_gap_study(merged.spec, result, {}, "coba merge", outputs.files[0].get(), outputs.files[1].get())) return kExitBadInput;
  // The shards shrank their misbehaviours (under their --regress-dir): name them, exit as coba gap would.
  for (const study::Misbehaviour& m : result.misbehaviours) {
    std::cerr << fmt::format("coba merge: BUG: {} on {} {}: {} (shrunk by its shard)\n", m.method.name,
                             merged.spec.generate ? "seed" : "instance", m.instance.key,
                             m.what.empty() ? study::to_string(m.outcome) : m.what);
  }
  if (!result.unreadable.empty()) return kExitBadInput;
  return result.misbehaviours.empty() ? kExitOk : kExitNegative;
}

int merge_sweep(const MergeCommandOptions& opt, const std::vector<nlohmann::json>& docs) {
  if (!opt.csv.empty() || !opt.plot.empty()) {
    std::cerr << "coba merge: --csv and --plot are for gap shards; sweep shards take --out (and --no-plot)\n";
    return kExitBadInput;
  }
  if (opt.out.empty()) {
    std::cerr << "coba merge: sweep shards: give --out FOLDER (as coba sweep --out)\n";
    return kExitBadInput;
  }
  std::vector<SweepShard> shards;
  for (std::size_t k = 0; k < docs.size(); ++k) {
    SweepShardRead read = parse_sweep_shard(docs[k], io::source_name(opt.shards[k]));
    if (!read.shard) {
      std::cerr << "coba merge: " << read.error << '\n';
      return kExitBadInput;
    }
    shards.push_back(std::move(*read.shard));
  }
  // One sweep, one split, each shard once, all there.
  const nlohmann::json spec = sweep_spec_to_json(shards[0].spec);
  std::map<int, std::size_t> by_index;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    std::string error;
    if (shards[k].of != shards[0].of) {
      error = fmt::format("{} is shard {} of {}, but {} is shard {} of {}: not shards of one split", opt.shards[k], shards[k].index,
                          shards[k].of, opt.shards[0], shards[0].index, shards[0].of);
    } else if (const nlohmann::json other = sweep_spec_to_json(shards[k].spec); other != spec) {
      const nlohmann::json patch = nlohmann::json::diff(spec, other);
      error = fmt::format("{} and {} are shards of different sweeps (their spec differs at /spec{})", opt.shards[0], opt.shards[k],
                          patch.empty() ? std::string() : patch[0].value("path", std::string()));
    } else if (const auto [at, inserted] = by_index.emplace(shards[k].index, k); !inserted) {
      error = fmt::format("shard {} of {} is given twice: {} and {}", shards[k].index, shards[k].of, opt.shards[at->second], opt.shards[k]);
    }
    if (!error.empty()) {
      std::cerr << "coba merge: " << error << '\n';
      return kExitBadInput;
    }
  }
  for (int i = 1; i <= shards[0].of; ++i) {
    if (!by_index.contains(i)) {
      std::cerr << fmt::format("coba merge: shard {} of {} is missing\n", i, shards[0].of);
      return kExitBadInput;
    }
  }
  const SweepSpec& s = shards[0].spec;
  const std::optional<std::vector<sim::Figure>> figures = make_figures(s, opt.shards[0] + " /spec/config", "coba merge");
  if (!figures) return kExitBadInput;
  const std::vector<sim::PlannedRun> plan = sim::plan_sweep(*figures, s.runs, s.steps, s.seed);
  std::vector<sim::SweepRunResult> results;
  for (const auto& [index, k] : by_index) {
    const SweepShard& shard = shards[k];
    const study::ShardRange expected = study::shard_range(plan.size(), shard.index, shard.of);
    if (shard.range != expected) {
      std::cerr << fmt::format("coba merge: {}: at /shard: shard {} of {} of {} runs is [{}, {}), not [{}, {})\n", opt.shards[k],
                               shard.index, shard.of, plan.size(), expected.first, expected.last, shard.range.first, shard.range.last);
      return kExitBadInput;
    }
    for (std::size_t r = 0; r < shard.results.size(); ++r) {
      // The fingerprint covers the point's config, the approach, the steps and the seed.
      if (shard.fingerprints[r] != plan[shard.range.first + r].fingerprint) {
        std::cerr << fmt::format("coba merge: {}: at /results/{}/fingerprint: expected {} (figure {}, point {}, {}, run {}), got {}\n",
                                 opt.shards[k], r, plan[shard.range.first + r].fingerprint,
                                 (*figures)[plan[shard.range.first + r].figure].name, plan[shard.range.first + r].run.point,
                                 sim::to_string(plan[shard.range.first + r].run.approach), plan[shard.range.first + r].run.run,
                                 shard.fingerprints[r]);
        return kExitBadInput;
      }
      results.push_back(shard.results[r]);
    }
  }
  if (const std::string conflict = output_conflict(opt.shards, {opt.out}); !conflict.empty()) {
    std::cerr << "coba merge: " << conflict << '\n';
    return kExitBadInput;
  }
  std::error_code ec;
  std::filesystem::create_directories(opt.out, ec);
  if (ec) {
    std::cerr << "coba merge: " << opt.out << ": cannot create the output folder: " << ec.message() << '\n';
    return kExitBadInput;
  }
  return write_sweep_figures(opt.out, *figures, plan, results, opt.no_plot, "coba merge");
}

int run_merge(const MergeCommandOptions& opt) {
  std::vector<std::string> texts;
  std::vector<nlohmann::json> docs;
  std::string kind;
  for (const std::string& path : opt.shards) {
    io::InputText in = io::read_input(path, io::Expect::Json);
    if (!in.ok()) {
      std::cerr << "coba merge: " << in.error.describe() << '\n';
      return kExitBadInput;
    }
    nlohmann::json doc;
    io::InputError error;
    if (!io::parse_json(in.text, doc, error)) {
      error.source = io::source_name(path);
      std::cerr << "coba merge: " << error.describe() << '\n';
      return kExitBadInput;
    }
    const std::string format = doc.is_object() && doc.contains("format") && doc["format"].is_string() ? doc["format"].get<std::string>() : "";
    if (format != "coba-gap-shard" && format != "coba-sweep-shard") {
      std::cerr << "coba merge: " << io::source_name(path)
                << ": at /format: expected \"coba-gap-shard\" or \"coba-sweep-shard\" (a file of coba gap or coba sweep --shard-file)\n";
      return kExitBadInput;
    }
    if (!kind.empty() && format != kind) {
      std::cerr << "coba merge: " << io::source_name(path) << " is a " << format << ", " << opt.shards[0] << " a " << kind
                << ": merge the shards of one study at a time\n";
      return kExitBadInput;
    }
    kind = format;
    texts.push_back(std::move(in.text));
    docs.push_back(std::move(doc));
  }
  if (kind == "coba-gap-shard") {
    docs.clear();
    return merge_gap(opt, texts);
  }
  return merge_sweep(opt, docs);
}

}  // namespace

void add_merge_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<MergeCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Merge the shard files of one coba gap or coba sweep (--shard K/N --shard-file FILE) into what the single run "
               "prints and writes (docs/distributed.md); exit codes as the single run's");
  cmd->add_option("shards", opt->shards, "Shard files, 1..N of one study, in any order")->required()->expected(1, -1);
  cmd->add_option("--csv", opt->csv, "Gap shards: write one row per instance and method (as coba gap --csv)");
  cmd->add_option("--plot", opt->plot, "Gap shards: write the gap distribution as SVG (as coba gap --plot)");
  cmd->add_option("-o,--out", opt->out, "Sweep shards: the output folder for the figures' CSV, gnuplot script and PNG (as coba sweep --out)");
  cmd->add_flag("--no-plot", opt->no_plot, "Sweep shards: write the CSV and the gnuplot script, not the PNG");
  cmd->callback([opt, &exit_code] { exit_code = run_merge(*opt); });
}

}  // namespace coba::apps
