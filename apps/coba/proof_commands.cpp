// coba proof check
#include <fmt/format.h>
#include <iostream>
#include <memory>

#include "coba/commands.hpp"
#include "coba/proofs/qcn_checker.hpp"

namespace coba::apps {
namespace {

struct ProofCheckOptions {
  std::vector<std::string> files;
};

int run_check(const ProofCheckOptions& opt) {
  int code = kExitOk;
  for (const std::string& file : opt.files) {
    const proofs::CheckReport report = proofs::check_proof_file(file);
    if (!report.readable) {
      std::cerr << "coba: " << report.error << '\n';
      return kExitBadInput;
    }
    for (const proofs::ProofVerdict& v : report.proofs) {
      if (v.valid) {
        fmt::print("{}: #{}: {} proof valid ({} revisions, {} splits, {} branches)\n", file, v.name, v.claim,
                   v.revisions, v.splits, v.branches);
      } else {
        fmt::print("{}: #{}: {} proof INVALID: {}\n", file, v.name, v.claim, v.error);
        code = kExitNegative;
      }
    }
  }
  return code;
}

}  // namespace

void add_proof_commands(CLI::App& app, int& exit_code) {
  CLI::App* proof = app.add_subcommand("proof", "Check certificates without the solvers that wrote them");
  proof->require_subcommand(1);
  auto opt = std::make_shared<ProofCheckOptions>();
  CLI::App* check = proof->add_subcommand(
      "check", "Check proof files; exit 0 all valid, 1 some invalid, 2 unreadable");
  check->add_option("proofs", opt->files, "Proof files")->required();
  check->callback([opt, &exit_code] { exit_code = run_check(*opt); });
}

}  // namespace coba::apps
