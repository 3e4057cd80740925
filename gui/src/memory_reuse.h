#pragma once

// Every edit in the desktop application builds its characters again: megabytes of channels,
// positions and meshes allocated, and the previous build's freed. glibc hands blocks above its
// mmap threshold (128 KiB at first) back to the kernel when they are freed, so each edit's
// buffers were fresh pages, and on a virtual machine a page fault costs microseconds: an
// edit of CMU 86_01 spent a sixth of its time faulting pages in. Freed memory is kept in the
// heap for the next edit instead; the process's peak is what it was (it is returned to the
// system when the application quits).

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace trajex::gui {

inline void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // blocks up to 256 MiB come from the heap
  mallopt(M_TRIM_THRESHOLD, 512 << 20);  // and stay there when freed
#endif
}

}  // namespace trajex::gui
