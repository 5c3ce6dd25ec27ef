// CPU time of the calling thread, for timing the simulator on a shared,
// noisy machine: unlike wall time it does not count the time other
// processes hold the core. The driver and chip model run on the calling
// thread (nothing in core, chip_model, driver or api starts a thread), so
// draws-to-swap CPU time is the simulator's own.
#ifndef VPSIM_CORE_CPU_CLOCK_H_
#define VPSIM_CORE_CPU_CLOCK_H_

#include <time.h>

namespace vpsim {

inline double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace vpsim

#endif  // VPSIM_CORE_CPU_CLOCK_H_
