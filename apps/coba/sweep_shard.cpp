#include "coba/sweep_shard.hpp"

#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <utility>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/input_error.hpp"

namespace coba::apps {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kFormat = "coba-sweep-shard";
constexpr int kVersion = 1;

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

/// gnuplot on `script`; its messages (warnings included) are shown only when it fails.
bool run_gnuplot(const fs::path& script) {
  const fs::path log = script.string() + ".log";
  const std::string command = "gnuplot " + sim::gnuplot_quote(script.string()) + " >" + sim::gnuplot_quote(log.string()) + " 2>&1";
  const bool drawn = std::system(command.c_str()) == 0;
  if (!drawn) {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) std::cerr << "gnuplot: " << line << '\n';
  }
  std::error_code ec;
  fs::remove(log, ec);
  return drawn;
}

struct Bad {
  std::string pointer, message;
};

const json& member(const json& j, const std::string& ptr, const char* key) {
  if (!j.is_object()) throw Bad{ptr, "expected an object, got " + std::string(j.type_name())};
  if (!j.contains(key)) throw Bad{ptr + "/" + key, "missing"};
  return j[key];
}

void only(const json& j, const std::string& ptr, std::size_t keys) {
  if (j.size() != keys) throw Bad{ptr, fmt::format("expected {} members, got {}", keys, j.size())};
}

std::int64_t integer(const json& j, const std::string& ptr, std::int64_t min, std::int64_t max) {
  if (!j.is_number_integer() || j.get<std::int64_t>() < min || j.get<std::int64_t>() > max) {
    throw Bad{ptr, fmt::format("expected an integer in [{}, {}], got {}", min, max, j.dump())};
  }
  return j.get<std::int64_t>();
}

SweepShard read(const json& doc, const std::string& source) {
  if (member(doc, "", "format") != kFormat) throw Bad{"/format", fmt::format("expected \"{}\", got {}", kFormat, doc["format"].dump())};
  if (member(doc, "", "version") != kVersion) throw Bad{"/version", fmt::format("expected {}, got {}", kVersion, doc["version"].dump())};
  only(doc, "", 5);
  SweepShard s;
  const json& place = member(doc, "", "shard");
  only(place, "/shard", 4);
  s.of = static_cast<int>(integer(member(place, "/shard", "of"), "/shard/of", 1, 1000000));
  s.index = static_cast<int>(integer(member(place, "/shard", "index"), "/shard/index", 1, s.of));
  s.range.first = static_cast<std::size_t>(integer(member(place, "/shard", "first"), "/shard/first", 0, INT64_MAX));
  s.range.last = static_cast<std::size_t>(integer(member(place, "/shard", "last"), "/shard/last", 0, INT64_MAX));

  const json& spec = member(doc, "", "spec");
  only(spec, "/spec", 5);
  const json& figures = member(spec, "/spec", "figures");
  if (!figures.is_array() || figures.empty()) throw Bad{"/spec/figures", "expected a non-empty array of figure numbers"};
  for (std::size_t k = 0; k < figures.size(); ++k) {
    const std::string ptr = fmt::format("/spec/figures/{}", k);
    // The paper's figures are numbers (as shards have always named them), the ablation a string.
    if (figures[k].is_string() && figures[k] == sim::kAblationFigure) {
      s.spec.figures.emplace_back(sim::kAblationFigure);
    } else if (figures[k].is_string()) {
      throw Bad{ptr, fmt::format("expected a figure number or \"{}\", got {}", sim::kAblationFigure, figures[k].dump())};
    } else {
      s.spec.figures.push_back(std::to_string(integer(figures[k], ptr, 5, 9)));
    }
  }
  s.spec.runs = static_cast<int>(integer(member(spec, "/spec", "runs"), "/spec/runs", 1, sim::kMaxSweepRuns));
  s.spec.steps = integer(member(spec, "/spec", "steps"), "/spec/steps", 1, sim::kMaxSteps);
  const json& seed = member(spec, "/spec", "seed");
  if (!seed.is_number_unsigned()) throw Bad{"/spec/seed", "expected an integer >= 0, got " + seed.dump()};
  s.spec.seed = seed.get<std::uint64_t>();
  const sim::ConfigRead config = sim::parse_config(member(spec, "/spec", "config").dump(), source + " /spec/config");
  if (!config.ok()) throw Bad{"/spec/config", config.describe()};
  s.spec.base = config.config;
  if (s.spec.base.steps != s.spec.steps) throw Bad{"/spec/config/run/steps", "expected the sweep's steps"};

  const json& results = member(doc, "", "results");
  if (!results.is_array()) throw Bad{"/results", "expected an array"};
  if (s.range.last < s.range.first || results.size() != s.range.last - s.range.first) {
    throw Bad{"/results", fmt::format("expected {} results (runs [{}, {})), got {}", s.range.last - s.range.first, s.range.first,
                                      s.range.last, results.size())};
  }
  for (std::size_t k = 0; k < results.size(); ++k) {
    const std::string ptr = fmt::format("/results/{}", k);
    const json& r = results[k];
    only(r, ptr, sim::kSweepRunCounts.size() + 2);
    sim::SweepRunResult out;
    for (const auto& [name, field] : sim::kSweepRunCounts) out.*field = integer(member(r, ptr, name), ptr + "/" + name, 0, INT64_MAX);
    const json& mean = member(r, ptr, sim::kSweepRunMean);
    if (!mean.is_number()) throw Bad{ptr + "/" + sim::kSweepRunMean, "expected a number, got " + mean.dump()};
    out.mean_subnetworks = mean.get<double>();
    const json& fingerprint = member(r, ptr, "fingerprint");
    if (!fingerprint.is_string()) throw Bad{ptr + "/fingerprint", "expected a string, got " + fingerprint.dump()};
    s.results.push_back(out);
    s.fingerprints.push_back(fingerprint.get<std::string>());
  }
  return s;
}

}  // namespace

