// libFuzzer: the trace reader on arbitrary bytes, and replay of whatever it
// accepts (replay must not let a crafted trace make the API read memory it
// does not own). Any input may be rejected; none may crash.
#include <cstddef>
#include <cstdint>
#include <span>

#include "workloads/trace_reader.h"
#include "workloads/trace_replay.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vpsim::Trace trace;
  trace.name = "fuzz.vpt";
  if (!vpsim::ParseTrace(std::span<const uint8_t>(data, size), "fuzz.vpt",
                         &trace)
           .ok()) {
    return 0;
  }
  vpsim::ReplayResult result;
  (void)vpsim::ReplayTrace(trace, vpsim::ReplayOptions(), &result);
  return 0;
}
