#include "coba/study/shrink.hpp"

#include <chrono>
#include <set>

#include "coba/model/indexed.hpp"
#include "coba/model/validate.hpp"
#include "parallel.hpp"

namespace coba::study {

namespace {

/// The instance without the subtree of node `v` (not the root).
model::Instance without_subtree(const model::Instance& in, const std::string& v) {
  model::Instance out = in;
  std::set<std::string> gone{v};
  for (bool grew = true; grew;) {
    grew = false;
    for (const model::TaskNode& n : in.tree.nodes) {
      if (!gone.count(n.id)) continue;
      for (const std::string& c : n.children) grew |= gone.insert(c).second;
    }
  }
  std::erase_if(out.tree.nodes, [&](const model::TaskNode& n) { return gone.count(n.id) > 0; });
  for (model::TaskNode& n : out.tree.nodes) {
    std::erase(n.children, v);
    std::erase_if(n.interval_constraints, [&](const model::IntervalConstraint& c) { return c.first == v || c.second == v; });
    std::erase_if(n.point_constraints, [&](const model::PointConstraint& c) { return c.node == v; });
  }
  std::erase_if(out.bids, [&](const model::Bid& b) { return gone.count(b.node) > 0; });
  std::erase_if(out.auction.reserves, [&](const model::Reserve& r) { return gone.count(r.node) > 0; });
  return out;
}

/// The instance without robot k (not the auctioneer).
model::Instance without_robot(const model::Instance& in, std::size_t k) {
  model::Instance out = in;
  const std::string id = in.robots[k].id;
  out.robots.erase(out.robots.begin() + static_cast<std::ptrdiff_t>(k));
  std::erase_if(out.bids, [&](const model::Bid& b) { return b.robot == id || b.executor == id; });
  const auto n = static_cast<Eigen::Index>(in.robots.size());
  Eigen::MatrixXd a(n - 1, n - 1);
  const auto kk = static_cast<Eigen::Index>(k);
  for (Eigen::Index i = 0, oi = 0; i < n; ++i) {
    if (i == kk) continue;
    for (Eigen::Index j = 0, oj = 0; j < n; ++j) {
      if (j == kk) continue;
      a(oi, oj++) = in.acquaintance(i, j);
    }
    ++oi;
  }
  out.acquaintance = a;
  return out;
}

/// Every instance one deletion smaller, the biggest deletions first.
std::vector<model::Instance> smaller(const model::Instance& in) {
  std::vector<model::Instance> out;
  for (const model::TaskNode& n : in.tree.nodes) {
    if (n.id == in.tree.root) continue;
    out.push_back(without_subtree(in, n.id));
  }
  for (std::size_t k = 0; k < in.robots.size(); ++k) {
    if (in.robots[k].id != in.auction.auctioneer) out.push_back(without_robot(in, k));
  }
  for (std::size_t n = 0; n < in.tree.nodes.size(); ++n) {
    const model::TaskNode& node = in.tree.nodes[n];
    for (std::size_t c = 0; c < node.interval_constraints.size(); ++c) {
      model::Instance x = in;
      auto& v = x.tree.nodes[n].interval_constraints;
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(c));
      out.push_back(std::move(x));
    }
    for (std::size_t c = 0; c < node.point_constraints.size(); ++c) {
      model::Instance x = in;
      auto& v = x.tree.nodes[n].point_constraints;
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(c));
      out.push_back(std::move(x));
    }
    for (std::size_t c = 0; c < node.milestones.size(); ++c) {
      model::Instance x = in;
      auto& v = x.tree.nodes[n].milestones;
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(c));
      out.push_back(std::move(x));  // invalid while a constraint names it; validate() skips it
    }
    if (!node.window.empty()) {
      model::Instance x = in;
      x.tree.nodes[n].window = {};
      out.push_back(std::move(x));
    }
  }
  for (std::size_t b = 0; b < in.bids.size(); ++b) {
    model::Instance x = in;
    x.bids.erase(x.bids.begin() + static_cast<std::ptrdiff_t>(b));
    out.push_back(std::move(x));
  }
  for (std::size_t r = 0; r < in.auction.reserves.size(); ++r) {
    model::Instance x = in;
    x.auction.reserves.erase(x.auction.reserves.begin() + static_cast<std::ptrdiff_t>(r));
    out.push_back(std::move(x));
  }
  return out;
}

}  // namespace

Shrunk shrink_instance(const model::Instance& instance, const std::function<bool(const model::Instance&)>& fails,
                       const ShrinkBudget& budget) {
  const auto begin = std::chrono::steady_clock::now();
  const auto out_of_time = [&] {
    return budget.seconds > 0.0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count() >= budget.seconds;
  };
  Shrunk shrunk{instance, 0, false};
  for (bool progress = true; progress;) {
    progress = false;
    for (model::Instance& candidate : smaller(shrunk.instance)) {
      if (shrunk.runs >= budget.runs || out_of_time()) {
        shrunk.exhausted = true;
        return shrunk;
      }
      if (!model::validate(candidate).empty()) continue;
      ++shrunk.runs;
      if (!fails(candidate)) continue;
      shrunk.instance = std::move(candidate);
      progress = true;
      break;
    }
  }
  return shrunk;
}

bool still_misbehaves(const Misbehaviour& original, const model::Instance& candidate, const StudyOptions& options) {
  const model::IndexedInstance ix = model::index_instance(candidate);
  const RunOptions ro = run_options(options, original.instance);
  MethodRun run = run_method(ix, original.method, ro);
  MethodRun exact;
  const MethodRun* reference = nullptr;
  if (original.outcome == Outcome::Below && run.allocated()) {
    exact = run_method(ix, exact_method(), ro);
    std::string ignored;
    const Outcome exact_outcome = judge(candidate, exact, nullptr, ignored);
    if (exact_outcome != Outcome::Valid && exact_outcome != Outcome::NoAllocation) return false;
    reference = &exact;
  }
  std::string detail;
  if (judge(candidate, run, reference, detail) != original.outcome) return false;
  // A crash by another signal is another bug.
  return original.outcome != Outcome::Crashed || detail == original.what;
}

Shrunk shrink_misbehaviour(const Misbehaviour& original, const StudyOptions& options, const ShrinkBudget& budget) {
  return shrink_instance(
      original.instance.instance, [&](const model::Instance& x) { return still_misbehaves(original, x, options); }, budget);
}

std::vector<Shrunk> shrink_all(const std::vector<Misbehaviour>& found, const StudyOptions& options, const ShrinkBudget& budget) {
  std::vector<Shrunk> out(found.size());
  detail::parallel_for(
      found.size(), options.jobs, [&](std::size_t k) { out[k] = shrink_misbehaviour(found[k], options, budget); },
      [](std::size_t) {});
  return out;
}

}  // namespace coba::study
