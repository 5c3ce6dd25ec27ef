// `vpsim sweep SPEC`: runs a grid of workloads x chips x precision settings
// (sweep/sweep.h) and writes one results table; resumable, and spread over
// MPI ranks when launched by mpirun.
#ifndef VPSIM_TOOLS_SWEEP_COMMAND_H_
#define VPSIM_TOOLS_SWEEP_COMMAND_H_

#include <string>

namespace vpsim {

std::string SweepUsage();
// argv[0] is "sweep". Returns the exit code: 0 done, 1 an error (printed on
// stderr), 2 a usage error, 3 stopped by the --stop-after test hook.
int SweepCommand(int argc, const char* const* argv);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_SWEEP_COMMAND_H_
