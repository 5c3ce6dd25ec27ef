// TraceRecorder: writes the calls of one context, with the memory they read,
// to a trace file (format: workloads/trace_format.h). vp.cpp drives it: each
// entry point opens a block with Begin, adds its arguments as it reads them
// and the sections of memory it reads, and the block is written at End, after
// the call ran, so a call that failed is recorded too (replay reproduces the
// error) and data is copied only when the call really read it.
//
// The recorders of all contexts are kept here, by context, so that the
// Context class stays free of tracing; one context is used by one thread at a
// time (vp.h), so a recorder needs no lock of its own.
#ifndef VPSIM_API_TRACE_RECORDER_H_
#define VPSIM_API_TRACE_RECORDER_H_

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/status.h"
#include "workloads/trace_format.h"

namespace vpsim {

class TraceRecorder {
 public:
  // Creates (truncates) path and writes the file header and kBegin.
  static std::unique_ptr<TraceRecorder> Open(const std::string& path,
                                             const std::string& chip_name,
                                             Status* status);
  ~TraceRecorder();
  TraceRecorder(const TraceRecorder&) = delete;
  TraceRecorder& operator=(const TraceRecorder&) = delete;

  void Begin(trace::CallId id);
  void U32(uint32_t v) { Append(&v, 4); }
  void I32(int32_t v) { Append(&v, 4); }
  void I64(int64_t v) { Append(&v, 8); }
  void F32(float v) { Append(&v, 4); }
  void F64(double v) { Append(&v, 8); }
  void Pointer(trace::PointerKind kind, uint64_t value);
  void Section(trace::Section tag, const void* bytes, size_t size);
  // count vertices from base + first * stride_floats, packed as 3 x f32.
  // Normals or colours a draw read from client memory, packed as `floats`
  // f32 each whatever the stride (kNormals: 3, kColors: 4, a size-3 colour
  // array's alpha written as 1).
  void ArraySection(trace::Section tag, const float* base, size_t stride_floats,
                    int size, int floats, size_t first, size_t count);
  void VertexSection(const float* base, size_t stride_floats, size_t first,
                     size_t count);
  // Writes the block opened by Begin.
  void End();
  // The ordinal of the next frame marker (vpSwapBuffers, vpFinish).
  uint64_t next_frame() const { return frames_; }

  // Writes kEnd and closes the file; the first write error, if any.
  Status Close();
  uint64_t bytes_written() const { return bytes_; }
  const std::string& path() const { return path_; }

 private:
  TraceRecorder(std::FILE* file, std::string path)
      : file_(file), path_(std::move(path)) {}
  void Append(const void* bytes, size_t size);
  void Write(const void* bytes, size_t size);
  void WriteBlock(uint32_t type);

  std::FILE* file_;
  std::string path_;
  std::vector<uint8_t> payload_;
  uint32_t type_ = 0;
  bool open_block_ = false;
  uint64_t calls_ = 0;
  uint64_t frames_ = 0;
  uint64_t bytes_ = 0;
  Status error_;
};

// The registry of recorders by context (an opaque VPcontext*).
TraceRecorder* RecorderOf(const void* context);
void AttachRecorder(const void* context,
                    std::unique_ptr<TraceRecorder> recorder);
std::unique_ptr<TraceRecorder> DetachRecorder(const void* context);

// For `vpsim record`, which records a program that creates its own context:
// the next context vpCreateContext* creates records to path from its first
// call. TakeRecordNextContextStatus returns, once that context's trace is
// closed (vpDestroyContext or vpStopTrace), its status, and resets the
// request; an error if no context took it.
void RecordNextContext(const std::string& path);
Status TakeRecordNextContextStatus();
// Called by vpCreateContext* for each new context: attaches a recorder if
// one was requested (a file that cannot be created fails the request).
void StartRequestedTrace(const void* context, const std::string& chip_name);
// Called when a recorder closes, with its status.
void NoteRecorderClosed(const TraceRecorder& recorder, const Status& status);

}  // namespace vpsim

#endif  // VPSIM_API_TRACE_RECORDER_H_
