// Decides 0 < 1 < 2 < 0 and 0 m 1 with the installed library.
#include <coba/temporal/solve.hpp>
#include <iostream>

int main() {
  using namespace coba::temporal;
  Network cycle = make_interval_network(3, "cycle");
  for (int i = 0; i < 3; ++i) assign(cycle, i, (i + 1) % 3, Relation::basic(allen::kBefore));
  Network chain = make_interval_network(2, "chain");
  assign(chain, 0, 1, Relation::basic(allen::kMeets));
  const bool ok = solve(cycle).status == SolveStatus::Inconsistent && solve(chain).status == SolveStatus::Consistent;
  std::cout << (ok ? "consumer: ok" : "consumer: WRONG") << '\n';
  return ok ? 0 : 1;
}
