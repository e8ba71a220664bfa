// Fuzz target: the allocation reader. Oracles: a shape error leaves no awards;
// a well-formed allocation written out reads back and writes the same text.
#include <sstream>

#include "coba/model/json_io.hpp"
#include "fuzz_common.hpp"

namespace {

std::string written(const coba::model::Allocation& allocation) {
  std::ostringstream out;
  coba::model::write_allocation(out, allocation);
  return out.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace coba;
  if (size > fuzz::kMaxInput) return 0;
  const model::AllocationRead read = model::parse_allocation(fuzz::text_of(data, size), "fuzz");
  if (!read.ok()) {
    if (!read.allocation.awards.empty()) fuzz::fail("a shape error with awards: " + read.error.describe());
    return 0;
  }
  const std::string text = written(read.allocation);
  const model::AllocationRead again = model::parse_allocation(text, "written");
  if (!again.ok()) fuzz::fail("a written allocation does not read: " + again.error.describe() + "\n" + text);
  if (written(again.allocation) != text) fuzz::fail("writing a written allocation changes it:\n" + text);
  return 0;
}
