#include "api/trace_recorder.h"

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>

namespace vpsim {
namespace {

std::mutex registry_mutex;
std::map<const void*, std::unique_ptr<TraceRecorder>>& Registry() {
  static auto* registry =
      new std::map<const void*, std::unique_ptr<TraceRecorder>>;
  return *registry;
}

// RecordNextContext's request: the path until a context takes it, then the
// path of the recorder it became, until that closes.
struct NextContextRequest {
  std::string path;
  bool taken = false;
  bool closed = false;
  Status status;
};
NextContextRequest next_request;

}  // namespace

std::unique_ptr<TraceRecorder> TraceRecorder::Open(const std::string& path,
                                                   const std::string& chip_name,
                                                   Status* status) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    *status = Status::Error(
        path + ": cannot create the trace: " + std::strerror(errno));
    return nullptr;
  }
  std::unique_ptr<TraceRecorder> r(new TraceRecorder(file, path));
  r->Write(trace::kMagic, sizeof trace::kMagic);
  const uint32_t header[2] = {trace::kVersion, 0};
  r->Write(header, sizeof header);
  r->payload_.clear();
  const uint32_t api = trace::kApiVersion;
  const uint32_t name_bytes = uint32_t(chip_name.size());
  r->Append(&api, 4);
  r->Append(&name_bytes, 4);
  r->Append(chip_name.data(), chip_name.size());
  r->WriteBlock(uint32_t(trace::CallId::kBegin));
  *status = r->error_;
  if (!status->ok()) return nullptr;
  return r;
}

TraceRecorder::~TraceRecorder() {
  if (file_ != nullptr) Close();
}

void TraceRecorder::Begin(trace::CallId id) {
  payload_.clear();
  type_ = uint32_t(id);
  open_block_ = true;
}

void TraceRecorder::Append(const void* bytes, size_t size) {
  const uint8_t* p = static_cast<const uint8_t*>(bytes);
  payload_.insert(payload_.end(), p, p + size);
}

void TraceRecorder::Pointer(trace::PointerKind kind, uint64_t value) {
  const uint8_t k = uint8_t(kind);
  Append(&k, 1);
  Append(&value, 8);
}

void TraceRecorder::Section(trace::Section tag, const void* bytes,
                            size_t size) {
  const uint8_t t = uint8_t(tag);
  const uint64_t n = size;
  Append(&t, 1);
  Append(&n, 8);
  if (size > 0) Append(bytes, size);
}

void TraceRecorder::VertexSection(const float* base, size_t stride_floats,
                                  size_t first, size_t count) {
  const uint8_t t = uint8_t(trace::Section::kVertices);
  const uint64_t n = uint64_t(count) * 12;
  Append(&t, 1);
  Append(&n, 8);
  payload_.reserve(payload_.size() + count * 12);
  for (size_t i = first; i < first + count; ++i)
    Append(base + i * stride_floats, 12);
}

void TraceRecorder::ArraySection(trace::Section tag, const float* base,
                                 size_t stride_floats, int size, int floats,
                                 size_t first, size_t count) {
  const uint8_t t = uint8_t(tag);
  const uint64_t n = uint64_t(count) * 4 * uint64_t(floats);
  Append(&t, 1);
  Append(&n, 8);
  const float one = 1.0f;
  for (size_t i = first; i < first + count; ++i) {
    Append(base + i * stride_floats, 4 * size_t(size));
    for (int k = size; k < floats; ++k) Append(&one, 4);
  }
}

void TraceRecorder::End() {
  if (!open_block_) return;
  open_block_ = false;
  if (type_ == uint32_t(trace::CallId::kFinish) ||
      type_ == uint32_t(trace::CallId::kSwapBuffers)) {
    ++frames_;
  }
  ++calls_;
  WriteBlock(type_);
}

void TraceRecorder::Write(const void* bytes, size_t size) {
  if (!error_.ok() || file_ == nullptr) return;
  if (std::fwrite(bytes, 1, size, file_) != size) {
    error_ = Status::Error(
        path_ + ": writing the trace failed: " + std::strerror(errno));
    return;
  }
  bytes_ += size;
}

void TraceRecorder::WriteBlock(uint32_t type) {
  uint8_t header[trace::kBlockHeaderBytes];
  const uint64_t length = payload_.size();
  std::memcpy(header, &type, 4);
  std::memcpy(header + 4, &length, 8);
  uint32_t crc = trace::Crc32(header);
  crc = trace::Crc32(payload_, crc);
  Write(header, sizeof header);
  Write(payload_.data(), payload_.size());
  Write(&crc, 4);
}

Status TraceRecorder::Close() {
  if (file_ == nullptr) return error_;
  End();
  payload_.clear();
  Append(&calls_, 8);
  Append(&frames_, 8);
  WriteBlock(uint32_t(trace::CallId::kEnd));
  if (std::fclose(file_) != 0 && error_.ok()) {
    error_ = Status::Error(
        path_ + ": closing the trace failed: " + std::strerror(errno));
  }
  file_ = nullptr;
  NoteRecorderClosed(*this, error_);
  return error_;
}

TraceRecorder* RecorderOf(const void* context) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  auto it = Registry().find(context);
  return it == Registry().end() ? nullptr : it->second.get();
}

void AttachRecorder(const void* context,
                    std::unique_ptr<TraceRecorder> recorder) {
  std::unique_ptr<TraceRecorder> replaced;  // closed outside the lock
  std::lock_guard<std::mutex> lock(registry_mutex);
  replaced = std::move(Registry()[context]);
  Registry()[context] = std::move(recorder);
}

std::unique_ptr<TraceRecorder> DetachRecorder(const void* context) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  auto it = Registry().find(context);
  if (it == Registry().end()) return nullptr;
  std::unique_ptr<TraceRecorder> r = std::move(it->second);
  Registry().erase(it);
  return r;
}

void RecordNextContext(const std::string& path) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  next_request = NextContextRequest();
  next_request.path = path;
}

void StartRequestedTrace(const void* context, const std::string& chip_name) {
  std::string path;
  {
    std::lock_guard<std::mutex> lock(registry_mutex);
    if (next_request.path.empty() || next_request.taken) return;
    next_request.taken = true;
    path = next_request.path;
  }
  Status status;
  std::unique_ptr<TraceRecorder> recorder =
      TraceRecorder::Open(path, chip_name, &status);
  if (recorder == nullptr) {
    std::lock_guard<std::mutex> lock(registry_mutex);
    next_request.closed = true;
    next_request.status = status;
    return;
  }
  AttachRecorder(context, std::move(recorder));
}

void NoteRecorderClosed(const TraceRecorder& recorder, const Status& status) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  if (next_request.taken && !next_request.closed &&
      recorder.path() == next_request.path) {
    next_request.closed = true;
    next_request.status = status;
  }
}

Status TakeRecordNextContextStatus() {
  std::lock_guard<std::mutex> lock(registry_mutex);
  NextContextRequest request = std::move(next_request);
  next_request = NextContextRequest();
  if (!request.taken) {
    return Status::Error(request.path + ": no context was created to record");
  }
  if (!request.closed) {
    return Status::Error(request.path +
                         ": the recorded context was not destroyed");
  }
  return request.status;
}

}  // namespace vpsim
