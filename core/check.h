// CHECK: the program's own invariants. A failed CHECK is a bug in vpsim, not
// the user's fault (that is a Status or a GL-style error), so it aborts with
// the file, line and condition. Always on, also in release builds: the checks
// sit outside hot loops.
#ifndef VPSIM_CORE_CHECK_H_
#define VPSIM_CORE_CHECK_H_

namespace vpsim::internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition,
                              const char* message);
}  // namespace vpsim::internal

#define VPSIM_CHECK(condition)                                           \
  do {                                                                   \
    if (!(condition))                                                    \
      ::vpsim::internal::CheckFailed(__FILE__, __LINE__, #condition, ""); \
  } while (false)

#define VPSIM_CHECK_MSG(condition, message)                               \
  do {                                                                    \
    if (!(condition))                                                     \
      ::vpsim::internal::CheckFailed(__FILE__, __LINE__, #condition,      \
                                     (message));                          \
    } while (false)

#endif  // VPSIM_CORE_CHECK_H_
