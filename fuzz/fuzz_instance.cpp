// Fuzz target: an instance document through everything `coba check` does —
// the reader, validate(), the cost model (load_instance_text), the index view
// and, for small trees, the static check of the task tree, whose refutations
// the independent proof checker must accept.
//
// Oracles: a shape error comes with no meaning problem; the cost model's bids
// and reserves are valid; a valid instance written out reads back valid and
// writes the same text again; every proof check_tree() writes is valid.
#include <sstream>

#include "coba/model/indexed.hpp"
#include "coba/model/load.hpp"
#include "coba/model/tree_network.hpp"
#include "coba/proofs/qcn_checker.hpp"
#include "fuzz_common.hpp"

namespace {

using namespace coba;

std::string written(const model::Instance& instance) {
  std::ostringstream out;
  model::write_instance(out, instance);
  return out.str();
}

/// Variables of the compiled tree network, bounded above: every node, its
/// window's two times, every milestone and every absolute time.
std::size_t compiled_size(const model::Instance& instance) {
  std::size_t n = 0;
  for (const model::TaskNode& node : instance.tree.nodes) {
    n += 3 + node.milestones.size() + node.point_constraints.size();
  }
  return n;
}

void check_the_tree(const model::Instance& instance) {
  if (compiled_size(instance) > 4 * static_cast<std::size_t>(fuzz::kMaxSolvedVariables)) return;
  const model::IndexedInstance ix = model::index_instance(instance);
  model::TreeCheckOptions options;
  options.choice_limit = 32;
  options.explained_refutations = 2;
  options.solve.node_limit = 2000;
  std::ostringstream proof;
  const model::TreeCheck check = model::check_tree(ix, options, &proof);
  if (check.status == temporal::SolveStatus::Unknown && check.reason.empty()) fuzz::fail("check_tree: unknown without a reason");
  if (check.status == temporal::SolveStatus::Inconsistent && check.refutations.empty()) {
    fuzz::fail("check_tree: inconsistent without a refutation");
  }
  if (check.refutations.empty()) return;
  std::istringstream in(proof.str());
  const proofs::CheckReport report = proofs::check_proof_stream(in, "check_tree proof");
  if (!report.readable) fuzz::fail("check_tree wrote an unreadable proof: " + report.error + "\n" + proof.str());
  if (report.proofs.size() != check.refutations.size()) {
    fuzz::fail("check_tree: " + std::to_string(check.refutations.size()) + " refutations but " +
               std::to_string(report.proofs.size()) + " proofs");
  }
  for (const proofs::ProofVerdict& v : report.proofs) {
    if (!v.valid || v.claim != "unsat") fuzz::fail("check_tree wrote an invalid refutation: " + v.error + "\n" + proof.str());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > fuzz::kMaxInput) return 0;
  const model::LoadResult loaded = model::load_instance_text(fuzz::text_of(data, size), "fuzz");
  if (!loaded.error.message.empty()) {
    if (!loaded.problems.empty()) fuzz::fail("a shape error and meaning problems: " + loaded.problems.front().describe());
    return 0;
  }
  for (const model::Problem& p : loaded.problems) {
    if (p.message.rfind("(made by the cost model)", 0) == 0) fuzz::fail("the cost model made an invalid instance: " + p.describe());
  }
  if (!loaded.problems.empty()) return 0;

  const std::string text = written(loaded.instance);
  const model::LoadResult again = model::load_instance_text(text, "written");
  if (!again.error.message.empty()) fuzz::fail("a written instance does not read: " + again.error.describe() + "\n" + text);
  if (!again.problems.empty()) fuzz::fail("a written instance is not valid: " + again.problems.front().describe() + "\n" + text);
  if (written(again.instance) != text) fuzz::fail("writing a written instance changes it:\n" + text);

  check_the_tree(loaded.instance);
  return 0;
}
