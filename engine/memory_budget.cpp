#include "engine/memory_budget.h"

#include <fmt/format.h>

#include <fstream>
#include <unistd.h>

namespace isoring::engine {

double resident_mib() {
  std::ifstream statm("/proc/self/statm");
  long long size = 0, resident = 0;
  if (!(statm >> size >> resident)) return 0;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

std::string memory_budget_problem(double need_mib, double budget_mib, const std::string& what) {
  if (budget_mib <= 0) return "";
  const double held = resident_mib();
  if (held + need_mib <= budget_mib) return "";
  return fmt::format(
      "{} needs about {:.0f} MiB and the process holds {:.0f} MiB already, over --memory-budget {:.0f} "
      "MiB; raise the budget, or make the input smaller (fewer vertices, features or eigenpairs)",
      what, need_mib, held, budget_mib);
}

}  // namespace isoring::engine
