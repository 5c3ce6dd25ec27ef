// ReplayTrace: issues a parsed trace's calls, in order, to a fresh context
// and collects the statistics of every frame it ends. The replay is a pure
// function of the trace, the chip configuration and the mode override:
// the same inputs give the same statistics bit for bit.
//
// What replay adds to the recorded calls (none of it changes the modelled
// statistics, which depend only on what reaches the driver):
// - after each frame marker, vpGetFrameStats and vpGetStat for the frame's
//   statistics;
// - for a draw that read client memory, the pointer is aimed at the recorded
//   copy (vpVertexPointer, with vpBindBuffer around it when a buffer is
//   bound); a client vertex pointer that no draw read stays null; the
//   API is told the copy's vertex count (SetClientVertexLimit, api/context.h)
//   so indices from an element buffer are read from the rebuilt buffer, as
//   live, and bounded by the copy;
// - queries get scratch memory for their results.
// Replay checks that the trace is consistent with the state it builds (a
// buffer offset only with a buffer bound, client memory only without), so a
// crafted trace cannot make the API read memory replay does not own; it
// fails with the offset of the call instead.
#ifndef VPSIM_WORKLOADS_TRACE_REPLAY_H_
#define VPSIM_WORKLOADS_TRACE_REPLAY_H_

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"
#include "vpsim/vp.h"
#include "workloads/trace_reader.h"

namespace vpsim {

struct ReplayOptions {
  std::string chip_config_path;  // a .cfg file; empty: the built-in chip
  std::string mode;              // "" as recorded, or "uniform" | "float32"
  // "" as recorded (vpHint(VP_FIDELITY_HINT) calls are replayed; the
  // approximate model until one is), or "approximate" | "cycle", which
  // replaces every recorded fidelity hint.
  std::string fidelity;
  // Called once on the fresh context, current, before the first call is
  // replayed: e.g. to put the fitted level in the chip's place
  // (tools/fitted_context.h), which this module does not depend on. An
  // error ends the replay with it.
  std::function<Status(VPcontext*)> prepare_context;
};

struct ReplayFrame {
  uint64_t frame = 0;
  VPframestats stats{};
  // Every statistic of the frame (vpGetStat): "group.name" and value.
  std::vector<std::pair<std::string, double>> all_stats;
};

struct ReplayResult {
  uint64_t calls = 0;
  // vpGetError calls whose code differed from the recorded one, and the
  // first of them ("offset N: vpGetError returned 0x0501, recorded 0").
  uint64_t error_mismatches = 0;
  std::string first_mismatch;
  uint64_t errors = 0;  // vpGetError calls that returned an error
  std::vector<ReplayFrame> frames;
};

// Leaves no context current.
Status ReplayTrace(const Trace& trace, const ReplayOptions& options,
                   ReplayResult* result);

}  // namespace vpsim

#endif  // VPSIM_WORKLOADS_TRACE_REPLAY_H_
