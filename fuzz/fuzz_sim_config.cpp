// Fuzz target: a simulation config (`coba sim --config`, `sweep`, `tune`;
// docs/sim.md) through sim::parse_config — the reader, then validate().
//
// Oracles: a shape error comes with no meaning problem and leaves the
// defaults; an accepted config validates (validate() is empty, so it is within
// every documented limit) and write_config() of it reads back accepted and
// writes the same text again.
#include "coba/sim/config.hpp"
#include "fuzz_common.hpp"

using namespace coba;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > fuzz::kMaxInput) return 0;
  const sim::ConfigRead read = sim::parse_config(fuzz::text_of(data, size), "fuzz");
  if (!read.error.message.empty()) {
    if (!read.problems.empty()) fuzz::fail("a shape error and meaning problems: " + read.problems.front().describe());
    if (sim::write_config(read.config) != sim::write_config(sim::SimConfig{})) fuzz::fail("a shape error left a config other than the defaults");
    if (read.describe().empty()) fuzz::fail("a shape error describes as nothing");
    return 0;
  }
  if (!read.ok()) {
    if (read.describe().empty()) fuzz::fail("problems that describe as nothing");
    return 0;
  }
  if (const auto problems = sim::validate(read.config); !problems.empty()) {
    fuzz::fail("an accepted config does not validate: " + problems.front().describe());
  }
  const std::string text = sim::write_config(read.config);
  const sim::ConfigRead again = sim::parse_config(text, "written");
  if (!again.ok()) fuzz::fail("a written config does not read back: " + again.describe() + "\n" + text);
  if (sim::write_config(again.config) != text) fuzz::fail("writing a written config changes it:\n" + text);
  if (again.config.seed != read.config.seed || again.config.steps != read.config.steps) fuzz::fail("the seed or steps changed:\n" + text);
  return 0;
}
