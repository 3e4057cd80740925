#pragma once

// A take's channels, its positions and a filter's rows are large buffers written once each, and
// on virtual machines every fresh 4 KB page the kernel hands out costs microseconds: on a 31.6 MB
// BVH, `trajex positions -o x.npy` took 54,000 page faults. glibc's malloc asks for transparent
// huge pages for its large blocks (madvise, 2 MB pages) when its `glibc.malloc.hugetlb` tunable
// is 1, but the tunable is read from the environment only when a program starts.

namespace trajex::core {

// Starts this program again (/proc/self/exe, the same arguments) with glibc.malloc.hugetlb=1
// added to GLIBC_TUNABLES, unless that tunable is set already (by the user, or by this restart).
// Returns only when it did not restart: the program then goes on as it is. Call it first thing
// in main, before any thread or file is opened.
void restartWithHugePages(char** argv);

}  // namespace trajex::core
