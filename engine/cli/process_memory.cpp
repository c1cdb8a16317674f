#include "engine/cli/process_memory.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#ifdef __GLIBC__
#include <malloc.h>
#include <sys/auxv.h>
#include <unistd.h>
#endif

namespace isoring::cli {

void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: bigger blocks are still mapped
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);  // address space only: untouched pages cost no memory
#endif
}

void use_huge_pages(char** argv) {
#ifdef __GLIBC__
  // Set across the exec so that the new image never executes again, whatever became of the tunable
  // (a secure-mode process, for one, has GLIBC_TUNABLES filtered).
  constexpr const char* kMarker = "ISORING_REEXECUTED";
  if (std::getenv(kMarker)) {
    unsetenv(kMarker);  // not for the processes this one starts
    return;
  }
  if (getauxval(AT_SECURE)) return;
  if (const char* choice = std::getenv("ISORING_HUGE_PAGES")) {
    const std::string c = choice;
    if (c == "0" || c == "off" || c == "false" || c == "no") return;
  }
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const bool had_tunables = tunables != nullptr;
  const std::string current = had_tunables ? tunables : "";
  // Already chosen by the user: leave it.
  if (current.find("glibc.malloc.hugetlb=") != std::string::npos) return;
  // "[always] madvise never" or "always [madvise] never" can serve glibc's madvise; "[never]" cannot.
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  if (!std::getline(thp, modes) || modes.find("[never]") != std::string::npos) return;
  const std::string value = current.empty() ? "glibc.malloc.hugetlb=1" : current + ":glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0 || setenv(kMarker, "1", 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Only reached when the exec failed: go on without, and leave the environment as it was.
  unsetenv(kMarker);
  if (had_tunables) {
    setenv("GLIBC_TUNABLES", current.c_str(), 1);
  } else {
    unsetenv("GLIBC_TUNABLES");
  }
#else
  (void)argv;
#endif
}

}  // namespace isoring::cli
