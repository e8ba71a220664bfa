#include "nogood_store.hpp"

#include <utility>

namespace coba::temporal::detail {

NogoodStore::NogoodStore(int variables)
    : n_(static_cast<std::size_t>(variables)), watches_(n_ * n_) {}

bool NogoodStore::add(std::vector<NogoodCondition> conditions, NogoodConsequence consequence, const Network& net) {
  // Watch the deepest condition that does not hold yet: the search makes
  // these decisions in order, so it is the likeliest to come to hold last.
  std::size_t watched = conditions.size() - 1;
  bool all_hold = true;
  for (std::size_t c = conditions.size(); c-- > 0;) {
    if (!holds(conditions[c], net)) {
      watched = c;
      all_hold = false;
      break;
    }
  }
  condition_count_ += conditions.size();
  const auto index = static_cast<std::uint32_t>(nogoods_.size());
  watches_[key(conditions[watched].i, conditions[watched].j)].push_back(index);
  nogoods_.push_back({std::move(conditions), consequence, static_cast<std::uint32_t>(watched)});
  return all_hold;
}

void NogoodStore::on_change(int a, int b, const Network& net, std::vector<NogoodConsequence>& fired) {
  std::vector<std::uint32_t>& list = watches_[key(a, b)];
  for (std::size_t w = 0; w < list.size();) {
    Nogood& nogood = nogoods_[list[w]];
    if (!holds(nogood.conditions[nogood.watched], net)) {
      ++w;
      continue;
    }
    // The watched condition holds: watch another that does not, or fire.
    std::size_t next = nogood.conditions.size();
    for (std::size_t c = 0; c < nogood.conditions.size(); ++c) {
      if (!holds(nogood.conditions[c], net)) {
        next = c;
        break;
      }
    }
    if (next == nogood.conditions.size()) {
      fired.push_back(nogood.consequence);
      ++w;
      continue;
    }
    nogood.watched = static_cast<std::uint32_t>(next);
    const std::size_t other = key(nogood.conditions[next].i, nogood.conditions[next].j);
    // `other` may be (a, b) itself (an edge split twice on the path): the
    // entry then comes back to slot w and is checked again, now unsatisfied.
    watches_[other].push_back(list[w]);
    list[w] = list.back();
    list.pop_back();
  }
}

}  // namespace coba::temporal::detail
