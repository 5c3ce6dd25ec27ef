// ReadTrace: reads and fully validates a trace file (trace_format.h) before
// anything uses it, so that replay never meets a malformed call. Every error
// names the file, the byte offset of the block (or field) and the reason.
#ifndef VPSIM_WORKLOADS_TRACE_READER_H_
#define VPSIM_WORKLOADS_TRACE_READER_H_

#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "core/status.h"
#include "workloads/trace_format.h"

namespace vpsim {

// One recorded call. Fields are in signature order, as their bit patterns
// widened to 64 bits; the accessors reinterpret them. Sections are views
// into the trace's bytes.
struct TraceCall {
  trace::CallId id = trace::CallId::kBegin;
  uint64_t offset = 0;  // of the call's block in the file
  std::array<uint64_t, 6> fields{};
  trace::PointerKind pointer = trace::PointerKind::kNull;  // the 'p' field
  uint64_t pointer_value = 0;  // its offset for kOffset
  bool has_data = false, has_indices = false, has_vertices = false;
  bool has_normals = false, has_colors = false;
  std::span<const uint8_t> data, indices, vertices, normals, colors;

  uint32_t U32(int i) const { return uint32_t(fields[i]); }
  int32_t I32(int i) const { return int32_t(uint32_t(fields[i])); }
  int64_t I64(int i) const { return int64_t(fields[i]); }
  float F32(int i) const {
    const uint32_t bits = uint32_t(fields[i]);
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
  }
  double F64(int i) const {
    double v;
    std::memcpy(&v, &fields[i], 8);
    return v;
  }
};

// A parsed trace; its calls point into `bytes`, so it is movable, not
// copyable.
struct Trace {
  Trace() = default;
  Trace(Trace&&) = default;
  Trace& operator=(Trace&&) = default;
  Trace(const Trace&) = delete;
  Trace& operator=(const Trace&) = delete;

  std::string name;  // the path, for messages
  std::vector<uint8_t> bytes;
  uint32_t api_version = 0;
  std::string chip_name;  // recorded on, for information
  std::vector<TraceCall> calls;
  uint64_t frames = 0;  // frame markers (vpSwapBuffers, vpFinish)
};

// Parses bytes (held by the caller for as long as the calls are used).
// name is used in messages. Fills trace->calls, chip_name, api_version and
// frames, not trace->bytes; on error *trace is left in an unspecified state.
Status ParseTrace(std::span<const uint8_t> bytes, const std::string& name,
                  Trace* trace);

// Reads the whole file (at most kMaxTraceFileBytes) and parses it.
inline constexpr uint64_t kMaxTraceFileBytes = uint64_t{1} << 36;
Status ReadTrace(const std::string& path, Trace* trace);

}  // namespace vpsim

#endif  // VPSIM_WORKLOADS_TRACE_READER_H_
