#include "coba/model/load.hpp"

#include "coba/model/cost_model.hpp"

namespace coba::model {
namespace {

LoadResult complete(InstanceRead read) {
  LoadResult result;
  result.bids_from_model = read.bids_from_model;
  result.reserves_from_model = read.reserves_from_model;
  if (!read.ok()) {
    result.error = std::move(read.error);
    return result;
  }
  result.instance = std::move(read.instance);
  result.problems = std::move(read.problems);
  for (Problem& p : validate(result.instance)) result.problems.push_back(std::move(p));
  if (!result.problems.empty()) return result;
  if (read.bids_from_model) result.instance.bids = model_bids(result.instance, read.cost_model);
  if (read.reserves_from_model) result.instance.auction.reserves = model_reserves(result.instance);
  if (read.bids_from_model || read.reserves_from_model) {
    // The cost model's output obeys the same invariants. A failure here is a
    // bug, or numbers the file allows but the model cannot price: costs that
    // overflow (positions far apart) or sum past the largest double.
    for (Problem& p : validate(result.instance)) {
      p.message = "(made by the cost model) " + p.message;
      result.problems.push_back(std::move(p));
    }
  }
  return result;
}

}  // namespace

LoadResult load_instance(const std::string& path) { return complete(read_instance_file(path)); }

LoadResult load_instance_text(std::string_view text, std::string_view source) {
  return complete(parse_instance(text, source));
}

}  // namespace coba::model