std::optional<std::vector<sim::Figure>> make_figures(const SweepSpec& spec, const std::string& config_name, const char* command) {
  std::vector<sim::Figure> figures;
  for (const std::string& n : spec.figures) {
    std::optional<sim::Figure> f = sim::make_figure(n, spec.base);
    if (!f) {
      std::cerr << command << ": --figure: expected 5, 6, 7, 8, 9 or " << sim::kAblationFigure << ", not " << n << '\n';
      return std::nullopt;
    }
    for (const sim::SweepPoint& p : f->points) {
      if (const auto problems = sim::validate(p.config); !problems.empty()) {
        std::cerr << command << ": " << config_name << ": figure " << n << ", point " << p.label << ": at " << problems[0].describe() << '\n';
        return std::nullopt;
      }
    }
    figures.push_back(std::move(*f));
  }
  return figures;
}

json run_result_to_json(const sim::SweepRunResult& r) {
  json j = json::object();
  for (const auto& [name, field] : sim::kSweepRunCounts) j[name] = r.*field;
  j[sim::kSweepRunMean] = r.mean_subnetworks;
  return j;
}

json sweep_spec_to_json(const SweepSpec& spec) {
  json figures = json::array();
  for (const std::string& n : spec.figures) {
    if (n == sim::kAblationFigure) {
      figures.push_back(n);
    } else {
      figures.push_back(std::stoi(n));  // make_figures() took it: one of the paper's numbers
    }
  }
  return {{"figures", figures},
          {"runs", spec.runs},
          {"steps", spec.steps},
          {"seed", spec.seed},
          {"config", json::parse(sim::write_config(spec.base))}};
}

json sweep_shard_to_json(const SweepShard& shard) {
  json results = json::array();
  for (std::size_t k = 0; k < shard.results.size(); ++k) {
    json r = run_result_to_json(shard.results[k]);
    r["fingerprint"] = shard.fingerprints[k];
    results.push_back(std::move(r));
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"shard", {{"index", shard.index}, {"of", shard.of}, {"first", shard.range.first}, {"last", shard.range.last}}},
          {"spec", sweep_spec_to_json(shard.spec)},
          {"results", results}};
}

SweepShardRead parse_sweep_shard(const json& doc, const std::string& source) {
  SweepShardRead out;
  try {
    out.shard = read(doc, source);
  } catch (const Bad& bad) {
    out.error = io::InputError{source, 0, bad.pointer.empty() ? "/" : bad.pointer, bad.message}.describe();
  } catch (const json::exception& e) {
    out.error = fmt::format("{}: {}", source, e.what());
  }
  return out;
}

int write_sweep_figures(const fs::path& out, const std::vector<sim::Figure>& figures, const std::vector<sim::PlannedRun>& plan,
                        const std::vector<sim::SweepRunResult>& results, bool no_plot, const char* command) {
  const bool plot = !no_plot && have_gnuplot();
  if (!no_plot && !plot) std::cerr << command << ": gnuplot not found (scripts/setup.sh installs gnuplot-nox): CSV and .gp script only\n";
  int code = kExitOk;
  std::error_code ec;
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const sim::Figure& f = figures[i];
    const std::string stem = sim::figure_stem(f);
    const fs::path csv = out / (stem + ".csv");
    const fs::path png = out / (stem + ".png");
    const fs::path script = out / (stem + ".gp");
    const fs::path partial = out / (stem + ".png.part");
    const fs::path table = out / (stem + ".md");
    const sim::FigureFiles files = sim::figure_files(f, i, plan, results, csv.string(), partial.string());
    std::string error;
    if (!write_file_atomically(csv.string(), files.csv, error) || !write_file_atomically(script.string(), files.script, error) ||
        (!files.markdown.empty() && !write_file_atomically(table.string(), files.markdown, error))) {
      std::cerr << command << ": " << error << '\n';
      return kExitBadInput;
    }
    std::cout << "csv: " << csv.string() << '\n';
    if (!files.markdown.empty()) std::cout << "table: " << table.string() << '\n';
    if (!plot) continue;
    // gnuplot draws into a partial file, renamed over the PNG once complete.
    const bool drawn = run_gnuplot(script);
    if (drawn) fs::rename(partial, png, ec);
    if (!drawn || ec) {
      std::cerr << command << ": gnuplot failed on " << script.string() << (ec ? ": " + ec.message() : "") << '\n';
      code = kExitNegative;
      continue;
    }
    std::cout << "png: " << png.string() << '\n';
  }
  return code;
}

}  // namespace coba::apps
