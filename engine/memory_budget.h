// The whole run's memory budget (--memory-budget): before a node makes one of its big allocations it
// asks whether that allocation, on top of what the process holds already, would pass the budget, and
// refuses with the sizes named if so. The per-node memory_budget_mib params bound one allocation; this
// bounds the process (a sweep's points and a graph's nodes together), which a 1.28M-vertex mesh alone
// took 2 GB of.
#pragma once

#include <string>

namespace isoring::engine {

// The process's resident memory now, in MiB (from /proc/self/statm; 0 where it cannot be read).
double resident_mib();

// "" when `need_mib` more fits in `budget_mib` (0: no budget) beside what the process holds, else the
// refusal: "WHAT needs about N MiB and the process holds M MiB already, over --memory-budget B MiB".
std::string memory_budget_problem(double need_mib, double budget_mib, const std::string& what);

}  // namespace isoring::engine
