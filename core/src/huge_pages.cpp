#include "trajex/core/huge_pages.h"

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace trajex::core {

void restartWithHugePages(char** argv) {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string given = tunables ? tunables : "";
  if (given.find("glibc.malloc.hugetlb") != std::string::npos) return;
  const std::string wanted = (given.empty() ? "" : given + ":") + "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", wanted.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Not restarted (no /proc, say): on without huge pages; what it starts gets them.
}

}  // namespace trajex::core
