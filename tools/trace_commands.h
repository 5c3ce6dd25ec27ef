// `vpsim record` and `vpsim replay`: record the calls `vpsim run` makes to a
// trace, and play a trace back through any chip configuration.
#ifndef VPSIM_TOOLS_TRACE_COMMANDS_H_
#define VPSIM_TOOLS_TRACE_COMMANDS_H_

#include <cstdint>
#include <string>

#include "core/status.h"
#include "tools/run_command.h"
#include "workloads/trace_replay.h"

namespace vpsim {

struct RecordOptions {
  RunOptions run;
  std::string trace_path;  // -o, required
};

struct RecordResult {
  RunResult run;
  uint64_t trace_bytes = 0;
};

// argv[0] is "record": -o/--output TRACE plus any `vpsim run` option.
Status ParseRecordOptions(int argc, const char* const* argv,
                          RecordOptions* options, bool* help);
std::string RecordUsage();
Status Record(const RecordOptions& options, RecordResult* result);

struct ReplayCommandOptions {
  std::string trace_path;
  std::string chip = "geforce2";         // shipped name or a .cfg path
  std::string mode;                      // "" as recorded, uniform or float32
  // Timing model: approximate | cycle | fitted (with model); "" as the
  // trace's vpHint calls say (approximate until one does).
  std::string fidelity;
  std::string model;  // fit.json, for fidelity fitted
  std::string out_dir = "vpsim-out";     // empty: write nothing
  bool quiet = false;
};

// argv[0] is "replay".
Status ParseReplayOptions(int argc, const char* const* argv,
                          ReplayCommandOptions* options, bool* help);
std::string ReplayUsage();
Status ReplayCommand(const ReplayCommandOptions& options, ReplayResult* result);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_TRACE_COMMANDS_H_
