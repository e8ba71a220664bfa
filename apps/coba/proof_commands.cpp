// coba proof check: QCN proofs (`qcn-proof 1`) and clearing certificates
// (`coba-clearing-certificate 1`), told apart by their first meaningful line.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "coba/commands.hpp"
#include "coba/io/input.hpp"
#include "coba/model/load.hpp"
#include "coba/proofs/clearing_checker.hpp"
#include "coba/proofs/qcn_checker.hpp"

namespace coba::apps {
namespace {

struct ProofCheckOptions {
  std::vector<std::string> files;
  std::string instance;  ///< required for clearing certificates
  double epsilon = 1e-6;
};

/// 0 valid, 1 invalid, 2 unreadable: the code of one QCN proof file.
int check_qcn(const std::string& file, const std::string& text) {
  std::istringstream in(text);
  const proofs::CheckReport report = proofs::check_proof_stream(in, io::source_name(file));
  if (!report.readable) {
    std::cerr << "coba: " << report.error << '\n';
    return kExitBadInput;
  }
  int code = kExitOk;
  for (const proofs::ProofVerdict& v : report.proofs) {
    if (v.valid) {
      fmt::print("{}: #{}: {} proof valid ({} revisions, {} splits, {} branches{})\n", file, v.name, v.claim,
                 v.revisions, v.splits, v.branches,
                 v.nogoods == 0 ? std::string() : fmt::format(", {} nogoods", v.nogoods));
    } else {
      fmt::print("{}: #{}: {} proof INVALID: {}\n", file, v.name, v.claim, v.error);
      code = kExitNegative;
    }
  }
  return code;
}

/// The instance of --instance, loaded once; nullopt (after a message) when it cannot be used.
class InstanceSource {
 public:
  explicit InstanceSource(const std::string& path) : path_(path) {}

  /// The loaded, valid instance, or nullptr after printing why not.
  const model::Instance* get(const std::string& certificate) {
    if (path_.empty()) {
      std::cerr << "coba: " << certificate
                << " is a clearing certificate (coba-clearing-certificate 1): checking it needs the instance it was "
                   "written for: --instance INSTANCE\n";
      return nullptr;
    }
    if (!loaded_) {
      loaded_ = model::load_instance(path_);
      if (!loaded_->error.message.empty()) {
        std::cerr << "coba: " << loaded_->error.message << '\n';
      } else {
        for (const model::Problem& p : loaded_->problems) std::cerr << "coba: " << path_ << ": " << p.describe() << '\n';
      }
    }
    return loaded_->ok() ? &loaded_->instance : nullptr;
  }

 private:
  std::string path_;
  std::optional<model::LoadResult> loaded_;
};

int check_clearing(const std::string& file, const std::string& text, InstanceSource& instance, double epsilon) {
  const model::Instance* inst = instance.get(file);
  if (inst == nullptr) return kExitBadInput;
  std::istringstream in(text);
  const proofs::ClearingCheckReport r = proofs::check_clearing_certificate(in, io::source_name(file), *inst, epsilon);
  if (!r.readable) {
    std::cerr << "coba: " << r.error << '\n';
    return kExitBadInput;
  }
  if (!r.valid) {
    fmt::print("{}: certificate INVALID: {}\n", file, r.failure);
    return kExitNegative;
  }
  const std::string claim = r.claim == "optimal" ? fmt::format("optimal {}", r.cost) : r.claim;
  fmt::print("{}: {} certificate valid ({} nodes, {} branchings, {} bound closures, {} conflict closures, {} complete "
             "coverings, {} infeasible)\n",
             file, claim, r.nodes, r.branches, r.bound_closures, r.conflict_closures, r.completes, r.infeasible_completes);
  return kExitOk;
}

int run_check(const ProofCheckOptions& opt) {
  if (!(opt.epsilon >= 0.0) || !std::isfinite(opt.epsilon)) {
    std::cerr << "coba: --epsilon must be a finite number >= 0\n";
    return kExitBadInput;
  }
  InstanceSource instance(opt.instance);
  int code = kExitOk;
  for (const std::string& file : opt.files) {
    // Read once (a pipe or `-` cannot be read twice): the first meaningful
    // line tells the format, then its checker reads the text.
    const io::InputText input = io::read_input(file, io::Expect::Text);
    if (!input.ok()) {
      std::cerr << "coba: " << input.error.describe() << '\n';
      code = std::max(code, kExitBadInput);
      continue;
    }
    std::istringstream peek(input.text);
    const std::string head = proofs::first_meaningful_line(peek);
    int c = kExitOk;
    if (head == "coba-clearing-certificate 1") {
      c = check_clearing(file, input.text, instance, opt.epsilon);
    } else if (head == "qcn-proof 1" || head.rfind("qcn-proof", 0) == 0 || head.empty()) {
      c = check_qcn(file, input.text);  // its own messages for empty files and other versions
    } else {
      std::cerr << "coba: " << file << ": expected `qcn-proof 1` or `coba-clearing-certificate 1`, found \"" << head
                << "\"\n";
      c = kExitBadInput;
    }
    code = std::max(code, c);
  }
  return code;
}

}  // namespace

void add_proof_commands(CLI::App& app, int& exit_code) {
  CLI::App* proof = app.add_subcommand("proof", "Check certificates without the solvers that wrote them");
  proof->require_subcommand(1);
  auto opt = std::make_shared<ProofCheckOptions>();
  CLI::App* check = proof->add_subcommand(
      "check",
      "Check QCN proofs (qcn-proof 1) and clearing certificates (coba-clearing-certificate 1, with --instance); "
      "exit 0 all valid, 1 some invalid, 2 unreadable");
  check->add_option("proofs", opt->files, "Proof or certificate files")->required();
  check->add_option("--instance", opt->instance, "The instance a clearing certificate was written for");
  check->add_option("--epsilon", opt->epsilon, "Tolerance of the incumbent's check and of the schedule check")
      ->capture_default_str();
  check->callback([opt, &exit_code] { exit_code = run_check(*opt); });
}

}  // namespace coba::apps
