#include "engine/cli/process_memory.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#ifdef __GLIBC__
#include <malloc.h>
#include <unistd.h>
#endif

namespace isoring::cli {

void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20); // glibc's largest: bigger blocks are still mapped
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20); // address space only: untouched pages cost no memory
#endif
}

void use_huge_pages(char** argv) {
#ifdef __GLIBC__
  constexpr const char* kTunable = "glibc.malloc.hugetlb=1";
  const char* off = std::getenv("ISORING_HUGE_PAGES");
  if (off && std::strcmp(off, "0") == 0)
    return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string current = tunables ? tunables : "";
  // Already chosen, by us (the re-executed process) or by the user: either way, leave it.
  if (current.find("glibc.malloc.hugetlb=") != std::string::npos)
    return;
  // "[always] madvise never" or "always [madvise] never" can serve glibc's madvise; "[never]" cannot.
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  if (!std::getline(thp, modes) || modes.find("[never]") != std::string::npos)
    return;
  const std::string value = current.empty() ? kTunable : current + ":" + kTunable;
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0)
    return;
  execv("/proc/self/exe", argv);
  // Only reached when the exec failed: go on without, and do not leave the variable to children.
  if (tunables) {
    setenv("GLIBC_TUNABLES", tunables, 1);
  } else {
    unsetenv("GLIBC_TUNABLES");
  }
#else
  (void)argv;
#endif
}

} // namespace isoring::cli
