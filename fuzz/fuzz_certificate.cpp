// Fuzz target: the independent checker of clearing certificates
// (proofs/clearing_checker.hpp), the format `coba solve --proof` writes and
// anyone's solver may write for `coba proof check`. The first byte picks one
// of the bundled instances (data/examples/*/instance.json); the rest is the
// certificate. Oracles: the report's invariants — unreadable ⇒ an error and
// not valid; readable and invalid ⇒ a failure naming a line; valid ⇒ no
// failure, a known claim, and a finite cost exactly when the claim is optimal.
#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "coba/model/load.hpp"
#include "coba/proofs/clearing_checker.hpp"
#include "fuzz_common.hpp"

namespace {

using namespace coba;

constexpr std::array<const char*, 4> kInstances = {"fig3", "disaster", "decomposition", "impossible"};

/// The bundled instances, loaded once (nullptr for one that does not load).
const model::Instance* instance(std::size_t k) {
  static const auto loaded = [] {
    std::array<std::unique_ptr<model::LoadResult>, kInstances.size()> out;
    for (std::size_t i = 0; i < kInstances.size(); ++i) {
      out[i] = std::make_unique<model::LoadResult>(
          model::load_instance(std::string(COBA_EXAMPLES_DIR) + "/" + kInstances[i] + "/instance.json"));
    }
    return out;
  }();
  return loaded[k]->ok() ? &loaded[k]->instance : nullptr;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || size > fuzz::kMaxInput) return 0;
  const model::Instance* inst = instance(data[0] % kInstances.size());
  if (inst == nullptr) fuzz::fail("a bundled instance does not load");
  std::istringstream certificate(std::string(fuzz::text_of(data + 1, size - 1)));
  const proofs::ClearingCheckReport r = proofs::check_clearing_certificate(certificate, "fuzz", *inst);
  if (!r.readable) {
    if (r.error.empty() || r.valid) fuzz::fail("unreadable without an error, or valid");
    return 0;
  }
  if (!r.valid) {
    if (r.failure.empty() || r.failure_line == 0) fuzz::fail("invalid without a failure line: " + r.failure);
    return 0;
  }
  if (!r.failure.empty()) fuzz::fail("valid with a failure: " + r.failure);
  if (r.claim != "optimal" && r.claim != "unallocatable") fuzz::fail("valid with the claim \"" + r.claim + "\"");
  if ((r.claim == "optimal") != std::isfinite(r.cost)) fuzz::fail("a claim and a cost that disagree");
  if (r.branches + r.bound_closures + r.conflict_closures + r.completes != r.nodes) fuzz::fail("node counts do not add up");
  return 0;
}
