#include "core/check.h"

#include <cstdio>
#include <cstdlib>

namespace vpsim::internal {

void CheckFailed(const char* file, int line, const char* condition,
                 const char* message) {
  std::fprintf(stderr, "vpsim: internal error at %s:%d: CHECK(%s) failed%s%s\n",
               file, line, condition, message[0] ? ": " : "", message);
  std::abort();
}

}  // namespace vpsim::internal
