// How the isoring process asks glibc for memory. A run allocates and frees many large buffers (distance
// fields, Krylov bases, framebuffers), and on the benchmark machine (a virtual machine) each first touch
// of a 4 KiB page costs about 9 microseconds in the kernel: 180,000 of them were 14% of a michael1 ->
// michael2 run's CPU time (docs/performance.md).
#pragma once

namespace isoring::cli {

// Freed memory stays in the heap for reuse instead of going back to the kernel (mallopt).
void keep_freed_memory();

// Transparent huge pages for the heap (glibc's tunable glibc.malloc.hugetlb=1: 2 MiB pages, so 512
// times fewer faults). Tunables are read when a process starts, so this re-executes the program once
// with the tunable added to GLIBC_TUNABLES; the process (and its pid) stays the same, and a marker in
// the environment stops the new image from doing it again. It does nothing when the user set the
// tunable, when ISORING_HUGE_PAGES is 0, off, false or no, in a setuid (secure-mode) process, off
// glibc, or when the kernel offers no transparent huge pages; when the exec fails the run goes on as
// it is.
void use_huge_pages(char** argv);

}  // namespace isoring::cli
