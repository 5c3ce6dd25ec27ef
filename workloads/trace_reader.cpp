#include "workloads/trace_reader.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <memory>

#include "vpsim/vp.h"

namespace vpsim {
namespace {

using trace::CallId;
using trace::PointerKind;
using trace::Section;

template <typename T>
T Load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

size_t IndexSize(uint32_t type) {
  return type == VP_UNSIGNED_BYTE    ? 1
         : type == VP_UNSIGNED_SHORT ? 2
         : type == VP_UNSIGNED_INT   ? 4
                                     : 0;
}

class Parser {
 public:
  Parser(std::span<const uint8_t> bytes, const std::string& name)
      : bytes_(bytes), name_(name) {}

  Status Parse(Trace* trace);

 private:
  Status Fail(uint64_t offset, const std::string& reason) const {
    return Status::Error(name_ + ": offset " + std::to_string(offset) + ": " +
                         reason);
  }
  Status DecodeCall(uint64_t offset, uint32_t type,
                    std::span<const uint8_t> payload, TraceCall* call) const;
  Status CheckCall(const TraceCall& call, const char* name) const;

  std::span<const uint8_t> bytes_;
  const std::string& name_;
};

Status Parser::Parse(Trace* trace) {
  trace->calls.clear();
  trace->chip_name.clear();
  trace->frames = 0;
  const size_t size = bytes_.size();
  if (size == 0) return Fail(0, "empty file (not a vpsim trace)");
  if (size < trace::kFileHeaderBytes) {
    // A prefix of the magic is a truncation, anything else is not a trace.
    if (std::memcmp(bytes_.data(), trace::kMagic,
                    std::min(size, sizeof trace::kMagic)) != 0) {
      return Fail(0, "bad magic (not a vpsim trace)");
    }
    return Fail(0, "truncated header: " + std::to_string(size) +
                       " bytes, needs " +
                       std::to_string(trace::kFileHeaderBytes));
  }
  if (std::memcmp(bytes_.data(), trace::kMagic, sizeof trace::kMagic) != 0) {
    return Fail(0, "bad magic (not a vpsim trace)");
  }
  const uint32_t version = Load<uint32_t>(bytes_.data() + 8);
  if (version != trace::kVersion) {
    return Fail(8, "unsupported version " + std::to_string(version) +
                       " (this reader reads " +
                       std::to_string(trace::kVersion) + ")");
  }
  if (Load<uint32_t>(bytes_.data() + 12) != 0)
    return Fail(12, "nonzero reserved field");

  size_t pos = trace::kFileHeaderBytes;
  bool begun = false, ended = false;
  while (pos < size) {
    if (ended) return Fail(pos, "data after the end block");
    const size_t left = size - pos;
    if (left < trace::kBlockHeaderBytes + trace::kBlockTrailerBytes) {
      return Fail(pos, "truncated block header: " + std::to_string(left) +
                           " bytes left, a block needs " +
                           std::to_string(trace::kBlockHeaderBytes +
                                          trace::kBlockTrailerBytes));
    }
    const uint32_t type = Load<uint32_t>(bytes_.data() + pos);
    const uint64_t length = Load<uint64_t>(bytes_.data() + pos + 4);
    const size_t room =
        left - trace::kBlockHeaderBytes - trace::kBlockTrailerBytes;
    if (length > room) {
      return Fail(pos, "block length " + std::to_string(length) +
                           " beyond the end of the file (" +
                           std::to_string(room) + " bytes of payload left)");
    }
    const std::span<const uint8_t> header =
        bytes_.subspan(pos, trace::kBlockHeaderBytes);
    const std::span<const uint8_t> payload =
        bytes_.subspan(pos + trace::kBlockHeaderBytes, size_t(length));
    const uint32_t stored = Load<uint32_t>(payload.data() + payload.size());
    const uint32_t computed = trace::Crc32(payload, trace::Crc32(header));
    if (stored != computed) {
      char text[80];
      std::snprintf(text, sizeof text,
                    "checksum mismatch (stored 0x%08X, computed 0x%08X)",
                    stored, computed);
      return Fail(pos, text);
    }
    if (!begun && type != uint32_t(CallId::kBegin)) {
      return Fail(pos, "first block has type " + std::to_string(type) +
                           ", not the begin block");
    }
    if (type == uint32_t(CallId::kBegin)) {
      if (begun) return Fail(pos, "a second begin block");
      begun = true;
      if (length < 8)
        return Fail(pos, "begin block of " + std::to_string(length) +
                             " bytes, needs 8");
      trace->api_version = Load<uint32_t>(payload.data());
      const uint32_t name_bytes = Load<uint32_t>(payload.data() + 4);
      if (trace->api_version != trace::kApiVersion) {
        return Fail(pos, "API version " + std::to_string(trace->api_version) +
                             " (this reader reads " +
                             std::to_string(trace::kApiVersion) + ")");
      }
      if (uint64_t(name_bytes) + 8 != length) {
        return Fail(pos,
                    "begin block: chip name of " + std::to_string(name_bytes) +
                        " bytes in a payload of " + std::to_string(length));
      }
      trace->chip_name.assign(reinterpret_cast<const char*>(payload.data() + 8),
                              name_bytes);
    } else if (type == uint32_t(CallId::kEnd)) {
      if (length != 16)
        return Fail(
            pos, "end block of " + std::to_string(length) + " bytes, needs 16");
      const uint64_t calls = Load<uint64_t>(payload.data());
      const uint64_t frames = Load<uint64_t>(payload.data() + 8);
      if (calls != trace->calls.size() || frames != trace->frames) {
        return Fail(pos, "end block counts " + std::to_string(calls) +
                             " calls, " + std::to_string(frames) +
                             " frames; the trace holds " +
                             std::to_string(trace->calls.size()) + " and " +
                             std::to_string(trace->frames));
      }
      ended = true;
    } else {
      TraceCall call;
      if (Status s = DecodeCall(pos, type, payload, &call); !s.ok()) return s;
      if (call.id == CallId::kSwapBuffers || call.id == CallId::kFinish) {
        if (call.I64(0) != int64_t(trace->frames)) {
          return Fail(pos, "frame marker " + std::to_string(call.I64(0)) +
                               ", expected " + std::to_string(trace->frames));
        }
        ++trace->frames;
      }
      trace->calls.push_back(call);
    }
    pos +=
        trace::kBlockHeaderBytes + size_t(length) + trace::kBlockTrailerBytes;
  }
  if (!ended) return Fail(size, "no end block: the trace is truncated");
  return Status::Ok();
}

Status Parser::DecodeCall(uint64_t offset, uint32_t type,
                          std::span<const uint8_t> payload,
                          TraceCall* call) const {
  const trace::CallSignature* sig = trace::Signature(type);
  if (sig == nullptr)
    return Fail(offset, "unknown block type " + std::to_string(type));
  call->id = CallId(type);
  call->offset = offset;
  size_t fixed = 0;
  for (const char* f = sig->fields; *f != '\0'; ++f)
    fixed += trace::FieldBytes(*f);
  if (payload.size() < fixed) {
    return Fail(offset, std::string(sig->name) + ": payload of " +
                            std::to_string(payload.size()) +
                            " bytes, its fields need " + std::to_string(fixed));
  }
  const uint8_t* p = payload.data();
  int field = 0;
  for (const char* f = sig->fields; *f != '\0'; ++f) {
    switch (*f) {
      case 'q':
      case 'd':
        call->fields[field] = Load<uint64_t>(p);
        break;
      case 'p': {
        const uint8_t kind = p[0];
        if (kind > uint8_t(PointerKind::kOffset)) {
          return Fail(offset, std::string(sig->name) + ": pointer kind " +
                                  std::to_string(kind));
        }
        call->pointer = PointerKind(kind);
        call->pointer_value = Load<uint64_t>(p + 1);
        if (call->pointer != PointerKind::kOffset && call->pointer_value != 0) {
          return Fail(offset, std::string(sig->name) +
                                  ": a pointer value without an offset kind");
        }
        break;
      }
      default:
        call->fields[field] = Load<uint32_t>(p);
    }
    p += trace::FieldBytes(*f);
    ++field;
  }
  size_t pos = fixed;
  while (pos < payload.size()) {
    const uint64_t at = offset + trace::kBlockHeaderBytes + pos;
    if (payload.size() - pos < 9) {
      return Fail(at, std::string(sig->name) + ": truncated section header");
    }
    const uint8_t tag = payload[pos];
    const uint64_t n = Load<uint64_t>(payload.data() + pos + 1);
    pos += 9;
    if (n > payload.size() - pos) {
      return Fail(at, std::string(sig->name) + ": section of " +
                          std::to_string(n) + " bytes beyond the block's " +
                          std::to_string(payload.size() - pos));
    }
    if (tag < 1 || tag > trace::kLastSection || (sig->sections & (1u << tag)) == 0) {
      return Fail(at, std::string(sig->name) + ": section tag " +
                          std::to_string(tag) + " not taken by the call");
    }
    bool* has = tag == uint8_t(Section::kData)       ? &call->has_data
                : tag == uint8_t(Section::kIndices)  ? &call->has_indices
                : tag == uint8_t(Section::kVertices) ? &call->has_vertices
                : tag == uint8_t(Section::kNormals)  ? &call->has_normals
                                                     : &call->has_colors;
    std::span<const uint8_t>* view =
        tag == uint8_t(Section::kData)       ? &call->data
        : tag == uint8_t(Section::kIndices)  ? &call->indices
        : tag == uint8_t(Section::kVertices) ? &call->vertices
        : tag == uint8_t(Section::kNormals)  ? &call->normals
                                             : &call->colors;
    if (*has)
      return Fail(at, std::string(sig->name) + ": section tag " +
                          std::to_string(tag) + " twice");
    *has = true;
    *view = payload.subspan(pos, size_t(n));
    pos += size_t(n);
  }
  return CheckCall(*call, sig->name);
}

// The section sizes against the call's own counts: replay hands the sections
// to the API as the memory the call reads, so they must cover exactly that.
Status Parser::CheckCall(const TraceCall& c, const char* name) const {
  auto fail = [&](const std::string& reason) {
    return Fail(c.offset, std::string(name) + ": " + reason);
  };
  const bool client = c.pointer == PointerKind::kClient;
  switch (c.id) {
    case CallId::kLoadMatrixf:
    case CallId::kMultMatrixf:
    case CallId::kLoadMatrixd:
    case CallId::kMultMatrixd: {
      const size_t need =
          c.id == CallId::kLoadMatrixf || c.id == CallId::kMultMatrixf ? 64
                                                                       : 128;
      if (client != c.has_data || (c.has_data && c.data.size() != need)) {
        return fail("needs a matrix of " + std::to_string(need) +
                    " bytes exactly with a pointer");
      }
      if (c.pointer == PointerKind::kOffset)
        return fail("a matrix is never a buffer offset");
      return Status::Ok();
    }
    case CallId::kDeleteBuffers: {
      const bool read = c.I32(0) > 0 && client;
      if (read != c.has_data ||
          (read && c.data.size() != uint64_t(c.I32(0)) * 4)) {
        return fail("needs " + std::to_string(std::max(c.I32(0), 0)) +
                    " names when the pointer is set, none otherwise");
      }
      return Status::Ok();
    }
    case CallId::kBufferData:
    case CallId::kBufferSubData: {
      const int64_t size = c.I64(c.id == CallId::kBufferData ? 1 : 2);
      if (c.has_data &&
          (!client || size < 0 || uint64_t(size) != c.data.size())) {
        return fail("data of " + std::to_string(c.data.size()) +
                    " bytes for size " + std::to_string(size));
      }
      if (c.pointer == PointerKind::kOffset)
        return fail("data is never a buffer offset");
      return Status::Ok();
    }
    case CallId::kDrawArrays:
      if (c.has_vertices &&
          (c.I32(2) < 0 || c.vertices.size() != uint64_t(c.I32(2)) * 12)) {
        return fail(std::to_string(c.vertices.size()) +
                    " bytes of vertices for count " + std::to_string(c.I32(2)));
      }
      if ((c.has_normals && (c.I32(2) < 0 || c.normals.size() != uint64_t(c.I32(2)) * 12)) ||
          (c.has_colors && (c.I32(2) < 0 || c.colors.size() != uint64_t(c.I32(2)) * 16))) {
        return fail("normals or colours that do not match count " + std::to_string(c.I32(2)));
      }
      return Status::Ok();
    case CallId::kLightfv:
    case CallId::kLightiv:
    case CallId::kLightModelfv:
    case CallId::kLightModeliv:
    case CallId::kMaterialfv: {
      const uint32_t pname = c.U32(c.id == CallId::kLightModelfv || c.id == CallId::kLightModeliv ? 0 : 1);
      const size_t need = 4 * size_t(trace::VectorValues(c.id, pname));
      if (c.pointer == PointerKind::kOffset) return fail("parameters are never a buffer offset");
      if (c.has_data != client || (c.has_data && c.data.size() != need)) {
        return fail("needs " + std::to_string(need) + " bytes of parameters with a pointer");
      }
      return Status::Ok();
    }
    case CallId::kDrawElements: {
      const size_t index_size = IndexSize(c.U32(2));
      if (c.has_indices &&
          (index_size == 0 || c.I32(1) < 0 ||
           c.indices.size() != uint64_t(c.I32(1)) * index_size)) {
        return fail(std::to_string(c.indices.size()) +
                    " bytes of indices for count " + std::to_string(c.I32(1)) +
                    " of type " + std::to_string(c.U32(2)));
      }
      const bool client_arrays = c.has_vertices || c.has_normals || c.has_colors;
      if (c.has_indices && c.pointer != PointerKind::kClient && !client_arrays) {
        return fail(
            "indices from a buffer are recorded only with client arrays");
      }
      if (!client_arrays) return Status::Ok();
      if (!c.has_indices || c.vertices.size() % 12 != 0 || c.normals.size() % 12 != 0 ||
          c.colors.size() % 16 != 0) {
        return fail("client arrays need the indices and whole vertices");
      }
      uint64_t vertices = UINT64_MAX;
      if (c.has_vertices) vertices = c.vertices.size() / 12;
      if (c.has_normals) vertices = std::min<uint64_t>(vertices, c.normals.size() / 12);
      if (c.has_colors) vertices = std::min<uint64_t>(vertices, c.colors.size() / 16);
      for (size_t i = 0; i < c.indices.size() / index_size; ++i) {
        uint32_t v = 0;
        std::memcpy(&v, c.indices.data() + i * index_size,
                    index_size);  // little-endian
        if (v >= vertices) {
          return fail("index " + std::to_string(v) + " beyond the " +
                      std::to_string(vertices) + " recorded vertices");
        }
      }
      return Status::Ok();
    }
    default:
      return Status::Ok();
  }
}

}  // namespace

Status ParseTrace(std::span<const uint8_t> bytes, const std::string& name,
                  Trace* trace) {
  return Parser(bytes, name).Parse(trace);
}

Status ReadTrace(const std::string& path, Trace* trace) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(
      std::fopen(path.c_str(), "rb"), &std::fclose);
  if (file == nullptr) {
    return Status::Error(path + ": cannot open: " + std::strerror(errno));
  }
  // Sized from the file, not from anything in it.
  if (std::fseek(file.get(), 0, SEEK_END) != 0) {
    return Status::Error(path + ": cannot seek: " + std::strerror(errno));
  }
  const long size = std::ftell(file.get());
  if (size < 0)
    return Status::Error(path +
                         ": cannot tell its size: " + std::strerror(errno));
  if (uint64_t(size) > kMaxTraceFileBytes) {
    return Status::Error(path + ": " + std::to_string(size) +
                         " bytes, more than the " +
                         std::to_string(kMaxTraceFileBytes) + "-byte limit");
  }
  std::rewind(file.get());
  Trace out;
  out.name = path;
  out.bytes.resize(size_t(size));
  if (size > 0 && std::fread(out.bytes.data(), 1, out.bytes.size(),
                             file.get()) != out.bytes.size()) {
    return Status::Error(path + ": read failed: " + std::strerror(errno));
  }
  if (Status s = ParseTrace(out.bytes, path, &out); !s.ok()) return s;
  *trace = std::move(out);
  return Status::Ok();
}

}  // namespace vpsim
