// The C entry points of vp.h. Each validates all of its arguments against the
// current state before it changes anything (GL: "the command causing the error
// is ignored").
#include "vpsim/vp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

#include "api/context.h"
#include "api/trace_recorder.h"
#include "chip_model/chip_config.h"

namespace vpsim {
namespace {

thread_local Context* current = nullptr;
// Errors of calls made with no current context.
thread_local VPenum orphan_error = VP_NO_ERROR;
thread_local std::string orphan_message;
thread_local std::string message_copy;
// The recorder of the current context, if it records: looked up once per
// vpMakeCurrent, not per call.
thread_local TraceRecorder* current_recorder = nullptr;

using trace::CallId;
using trace::PointerKind;

// One call's trace block: opened at the entry point, written when the entry
// point returns, whichever return it takes. Inert without a recorder.
class TraceCall {
 public:
  explicit TraceCall(CallId id) : r_(current_recorder) {
    if (r_ != nullptr) r_->Begin(id);
  }
  ~TraceCall() {
    if (r_ != nullptr) r_->End();
  }
  TraceCall(const TraceCall&) = delete;
  TraceCall& operator=(const TraceCall&) = delete;
  explicit operator bool() const { return r_ != nullptr; }
  TraceRecorder* operator->() const { return r_; }
  void ClientPointer(const void* p) {
    if (r_ != nullptr) r_->Pointer(p == nullptr ? PointerKind::kNull : PointerKind::kClient, 0);
  }
  // A pointer that is an offset into the buffer bound to its target when
  // `bound` is nonzero, client memory otherwise.
  void BufferPointer(const void* p, VPuint bound) {
    if (r_ == nullptr) return;
    if (bound != 0) {
      r_->Pointer(PointerKind::kOffset, reinterpret_cast<uintptr_t>(p));
    } else {
      ClientPointer(p);
    }
  }

 private:
  TraceRecorder* r_;
};

// Buffers larger than this are refused with VP_OUT_OF_MEMORY before any
// allocation is tried: the simulator's limit, not the host's.
constexpr VPsizeiptr kMaxBufferBytes = VPsizeiptr{1} << 32;

Context* Current(const char* call) {
  if (current == nullptr && orphan_error == VP_NO_ERROR) {
    orphan_error = VP_INVALID_OPERATION;
    orphan_message = std::string(call) + ": no current context";
  }
  return current;
}

void Error(Context* c, VPenum code, const std::string& message) {
  c->SetError(code, message);
}

std::string Hex(VPenum e) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04X", e);
  return text;
}

// A number for a message: integers without a fraction, NaN as "nan".
std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// vpPrecisionf and vpPrecisioni: both take either pname; `call` names the one
// the client made. The value is checked as given (a float VP_VERTEX_BITS must
// be an integer: converting NaN or 1e20 to int is undefined, and 8.5 would
// be silently truncated).
void SetPrecision(Context* c, const char* call, VPenum pname, double value) {
  if (pname == VP_SCREEN_TOLERANCE) {
    // Below 2^-16 px the tolerance needs more than 32 bits on any screen.
    if (!(value >= 1.0 / 65536.0) || !std::isfinite(value)) {
      return Error(c, VP_INVALID_VALUE, std::string(call) + ": VP_SCREEN_TOLERANCE " +
                                            Number(value) +
                                            " (must be a finite >= 2^-16 px)");
    }
    c->precision.tolerance_px = value;
    return;
  }
  if (pname == VP_VERTEX_BITS) {
    if (!(value == 0 || (value >= 2 && value <= 32)) || value != std::floor(value)) {
      return Error(c, VP_INVALID_VALUE, std::string(call) + ": VP_VERTEX_BITS " +
                                            Number(value) +
                                            " (0 = planned, or an integer 2..32)");
    }
    c->precision.fixed_bits = int(value);
    return;
  }
  if (pname == VP_SPATIAL_COHERENCE) {
    if (value != 0 && value != 1) {
      return Error(c, VP_INVALID_VALUE, std::string(call) + ": VP_SPATIAL_COHERENCE " +
                                            Number(value) + " (must be 0 or 1)");
    }
    c->precision.spatial_coherence = value == 1;
    return;
  }
  if (pname == VP_NODE_CULLING) {
    const double all =
        VP_NODE_CULL_FRUSTUM | VP_NODE_CULL_BACK_FACE | VP_NODE_CULL_EVEN_IF_COSTLIER;
    if (!(value >= 0 && value <= all) || value != std::floor(value)) {
      return Error(c, VP_INVALID_VALUE,
                   std::string(call) + ": VP_NODE_CULLING " + Number(value) +
                       " (a mask of VP_NODE_CULL_FRUSTUM 0x1, VP_NODE_CULL_BACK_FACE 0x2 "
                       "and VP_NODE_CULL_EVEN_IF_COSTLIER 0x4)");
    }
    c->node_culling = VPint(value);
    return;
  }
  if (pname == VP_COLOR_BITS) {
    if (!(value >= 1 && value <= 16) || value != std::floor(value)) {
      return Error(c, VP_INVALID_VALUE, std::string(call) + ": VP_COLOR_BITS " + Number(value) +
                                            " (an integer 1..16)");
    }
    c->colour_bits = int(value);
    return;
  }
  if (pname == VP_TEMPORAL_COHERENCE) {
    if (value != 0 && value != 1) {
      return Error(c, VP_INVALID_VALUE, std::string(call) + ": VP_TEMPORAL_COHERENCE " +
                                            Number(value) + " (must be 0 or 1)");
    }
    c->precision.temporal_coherence = value == 1;
    return;
  }
  Error(c, VP_INVALID_ENUM, std::string(call) + ": pname " + Hex(pname));
}

template <typename T>
Matrix4 ToMatrix(const T* m) {
  Matrix4 out;
  for (int i = 0; i < 16; ++i) out[i] = double(m[i]);
  return out;
}

bool AllFinite(const Matrix4& m) {
  for (double v : m) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

BufferObject* Bound(Context* c, VPenum target) {
  const VPuint id = target == VP_ARRAY_BUFFER ? c->array_buffer : c->element_buffer;
  if (id == 0) return nullptr;
  auto it = c->buffers.find(id);
  return it == c->buffers.end() ? nullptr : it->second.get();
}

VertexArrayState* ClientArray(Context* c, VPenum array) {
  return array == VP_VERTEX_ARRAY   ? &c->vertex_array
         : array == VP_NORMAL_ARRAY ? &c->normal_array
         : array == VP_COLOR_ARRAY  ? &c->color_array
                                    : nullptr;
}

bool ValidBufferTarget(VPenum target) {
  return target == VP_ARRAY_BUFFER || target == VP_ELEMENT_ARRAY_BUFFER;
}

// The resolved source of vertex positions for a draw.
struct PositionSource {
  const float* base = nullptr;
  size_t stride_floats = 3;
  size_t available = SIZE_MAX;  // vertices in the buffer; unknown for client memory
  const BoundingCube* cube = nullptr;
};

bool ResolvePositions(Context* c, const char* call, PositionSource* out) {
  const VertexArrayState& va = c->vertex_array;
  if (!va.enabled) {
    Error(c, VP_INVALID_OPERATION, std::string(call) + ": VP_VERTEX_ARRAY is not enabled");
    return false;
  }
  const size_t stride_bytes = va.stride == 0 ? 12 : size_t(va.stride);
  out->stride_floats = stride_bytes / 4;
  if (va.buffer == 0) {
    if (va.pointer == nullptr) {
      Error(c, VP_INVALID_OPERATION, std::string(call) + ": vertex pointer is null");
      return false;
    }
    out->base = static_cast<const float*>(va.pointer);
    out->available = c->client_vertex_limit;
    return true;
  }
  auto it = c->buffers.find(va.buffer);
  if (it == c->buffers.end()) {
    Error(c, VP_INVALID_OPERATION, std::string(call) + ": vertex buffer " +
                                       std::to_string(va.buffer) + " was deleted");
    return false;
  }
  BufferObject& buffer = *it->second;
  const size_t offset = reinterpret_cast<size_t>(va.pointer);
  if (offset % 4 != 0 || offset > buffer.data.size()) {
    Error(c, VP_INVALID_OPERATION, std::string(call) + ": vertex pointer offset " +
                                       std::to_string(offset) +
                                       " is outside the buffer or unaligned");
    return false;
  }
  const size_t bytes = buffer.data.size() - offset;
  out->available = bytes < 12 ? 0 : (bytes - 12) / stride_bytes + 1;
  out->base = reinterpret_cast<const float*>(buffer.data.data() + offset);
  if (buffer.usage == VP_STATIC_DRAW && out->available > 0) {
    for (const BufferObject::CachedCube& cached : buffer.cubes) {
      if (cached.offset == offset && cached.stride == stride_bytes) {
        out->cube = &cached.cube;
        return true;
      }
    }
    BoundingCube cube;
    if (ComputeBoundingCube(out->base, out->stride_floats, out->available, &cube).ok()) {
      buffer.cubes.push_back({offset, stride_bytes, cube, nullptr});
      out->cube = &buffer.cubes.back().cube;
    }
  }
  return true;
}

// Index i of an array of 1-, 2- or 4-byte little-endian indices.
inline uint32_t ReadIndex(const uint8_t* bytes, size_t index_size, size_t i) {
  if (index_size == 1) return bytes[i];
  if (index_size == 2) {
    uint16_t v;
    std::memcpy(&v, bytes + 2 * i, 2);
    return v;
  }
  uint32_t v;
  std::memcpy(&v, bytes + 4 * i, 4);
  return v;
}

DrawCall BaseCall(Context* c, const PositionSource& source) {
  DrawCall call;
  std::memcpy(call.projection, c->projection.top().data(), sizeof call.projection);
  std::memcpy(call.modelview, c->modelview.top().data(), sizeof call.modelview);
  call.viewport = c->viewport;
  call.positions = source.base;
  call.stride_floats = source.stride_floats;
  call.static_cube = source.cube;
  call.policy = c->precision;
  call.culling = c->culling_policy();
  call.lighting = &c->lighting;
  std::copy(c->current_normal, c->current_normal + 3, call.current_normal);
  std::copy(c->current_color, c->current_color + 4, call.current_color);
  call.colour_bits = c->colour_bits;
  return call;
}

// The enabled normal and colour arrays of a draw that reads vertices
// [0, vertices) of them: client memory or a buffer (checked to hold them).
// *normals / *colors: the arrays' bases (null: disabled), for the trace.
bool ResolveAttributes(Context* c, const char* call, size_t vertices, DrawCall* out) {
  struct Slot {
    VertexArrayState* array;
    const char* name;
    const float** base;
    size_t* stride;
  };
  const Slot slots[] = {
      {&c->normal_array, "normal", &out->normals, &out->normal_stride_floats},
      {&c->color_array, "colour", &out->colors, &out->color_stride_floats}};
  for (const Slot& slot : slots) {
    const VertexArrayState& a = *slot.array;
    *slot.base = nullptr;
    if (!a.enabled) continue;
    const size_t element = 4 * size_t(a.size);
    const size_t stride = a.stride == 0 ? element : size_t(a.stride);
    *slot.stride = stride / 4;
    if (a.buffer == 0) {
      if (a.pointer == nullptr) {
        Error(c, VP_INVALID_OPERATION, std::string(call) + ": " + slot.name + " pointer is null");
        return false;
      }
      *slot.base = static_cast<const float*>(a.pointer);
      continue;
    }
    auto it = c->buffers.find(a.buffer);
    if (it == c->buffers.end() || it->second == nullptr) {
      Error(c, VP_INVALID_OPERATION, std::string(call) + ": " + slot.name + " buffer " +
                                         std::to_string(a.buffer) + " was deleted");
      return false;
    }
    const std::vector<uint8_t>& data = it->second->data;
    const size_t offset = reinterpret_cast<size_t>(a.pointer);
    const size_t available =
        offset % 4 != 0 || offset > data.size() || data.size() - offset < element
            ? 0
            : (data.size() - offset - element) / stride + 1;
    if (vertices > available) {
      Error(c, VP_INVALID_OPERATION, std::string(call) + ": " + slot.name + " array holds " +
                                         std::to_string(available) + " of the " +
                                         std::to_string(vertices) + " vertices drawn");
      return false;
    }
    *slot.base = reinterpret_cast<const float*>(data.data() + offset);
  }
  out->color_size = c->color_array.size;
  return true;
}

// The client-memory normals and colours a draw read, into the trace.
void TraceAttributes(TraceRecorder* r, Context* c, const DrawCall& call, size_t first,
                     size_t count) {
  if (r == nullptr) return;
  if (call.normals != nullptr && c->normal_array.buffer == 0) {
    r->ArraySection(trace::Section::kNormals, call.normals, call.normal_stride_floats, 3, 3,
                    first, count);
  }
  if (call.colors != nullptr && c->color_array.buffer == 0) {
    r->ArraySection(trace::Section::kColors, call.colors, call.color_stride_floats,
                    call.color_size, 4, first, count);
  }
}

}  // namespace

void SetClientVertexLimit(size_t vertices) {
  if (current != nullptr) current->client_vertex_limit = vertices;
}

void SetVertexPlanRecording(bool on) {
  if (current != nullptr) current->record_vertex_plans = on;
}

const std::vector<DrawVertexPlan>* LastFrameVertexPlans() {
  return current != nullptr ? &current->last_frame_vertex_plans() : nullptr;
}

}  // namespace vpsim

using namespace vpsim;

extern "C" {

VPcontext* vpCreateContext(void) {
  try {
    Context* c = new Context(ChipConfig());
    StartRequestedTrace(c, c->driver().chip().config().name);
    return reinterpret_cast<VPcontext*>(c);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}

VPcontext* vpCreateContextFromConfig(const char* config_path, char* error,
                                     size_t error_size) {
  auto fail = [&](const std::string& message) -> VPcontext* {
    if (error != nullptr && error_size > 0) {
      std::snprintf(error, error_size, "%s", message.c_str());
    }
    return nullptr;
  };
  if (config_path == nullptr) return fail("vpCreateContextFromConfig: config_path is null");
  ChipConfig config;
  if (Status s = LoadChipConfig(config_path, &config); !s.ok()) return fail(s.message());
  try {
    Context* c = new Context(config);
    StartRequestedTrace(c, config.name);
    return reinterpret_cast<VPcontext*>(c);
  } catch (const std::bad_alloc&) {
    return fail("vpCreateContextFromConfig: out of memory");
  }
}

void vpMakeCurrent(VPcontext* context) {
  current = reinterpret_cast<Context*>(context);
  current_recorder = context == nullptr ? nullptr : RecorderOf(context);
}

void vpDestroyContext(VPcontext* context) {
  Context* c = reinterpret_cast<Context*>(context);
  if (current == c) {
    current = nullptr;
    current_recorder = nullptr;
  }
  // Closing writes the trace's end block; a write error has no caller to go
  // to here but `vpsim record`, which asks TakeRecordNextContextStatus.
  if (c != nullptr) DetachRecorder(c);
  delete c;
}

void vpStartTrace(const char* path) {
  Context* c = Current("vpStartTrace");
  if (!c) return;
  if (path == nullptr) return Error(c, VP_INVALID_VALUE, "vpStartTrace: path is null");
  if (RecorderOf(c) != nullptr) {
    return Error(c, VP_INVALID_OPERATION, "vpStartTrace: the context already records a trace");
  }
  Status status;
  std::unique_ptr<TraceRecorder> recorder =
      TraceRecorder::Open(path, c->driver().chip().config().name, &status);
  if (recorder == nullptr) {
    return Error(c, VP_INVALID_OPERATION, "vpStartTrace: " + status.message());
  }
  current_recorder = recorder.get();
  AttachRecorder(c, std::move(recorder));
}

void vpStopTrace(void) {
  Context* c = Current("vpStopTrace");
  if (!c) return;
  std::unique_ptr<TraceRecorder> recorder = DetachRecorder(c);
  current_recorder = nullptr;
  if (recorder == nullptr) {
    return Error(c, VP_INVALID_OPERATION, "vpStopTrace: the context records no trace");
  }
  if (Status s = recorder->Close(); !s.ok()) {
    Error(c, VP_INVALID_OPERATION, "vpStopTrace: " + s.message());
  }
}

VPenum vpGetError(void) {
  TraceCall t(CallId::kGetError);
  if (t) {
    const VPenum e = current->TakeError();
    t->U32(e);
    return e;
  }
  if (current == nullptr) {
    const VPenum e = orphan_error;
    orphan_error = VP_NO_ERROR;
    orphan_message.clear();
    return e;
  }
  return current->TakeError();
}

const char* vpGetErrorMessage(void) {
  TraceCall t(CallId::kGetErrorMessage);
  message_copy = current == nullptr ? orphan_message : current->error_message();
  return message_copy.c_str();
}

// ------------------------------------------------------------- matrices --

void vpMatrixMode(VPenum mode) {
  Context* c = Current("vpMatrixMode");
  if (!c) return;
  TraceCall t(CallId::kMatrixMode);
  if (t) t->U32(mode);
  if (mode != VP_MODELVIEW && mode != VP_PROJECTION) {
    return Error(c, VP_INVALID_ENUM, "vpMatrixMode: mode " + Hex(mode));
  }
  c->matrix_mode = mode;
}

void vpLoadIdentity(void) {
  Context* c = Current("vpLoadIdentity");
  if (!c) return;
  TraceCall t(CallId::kLoadIdentity);
  c->current_stack().top() = IdentityMatrix();
}

static void LoadMatrix(const char* call, const Matrix4& m, bool mult) {
  Context* c = Current(call);
  if (!c) return;
  if (!AllFinite(m)) {
    return Error(c, VP_INVALID_VALUE, std::string(call) + ": matrix has a non-finite entry");
  }
  if (!mult) {
    c->current_stack().top() = m;
    return;
  }
  // Right-multiplication (GL's rule). Finite factors can still overflow; an
  // infinite matrix would reach the chip, which CHECKs its transform.
  const Matrix4 product = Multiply(c->current_stack().top(), m);
  if (!AllFinite(product)) {
    return Error(c, VP_INVALID_VALUE,
                 std::string(call) + ": the product with the current matrix overflows");
  }
  c->current_stack().top() = product;
}

void vpLoadMatrixf(const VPfloat* m) {
  TraceCall t(CallId::kLoadMatrixf);
  if (t) {
    t.ClientPointer(m);
    if (m != nullptr) t->Section(trace::Section::kData, m, 64);
  }
  if (m == nullptr) {
    if (Context* c = Current("vpLoadMatrixf")) Error(c, VP_INVALID_VALUE, "vpLoadMatrixf: m is null");
    return;
  }
  LoadMatrix("vpLoadMatrixf", ToMatrix(m), false);
}
void vpLoadMatrixd(const VPdouble* m) {
  TraceCall t(CallId::kLoadMatrixd);
  if (t) {
    t.ClientPointer(m);
    if (m != nullptr) t->Section(trace::Section::kData, m, 128);
  }
  if (m == nullptr) {
    if (Context* c = Current("vpLoadMatrixd")) Error(c, VP_INVALID_VALUE, "vpLoadMatrixd: m is null");
    return;
  }
  LoadMatrix("vpLoadMatrixd", ToMatrix(m), false);
}
void vpMultMatrixf(const VPfloat* m) {
  TraceCall t(CallId::kMultMatrixf);
  if (t) {
    t.ClientPointer(m);
    if (m != nullptr) t->Section(trace::Section::kData, m, 64);
  }
  if (m == nullptr) {
    if (Context* c = Current("vpMultMatrixf")) Error(c, VP_INVALID_VALUE, "vpMultMatrixf: m is null");
    return;
  }
  LoadMatrix("vpMultMatrixf", ToMatrix(m), true);
}
void vpMultMatrixd(const VPdouble* m) {
  TraceCall t(CallId::kMultMatrixd);
  if (t) {
    t.ClientPointer(m);
    if (m != nullptr) t->Section(trace::Section::kData, m, 128);
  }
  if (m == nullptr) {
    if (Context* c = Current("vpMultMatrixd")) Error(c, VP_INVALID_VALUE, "vpMultMatrixd: m is null");
    return;
  }
  LoadMatrix("vpMultMatrixd", ToMatrix(m), true);
}

void vpPushMatrix(void) {
  Context* c = Current("vpPushMatrix");
  if (!c) return;
  TraceCall t(CallId::kPushMatrix);
  if (!c->current_stack().Push()) {
    Error(c, VP_STACK_OVERFLOW, "vpPushMatrix: stack full at depth " +
                                    std::to_string(c->current_stack().max_depth()));
  }
}

void vpPopMatrix(void) {
  Context* c = Current("vpPopMatrix");
  if (!c) return;
  TraceCall t(CallId::kPopMatrix);
  if (!c->current_stack().Pop()) {
    Error(c, VP_STACK_UNDERFLOW, "vpPopMatrix: only one matrix on the stack");
  }
}

static void Transformd(const char* call, const Matrix4& m) {
  LoadMatrix(call, m, true);
}

void vpTranslatef(VPfloat x, VPfloat y, VPfloat z) {
  TraceCall t(CallId::kTranslatef);
  if (t) {
    t->F32(x);
    t->F32(y);
    t->F32(z);
  }
  Transformd("vpTranslatef", TranslationMatrix(x, y, z));
}
void vpTranslated(VPdouble x, VPdouble y, VPdouble z) {
  TraceCall t(CallId::kTranslated);
  if (t) {
    t->F64(x);
    t->F64(y);
    t->F64(z);
  }
  Transformd("vpTranslated", TranslationMatrix(x, y, z));
}
void vpRotatef(VPfloat angle, VPfloat x, VPfloat y, VPfloat z) {
  TraceCall t(CallId::kRotatef);
  if (t) {
    t->F32(angle);
    t->F32(x);
    t->F32(y);
    t->F32(z);
  }
  Transformd("vpRotatef", RotationMatrix(angle, x, y, z));
}
void vpRotated(VPdouble angle, VPdouble x, VPdouble y, VPdouble z) {
  TraceCall t(CallId::kRotated);
  if (t) {
    t->F64(angle);
    t->F64(x);
    t->F64(y);
    t->F64(z);
  }
  Transformd("vpRotated", RotationMatrix(angle, x, y, z));
}
void vpScalef(VPfloat x, VPfloat y, VPfloat z) {
  TraceCall t(CallId::kScalef);
  if (t) {
    t->F32(x);
    t->F32(y);
    t->F32(z);
  }
  Transformd("vpScalef", ScaleMatrix(x, y, z));
}
void vpScaled(VPdouble x, VPdouble y, VPdouble z) {
  TraceCall t(CallId::kScaled);
  if (t) {
    t->F64(x);
    t->F64(y);
    t->F64(z);
  }
  Transformd("vpScaled", ScaleMatrix(x, y, z));
}

void vpFrustum(VPdouble l, VPdouble r, VPdouble b, VPdouble t, VPdouble n,
               VPdouble f) {
  Context* c = Current("vpFrustum");
  if (!c) return;
  // `t` is the top plane here.
  TraceCall tc(CallId::kFrustum);
  if (tc) {
    for (double v : {l, r, b, t, n, f}) tc->F64(v);
  }
  // GL: near or far <= 0, left == right, bottom == top or near == far.
  if (!(n > 0) || !(f > 0) || l == r || b == t || n == f) {
    return Error(c, VP_INVALID_VALUE,
                 "vpFrustum: needs near > 0, far > 0, near != far, left != right, "
                 "bottom != top");
  }
  LoadMatrix("vpFrustum", FrustumMatrix(l, r, b, t, n, f), true);
}

void vpOrtho(VPdouble l, VPdouble r, VPdouble b, VPdouble t, VPdouble n,
             VPdouble f) {
  Context* c = Current("vpOrtho");
  if (!c) return;
  // `t` is the top plane here.
  TraceCall tc(CallId::kOrtho);
  if (tc) {
    for (double v : {l, r, b, t, n, f}) tc->F64(v);
  }
  if (l == r || b == t || n == f) {
    return Error(c, VP_INVALID_VALUE,
                 "vpOrtho: left == right, bottom == top or near == far");
  }
  LoadMatrix("vpOrtho", OrthoMatrix(l, r, b, t, n, f), true);
}

void vpViewport(VPint x, VPint y, VPsizei width, VPsizei height) {
  Context* c = Current("vpViewport");
  if (!c) return;
  TraceCall t(CallId::kViewport);
  if (t) {
    t->I32(x);
    t->I32(y);
    t->I32(width);
    t->I32(height);
  }
  if (width <= 0 || height <= 0 || width > VP_MAX_VIEWPORT_DIM ||
      height > VP_MAX_VIEWPORT_DIM) {
    return Error(c, VP_INVALID_VALUE,
                 "vpViewport: width " + std::to_string(width) + ", height " +
                     std::to_string(height) + " outside [1, " +
                     std::to_string(VP_MAX_VIEWPORT_DIM) + "]");
  }
  // Not std::abs: abs(INT_MIN) is undefined (in practice negative, and passed).
  if (x < -VP_MAX_VIEWPORT_DIM || x > VP_MAX_VIEWPORT_DIM || y < -VP_MAX_VIEWPORT_DIM ||
      y > VP_MAX_VIEWPORT_DIM) {
    return Error(c, VP_INVALID_VALUE, "vpViewport: x or y beyond +-" +
                                          std::to_string(VP_MAX_VIEWPORT_DIM));
  }
  c->viewport.x = x;
  c->viewport.y = y;
  c->viewport.width = width;
  c->viewport.height = height;
}

void vpDepthRange(VPdouble n, VPdouble f) {
  Context* c = Current("vpDepthRange");
  if (!c) return;
  TraceCall t(CallId::kDepthRange);
  if (t) {
    t->F64(n);
    t->F64(f);
  }
  const bool near_ok = n >= 0 && n <= 1;
  if (!near_ok || !(f >= 0 && f <= 1)) {
    return Error(c, VP_INVALID_VALUE,
                 std::string("vpDepthRange: ") +
                     (near_ok ? "far_val " + Number(f) : "near_val " + Number(n)) +
                     " outside [0, 1]");
  }
  c->viewport.depth_near = n;
  c->viewport.depth_far = f;
}

// --------------------------------------------------- arrays and buffers --

void vpEnableClientState(VPenum array) {
  Context* c = Current("vpEnableClientState");
  if (!c) return;
  TraceCall t(CallId::kEnableClientState);
  if (t) t->U32(array);
  VertexArrayState* a = ClientArray(c, array);
  if (a == nullptr) {
    return Error(c, VP_INVALID_ENUM, "vpEnableClientState: array " + Hex(array));
  }
  a->enabled = true;
}

void vpDisableClientState(VPenum array) {
  Context* c = Current("vpDisableClientState");
  if (!c) return;
  TraceCall t(CallId::kDisableClientState);
  if (t) t->U32(array);
  VertexArrayState* a = ClientArray(c, array);
  if (a == nullptr) {
    return Error(c, VP_INVALID_ENUM, "vpDisableClientState: array " + Hex(array));
  }
  a->enabled = false;
}

void vpVertexPointer(VPint size, VPenum type, VPsizei stride, const void* pointer) {
  Context* c = Current("vpVertexPointer");
  if (!c) return;
  TraceCall t(CallId::kVertexPointer);
  if (t) {
    t->I32(size);
    t->U32(type);
    t->I32(stride);
    t.BufferPointer(pointer, c->array_buffer);
  }
  if (type != VP_FLOAT) {
    return Error(c, VP_INVALID_ENUM, "vpVertexPointer: type " + Hex(type) +
                                         " (only VP_FLOAT)");
  }
  if (size != 3) {
    return Error(c, VP_INVALID_VALUE, "vpVertexPointer: size " +
                                          std::to_string(size) + " (only 3)");
  }
  if (stride < 0 || stride % 4 != 0 || (stride != 0 && stride < 12)) {
    return Error(c, VP_INVALID_VALUE, "vpVertexPointer: stride " +
                                          std::to_string(stride) +
                                          " (0 or a multiple of 4 >= 12)");
  }
  c->vertex_array.size = size;
  c->vertex_array.type = type;
  c->vertex_array.stride = stride;
  c->vertex_array.pointer = pointer;
  c->vertex_array.buffer = c->array_buffer;
}

void vpGenBuffers(VPsizei n, VPuint* buffers) {
  Context* c = Current("vpGenBuffers");
  if (!c) return;
  TraceCall t(CallId::kGenBuffers);
  if (t) {
    t->I32(n);
    t.ClientPointer(buffers);
  }
  if (n < 0) return Error(c, VP_INVALID_VALUE, "vpGenBuffers: n < 0");
  if (n > 0 && buffers == nullptr) {
    return Error(c, VP_INVALID_VALUE, "vpGenBuffers: buffers is null");
  }
  try {
    std::vector<VPuint> ids;
    for (VPsizei i = 0; i < n; ++i) {
      VPuint id = c->next_buffer;
      while (c->buffers.count(id) != 0 || id == 0) ++id;
      ids.push_back(id);
      c->buffers[id] = nullptr;  // reserved, created on first bind
      c->next_buffer = id + 1;
    }
    std::memcpy(buffers, ids.data(), ids.size() * sizeof(VPuint));
  } catch (const std::bad_alloc&) {
    Error(c, VP_OUT_OF_MEMORY, "vpGenBuffers: out of memory");
  }
}

void vpDeleteBuffers(VPsizei n, const VPuint* buffers) {
  Context* c = Current("vpDeleteBuffers");
  if (!c) return;
  TraceCall t(CallId::kDeleteBuffers);
  if (t) {
    t->I32(n);
    t.ClientPointer(buffers);
    // The names are read only when the call is valid (it checks n and the
    // pointer before it reads).
    if (n > 0 && buffers != nullptr) {
      t->Section(trace::Section::kData, buffers, size_t(n) * sizeof(VPuint));
    }
  }
  if (n < 0) return Error(c, VP_INVALID_VALUE, "vpDeleteBuffers: n < 0");
  if (n > 0 && buffers == nullptr) {
    return Error(c, VP_INVALID_VALUE, "vpDeleteBuffers: buffers is null");
  }
  for (VPsizei i = 0; i < n; ++i) {
    const VPuint id = buffers[i];
    if (id == 0) continue;  // GL: silently ignores 0 and unused names
    c->buffers.erase(id);
    if (c->array_buffer == id) c->array_buffer = 0;
    if (c->element_buffer == id) c->element_buffer = 0;
    // GL 2.1 §2.9: every binding to a deleted buffer is reset, the vertex
    // array's too, so a buffer later made under the same name is not drawn
    // from. The pointer was an offset into the buffer; it is cleared so that a
    // draw is VP_INVALID_OPERATION instead of a read at address `offset`.
    for (VertexArrayState* a : {&c->vertex_array, &c->normal_array, &c->color_array}) {
      if (a->buffer == id) {
        a->buffer = 0;
        a->pointer = nullptr;
      }
    }
  }
}

void vpBindBuffer(VPenum target, VPuint buffer) {
  Context* c = Current("vpBindBuffer");
  if (!c) return;
  TraceCall t(CallId::kBindBuffer);
  if (t) {
    t->U32(target);
    t->U32(buffer);
  }
  if (!ValidBufferTarget(target)) {
    return Error(c, VP_INVALID_ENUM, "vpBindBuffer: target " + Hex(target));
  }
  if (buffer != 0) {
    try {
      std::unique_ptr<BufferObject>& slot = c->buffers[buffer];
      if (!slot) slot = std::make_unique<BufferObject>();
    } catch (const std::bad_alloc&) {
      return Error(c, VP_OUT_OF_MEMORY, "vpBindBuffer: out of memory");
    }
  }
  (target == VP_ARRAY_BUFFER ? c->array_buffer : c->element_buffer) = buffer;
}

void vpBufferData(VPenum target, VPsizeiptr size, const void* data, VPenum usage) {
  Context* c = Current("vpBufferData");
  if (!c) return;
  TraceCall t(CallId::kBufferData);
  if (t) {
    t->U32(target);
    t->I64(size);
    t.ClientPointer(data);
    t->U32(usage);
  }
  if (!ValidBufferTarget(target)) {
    return Error(c, VP_INVALID_ENUM, "vpBufferData: target " + Hex(target));
  }
  if (usage != VP_STATIC_DRAW && usage != VP_DYNAMIC_DRAW && usage != VP_STREAM_DRAW) {
    return Error(c, VP_INVALID_ENUM, "vpBufferData: usage " + Hex(usage));
  }
  if (size < 0) return Error(c, VP_INVALID_VALUE, "vpBufferData: size < 0");
  BufferObject* buffer = Bound(c, target);
  if (buffer == nullptr) {
    return Error(c, VP_INVALID_OPERATION, "vpBufferData: no buffer bound to the target");
  }
  if (size > kMaxBufferBytes) {
    return Error(c, VP_OUT_OF_MEMORY, "vpBufferData: size " + std::to_string(size) +
                                          " exceeds the " +
                                          std::to_string(kMaxBufferBytes) +
                                          "-byte buffer limit");
  }
  try {
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    if (data != nullptr && size > 0) {
      if (t) t->Section(trace::Section::kData, data, size_t(size));
      std::memcpy(bytes.data(), data, size_t(size));
    }
    buffer->data = std::move(bytes);
  } catch (const std::bad_alloc&) {
    return Error(c, VP_OUT_OF_MEMORY, "vpBufferData: out of memory");
  }
  buffer->usage = usage;
  buffer->cubes.clear();
  buffer->widened.clear();
  buffer->version = ++c->data_versions;
}

void vpBufferSubData(VPenum target, VPintptr offset, VPsizeiptr size, const void* data) {
  Context* c = Current("vpBufferSubData");
  if (!c) return;
  TraceCall t(CallId::kBufferSubData);
  if (t) {
    t->U32(target);
    t->I64(offset);
    t->I64(size);
    t.ClientPointer(data);
  }
  if (!ValidBufferTarget(target)) {
    return Error(c, VP_INVALID_ENUM, "vpBufferSubData: target " + Hex(target));
  }
  if (offset < 0 || size < 0) {
    return Error(c, VP_INVALID_VALUE, "vpBufferSubData: offset or size < 0");
  }
  BufferObject* buffer = Bound(c, target);
  if (buffer == nullptr) {
    return Error(c, VP_INVALID_OPERATION, "vpBufferSubData: no buffer bound to the target");
  }
  if (size_t(offset) > buffer->data.size() ||
      size_t(size) > buffer->data.size() - size_t(offset)) {
    // The end in size_t: offset + size can overflow VPintptr (undefined).
    return Error(c, VP_INVALID_VALUE, "vpBufferSubData: range [" + std::to_string(offset) +
                                          ", " +
                                          std::to_string(size_t(offset) + size_t(size)) +
                                          ") beyond the buffer's " +
                                          std::to_string(buffer->data.size()) + " bytes");
  }
  if (size > 0 && data == nullptr) {
    return Error(c, VP_INVALID_VALUE, "vpBufferSubData: data is null");
  }
  if (size > 0) {
    if (t) t->Section(trace::Section::kData, data, size_t(size));
    std::memcpy(buffer->data.data() + offset, data, size_t(size));
  }
  buffer->cubes.clear();
  buffer->widened.clear();
  buffer->version = ++c->data_versions;
}

VPboolean vpIsBuffer(VPuint buffer) {
  Context* c = Current("vpIsBuffer");
  if (!c) return VP_FALSE;
  TraceCall t(CallId::kIsBuffer);
  auto it = c->buffers.find(buffer);
  const VPboolean result = it != c->buffers.end() && it->second != nullptr ? VP_TRUE : VP_FALSE;
  if (t) {
    t->U32(buffer);
    t->U32(result);
  }
  return result;
}

// --------------------------------------------------------------- draws --

void vpDrawArrays(VPenum mode, VPint first, VPsizei count) {
  Context* c = Current("vpDrawArrays");
  if (!c) return;
  TraceCall t(CallId::kDrawArrays);
  if (t) {
    t->U32(mode);
    t->I32(first);
    t->I32(count);
  }
  if (mode != VP_TRIANGLES) {
    return Error(c, VP_INVALID_ENUM, "vpDrawArrays: mode " + Hex(mode) + " (only VP_TRIANGLES)");
  }
  if (first < 0 || count < 0) {
    return Error(c, VP_INVALID_VALUE, "vpDrawArrays: first or count < 0");
  }
  PositionSource source;
  if (!ResolvePositions(c, "vpDrawArrays", &source)) return;
  if (size_t(first) + size_t(count) > source.available) {
    return Error(c, VP_INVALID_OPERATION,
                 "vpDrawArrays: vertices [" + std::to_string(first) + ", " +
                     std::to_string(size_t(first) + size_t(count)) +
                     ") beyond the buffer's " + std::to_string(source.available));
  }
  // Client memory is gone at replay: the vertices the draw reads go along.
  if (t && c->vertex_array.buffer == 0) {
    t->VertexSection(source.base, source.stride_floats, size_t(first), size_t(count));
  }
  DrawCall call = BaseCall(c, source);
  if (!ResolveAttributes(c, "vpDrawArrays", size_t(first) + size_t(count), &call)) return;
  if (t) TraceAttributes(current_recorder, c, call, size_t(first), size_t(count));
  call.positions = source.base + size_t(first) * source.stride_floats;
  if (call.normals != nullptr) call.normals += size_t(first) * call.normal_stride_floats;
  if (call.colors != nullptr) call.colors += size_t(first) * call.color_stride_floats;
  call.vertex_count = size_t(count);
  c->Draw(call, uint32_t(first), "vpDrawArrays");
}

void vpDrawElements(VPenum mode, VPsizei count, VPenum type, const void* indices) {
  Context* c = Current("vpDrawElements");
  if (!c) return;
  TraceCall t(CallId::kDrawElements);
  if (t) {
    t->U32(mode);
    t->I32(count);
    t->U32(type);
    t.BufferPointer(indices, c->element_buffer);
  }
  if (mode != VP_TRIANGLES) {
    return Error(c, VP_INVALID_ENUM, "vpDrawElements: mode " + Hex(mode) + " (only VP_TRIANGLES)");
  }
  if (type != VP_UNSIGNED_BYTE && type != VP_UNSIGNED_SHORT && type != VP_UNSIGNED_INT) {
    return Error(c, VP_INVALID_ENUM, "vpDrawElements: type " + Hex(type));
  }
  if (count < 0) return Error(c, VP_INVALID_VALUE, "vpDrawElements: count < 0");
  const size_t index_size = type == VP_UNSIGNED_BYTE ? 1 : type == VP_UNSIGNED_SHORT ? 2 : 4;
  const uint8_t* index_bytes = static_cast<const uint8_t*>(indices);
  if (c->element_buffer != 0) {
    BufferObject* buffer = Bound(c, VP_ELEMENT_ARRAY_BUFFER);
    const size_t offset = reinterpret_cast<size_t>(indices);
    if (buffer == nullptr || offset > buffer->data.size() ||
        size_t(count) * index_size > buffer->data.size() - offset) {
      return Error(c, VP_INVALID_OPERATION,
                   "vpDrawElements: indices beyond the element buffer");
    }
    index_bytes = buffer->data.data() + offset;
  } else if (indices == nullptr && count > 0) {
    return Error(c, VP_INVALID_OPERATION, "vpDrawElements: indices is null");
  }
  PositionSource source;
  if (!ResolvePositions(c, "vpDrawElements", &source)) return;
  DrawCall call = BaseCall(c, source);
  std::vector<uint32_t> widened;
  uint32_t largest = 0;
  BufferObject* element = c->element_buffer != 0 ? Bound(c, VP_ELEMENT_ARRAY_BUFFER) : nullptr;
  if (element != nullptr && element->usage == VP_STATIC_DRAW && count > 0) {
    const size_t offset = reinterpret_cast<size_t>(indices);
    if (offset % index_size != 0) {
      return Error(c, VP_INVALID_OPERATION, "vpDrawElements: offset " +
                                                std::to_string(offset) +
                                                " is not a multiple of the index size");
    }
    if (c->element_buffer >= (VPuint{1} << 30)) {
      return Error(c, VP_OUT_OF_MEMORY, "vpDrawElements: element buffer name " +
                                            std::to_string(c->element_buffer) +
                                            " beyond the chip's resident buffer ids");
    }
    BufferObject::WidenedIndices* w = nullptr;
    for (auto& candidate : element->widened) {
      if (candidate.type == type) w = &candidate;
    }
    if (w == nullptr) {
      try {
        BufferObject::WidenedIndices fresh;
        fresh.type = type;
        const size_t n = element->data.size() / index_size;
        fresh.values.resize(n);
        uint32_t max_all = 0;
        for (size_t i = 0; i < n; ++i) {
          fresh.values[i] = ReadIndex(element->data.data(), index_size, i);
          max_all = std::max(max_all, fresh.values[i]);
        }
        const VPuint type_code = index_size == 1 ? 1 : index_size == 2 ? 2 : 3;
        fresh.resident.buffer_id = (c->element_buffer << 2) | type_code;
        fresh.resident.version = element->version;
        fresh.resident.count = n;
        fresh.resident.max_index = max_all;
        element->widened.push_back(std::move(fresh));
      } catch (const std::bad_alloc&) {
        return Error(c, VP_OUT_OF_MEMORY, "vpDrawElements: out of memory");
      }
      w = &element->widened.back();
      w->resident.indices = w->values.data();
    }
    const size_t first = offset / index_size;
    const BufferObject::WidenedIndices::Range* range = nullptr;
    for (const auto& r : w->ranges) {
      if (r.first == first && r.count == size_t(count)) range = &r;
    }
    if (range == nullptr) {
      uint32_t lo = UINT32_MAX, hi = 0;
      for (size_t i = first; i < first + size_t(count); ++i) {
        lo = std::min(lo, w->values[i]);
        hi = std::max(hi, w->values[i]);
      }
      w->ranges.push_back({first, size_t(count), lo, hi});
      range = &w->ranges.back();
    }
    largest = range->max;
    call.resident = &w->resident;
    call.first_index = uint32_t(first);
    call.index_min = range->min;
    call.index_max = range->max;
    call.index_count = size_t(count);
  } else {
    try {
      widened.resize(size_t(count));
    } catch (const std::bad_alloc&) {
      return Error(c, VP_OUT_OF_MEMORY, "vpDrawElements: out of memory");
    }
    for (size_t i = 0; i < size_t(count); ++i) {
      widened[i] = ReadIndex(index_bytes, index_size, i);
      largest = std::max(largest, widened[i]);
    }
    call.indices = widened.data();
    call.index_count = widened.size();
  }
  // The indices have been read; with client vertices they go along even from
  // an element buffer, so that replay can check them against the vertices.
  const bool client_arrays =
      c->vertex_array.buffer == 0 || (c->normal_array.enabled && c->normal_array.buffer == 0) ||
      (c->color_array.enabled && c->color_array.buffer == 0);
  if (t && (c->element_buffer == 0 || client_arrays) && index_bytes != nullptr) {
    t->Section(trace::Section::kIndices, index_bytes, size_t(count) * index_size);
  }
  if (count > 0 && size_t(largest) >= source.available) {
    return Error(c, VP_INVALID_OPERATION,
                 "vpDrawElements: index " + std::to_string(largest) +
                     " beyond the vertex buffer's " + std::to_string(source.available) +
                     " vertices");
  }
  call.vertex_count = count > 0 ? size_t(largest) + 1 : 0;
  if (!ResolveAttributes(c, "vpDrawElements", call.vertex_count, &call)) return;
  if (t && c->vertex_array.buffer == 0) {
    t->VertexSection(source.base, source.stride_floats, 0, call.vertex_count);
  }
  if (t) TraceAttributes(current_recorder, c, call, 0, call.vertex_count);
  c->Draw(call, 0, "vpDrawElements");
}

// ------------------------------------------------------------ precision --

void vpHint(VPenum target, VPenum mode) {
  Context* c = Current("vpHint");
  if (!c) return;
  TraceCall t(CallId::kHint);
  if (t) {
    t->U32(target);
    t->U32(mode);
  }
  if (target == VP_FIDELITY_HINT) {
    if (mode == VP_APPROXIMATE_FIDELITY) return c->SetFidelity(Fidelity::kApproximate);
    if (mode == VP_CYCLE_FIDELITY) return c->SetFidelity(Fidelity::kCycle);
    return Error(c, VP_INVALID_ENUM,
                 "vpHint: VP_FIDELITY_HINT mode " + Hex(mode) +
                     " (expected VP_APPROXIMATE_FIDELITY or VP_CYCLE_FIDELITY)");
  }
  if (target == VP_OUTPUT_HINT) {
    if (mode == VP_FULL_OUTPUT) return c->SetTimingOnly(false);
    if (mode == VP_TIMING_ONLY) return c->SetTimingOnly(true);
    return Error(c, VP_INVALID_ENUM,
                 "vpHint: VP_OUTPUT_HINT mode " + Hex(mode) +
                     " (expected VP_FULL_OUTPUT or VP_TIMING_ONLY)");
  }
  if (target != VP_PRECISION_MODE) {
    return Error(c, VP_INVALID_ENUM, "vpHint: target " + Hex(target));
  }
  if (mode == VP_FLOAT32) {
    c->precision.mode = PrecisionMode::kFloat32;
  } else if (mode == VP_UNIFORM_FIXED) {
    c->precision.mode = PrecisionMode::kUniformFixed;
  } else if (mode == VP_VIEW_DEPENDENT) {
    c->precision.mode = PrecisionMode::kViewDependent;
  } else {
    Error(c, VP_INVALID_ENUM, "vpHint: precision mode " + Hex(mode));
  }
}

void vpPrecisionf(VPenum pname, VPfloat value) {
  Context* c = Current("vpPrecisionf");
  if (!c) return;
  TraceCall t(CallId::kPrecisionf);
  if (t) {
    t->U32(pname);
    t->F32(value);
  }
  SetPrecision(c, "vpPrecisionf", pname, value);
}

void vpPrecisioni(VPenum pname, VPint value) {
  Context* c = Current("vpPrecisioni");
  if (!c) return;
  TraceCall t(CallId::kPrecisioni);
  if (t) {
    t->U32(pname);
    t->I32(value);
  }
  SetPrecision(c, "vpPrecisioni", pname, value);
}

// -------------------------------------------------------------- culling --

void vpCullFace(VPenum mode) {
  Context* c = Current("vpCullFace");
  if (!c) return;
  TraceCall t(CallId::kCullFace);
  if (t) t->U32(mode);
  if (mode != VP_FRONT && mode != VP_BACK && mode != VP_FRONT_AND_BACK) {
    return Error(c, VP_INVALID_ENUM,
                 "vpCullFace: mode " + Hex(mode) + " (VP_FRONT, VP_BACK or VP_FRONT_AND_BACK)");
  }
  c->cull_face_mode = mode;
}

void vpFrontFace(VPenum mode) {
  Context* c = Current("vpFrontFace");
  if (!c) return;
  TraceCall t(CallId::kFrontFace);
  if (t) t->U32(mode);
  if (mode != VP_CW && mode != VP_CCW) {
    return Error(c, VP_INVALID_ENUM, "vpFrontFace: mode " + Hex(mode) + " (VP_CW or VP_CCW)");
  }
  c->front_face = mode;
}

// -------------------------------------------------------------- queries --

void vpGetDoublev(VPenum pname, VPdouble* params) {
  Context* c = Current("vpGetDoublev");
  if (!c) return;
  TraceCall t(CallId::kGetDoublev);
  if (t) {
    t->U32(pname);
    t.ClientPointer(params);
  }
  if (params == nullptr) return Error(c, VP_INVALID_VALUE, "vpGetDoublev: params is null");
  switch (pname) {
    case VP_MODELVIEW_MATRIX:
      std::memcpy(params, c->modelview.top().data(), 16 * sizeof(double));
      return;
    case VP_PROJECTION_MATRIX:
      std::memcpy(params, c->projection.top().data(), 16 * sizeof(double));
      return;
    case VP_DEPTH_RANGE:
      params[0] = c->viewport.depth_near;
      params[1] = c->viewport.depth_far;
      return;
    case VP_SCREEN_TOLERANCE:
      params[0] = c->precision.tolerance_px;
      return;
    case VP_VIEWPORT:  // integer state reads as doubles too, as in GL
      params[0] = c->viewport.x;
      params[1] = c->viewport.y;
      params[2] = c->viewport.width;
      params[3] = c->viewport.height;
      return;
    default:
      return Error(c, VP_INVALID_ENUM, "vpGetDoublev: pname " + Hex(pname));
  }
}

void vpGetIntegerv(VPenum pname, VPint* params) {
  Context* c = Current("vpGetIntegerv");
  if (!c) return;
  TraceCall t(CallId::kGetIntegerv);
  if (t) {
    t->U32(pname);
    t.ClientPointer(params);
  }
  if (params == nullptr) return Error(c, VP_INVALID_VALUE, "vpGetIntegerv: params is null");
  switch (pname) {
    case VP_MATRIX_MODE: params[0] = VPint(c->matrix_mode); return;
    case VP_MODELVIEW_STACK_DEPTH: params[0] = VPint(c->modelview.depth()); return;
    case VP_PROJECTION_STACK_DEPTH: params[0] = VPint(c->projection.depth()); return;
    case VP_MAX_MODELVIEW_STACK_DEPTH: params[0] = VP_MAX_MODELVIEW_DEPTH; return;
    case VP_MAX_PROJECTION_STACK_DEPTH: params[0] = VP_MAX_PROJECTION_DEPTH; return;
    case VP_MAX_VIEWPORT_DIMS:
      params[0] = params[1] = VP_MAX_VIEWPORT_DIM;
      return;
    case VP_VIEWPORT:
      params[0] = c->viewport.x;
      params[1] = c->viewport.y;
      params[2] = c->viewport.width;
      params[3] = c->viewport.height;
      return;
    case VP_ARRAY_BUFFER_BINDING: params[0] = VPint(c->array_buffer); return;
    case VP_ELEMENT_ARRAY_BUFFER_BINDING: params[0] = VPint(c->element_buffer); return;
    case VP_PRECISION_MODE:
      params[0] = VPint(c->precision.mode == PrecisionMode::kFloat32         ? VP_FLOAT32
                        : c->precision.mode == PrecisionMode::kUniformFixed ? VP_UNIFORM_FIXED
                                                                            : VP_VIEW_DEPENDENT);
      return;
    case VP_VERTEX_BITS: params[0] = c->precision.fixed_bits; return;
    case VP_FIDELITY_HINT:
      params[0] = c->driver().chip().fidelity() == Fidelity::kCycle ? VP_CYCLE_FIDELITY
                                                                    : VP_APPROXIMATE_FIDELITY;
      return;
    case VP_OUTPUT_HINT:
      params[0] = c->driver().chip().timing_only() ? VP_TIMING_ONLY : VP_FULL_OUTPUT;
      return;
    case VP_SPATIAL_COHERENCE: params[0] = c->precision.spatial_coherence ? 1 : 0; return;
    case VP_NODE_CULLING: params[0] = c->node_culling; return;
    case VP_CULL_FACE_MODE: params[0] = VPint(c->cull_face_mode); return;
    case VP_FRONT_FACE: params[0] = VPint(c->front_face); return;
    case VP_COLOR_BITS: params[0] = c->colour_bits; return;
    case VP_MAX_LIGHTS: params[0] = VP_MAX_LIGHTS_COUNT; return;
    case VP_SHADE_MODEL: params[0] = VPint(c->lighting.flat_shading ? VP_FLAT : VP_SMOOTH); return;
    case VP_TEMPORAL_COHERENCE: params[0] = c->precision.temporal_coherence ? 1 : 0; return;
    default:
      return Error(c, VP_INVALID_ENUM, "vpGetIntegerv: pname " + Hex(pname));
  }
}

// --------------------------------------------------------------- frames --

void vpFinish(void) {
  Context* c = Current("vpFinish");
  if (!c) return;
  TraceCall t(CallId::kFinish);
  if (t) t->I64(int64_t(t->next_frame()));
  c->EndFrame();
}

void vpSwapBuffers(void) {
  Context* c = Current("vpSwapBuffers");
  if (!c) return;
  TraceCall t(CallId::kSwapBuffers);
  if (t) t->I64(int64_t(t->next_frame()));
  c->EndFrame();
}

void vpGetFrameStats(VPframestats* stats) {
  Context* c = Current("vpGetFrameStats");
  if (!c) return;
  TraceCall t(CallId::kGetFrameStats);
  t.ClientPointer(stats);
  if (stats == nullptr) return Error(c, VP_INVALID_VALUE, "vpGetFrameStats: stats is null");
  *stats = c->last_frame_stats();
}

VPuint vpGetStatCount(void) {
  Context* c = Current("vpGetStatCount");
  if (!c) return 0;
  TraceCall t(CallId::kGetStatCount);
  const VPuint n = VPuint(c->driver().last_frame_stats().size());
  if (t) t->U32(n);
  return n;
}

void vpGetStat(VPuint index, VPstatinfo* info) {
  Context* c = Current("vpGetStat");
  if (!c) return;
  TraceCall t(CallId::kGetStat);
  if (t) {
    t->U32(index);
    t.ClientPointer(info);
  }
  const std::vector<StatValue>& rows = c->driver().last_frame_stats();
  if (info == nullptr) return Error(c, VP_INVALID_VALUE, "vpGetStat: info is null");
  if (index >= rows.size()) {
    return Error(c, VP_INVALID_VALUE, "vpGetStat: index " + std::to_string(index) +
                                          " >= " + std::to_string(rows.size()));
  }
  const StatValue& row = rows[index];
  info->group = row.group.c_str();
  info->name = row.name.c_str();
  info->unit = ToString(row.unit);
  info->description = row.description.c_str();
  info->value = row.value;
}

VPuint vpGetOutputVertexCount(void) {
  Context* c = Current("vpGetOutputVertexCount");
  if (!c) return 0;
  TraceCall t(CallId::kGetOutputVertexCount);
  const VPuint n = VPuint(c->driver().chip().last_frame_output().vertex_count());
  if (t) t->U32(n);
  return n;
}

void vpReadOutputVertices(VPuint first, VPuint count, VPoutputvertex* out) {
  Context* c = Current("vpReadOutputVertices");
  if (!c) return;
  TraceCall t(CallId::kReadOutputVertices);
  if (t) {
    t->U32(first);
    t->U32(count);
    t.ClientPointer(out);
  }
  const FrameOutput& output = c->driver().chip().last_frame_output();
  if (output.timing_only) {
    return Error(c, VP_INVALID_OPERATION,
                 "vpReadOutputVertices: the last frame ran with vpHint(VP_OUTPUT_HINT, "
                 "VP_TIMING_ONLY): it has no output vertices");
  }
  if (size_t(first) + size_t(count) > output.vertex_count()) {
    return Error(c, VP_INVALID_VALUE,
                 "vpReadOutputVertices: [" + std::to_string(first) + ", " +
                     std::to_string(size_t(first) + count) + ") beyond the " +
                     std::to_string(output.vertex_count()) + " output vertices");
  }
  if (count > 0 && out == nullptr) {
    return Error(c, VP_INVALID_VALUE, "vpReadOutputVertices: out is null");
  }
  const std::vector<FrameDraw>& draws = c->last_frame_draws();
  size_t draw = 0;
  for (VPuint i = 0; i < count; ++i) {
    const size_t v = size_t(first) + i;
    while (draw + 1 < draws.size() && v >= draws[draw].first_output + draws[draw].output_count) ++draw;
    out[i].x = output.x[v];
    out[i].y = output.y[v];
    out[i].z = output.z[v];
    out[i].w = output.w[v];
    out[i].clipped = output.clipped[v];
    out[i].bits = output.bits[v];
    out[i].draw = VPuint(draw);
    out[i].r = output.r[v];
    out[i].g = output.g[v];
    out[i].b = output.b[v];
    out[i].a = output.a[v];
    if (draws.empty()) {
      out[i].vertex = VPuint(v);
    } else {
      const FrameDraw& d = draws[draw];
      const size_t k = v - d.first_output;
      const size_t source = !d.culled_order.empty() ? d.culled_order[k]
                            : d.octree               ? d.octree->order[k]
                                                     : k;
      out[i].vertex = VPuint(d.first_vertex + source);
    }
  }
}

}  // extern "C"

// ------------------------------------------------------------- lighting --

namespace vpsim {
namespace {

// The capability table of vpEnable, vpDisable and vpIsEnabled: one row per
// capability, naming the state it switches. Add a row for a new capability.
struct Capability {
  VPenum cap;
  bool* (*state)(Context*);
};
const Capability kCapabilities[] = {
    {VP_LIGHTING, [](Context* c) { return &c->lighting.lighting; }},
    {VP_NORMALIZE, [](Context* c) { return &c->lighting.normalize; }},
    {VP_RESCALE_NORMAL, [](Context* c) { return &c->lighting.rescale_normal; }},
    {VP_COLOR_MATERIAL, [](Context* c) { return &c->lighting.color_material; }},
    {VP_LIGHT0, [](Context* c) { return &c->lighting.lights[0].enabled; }},
    {VP_LIGHT1, [](Context* c) { return &c->lighting.lights[1].enabled; }},
    {VP_LIGHT2, [](Context* c) { return &c->lighting.lights[2].enabled; }},
    {VP_LIGHT3, [](Context* c) { return &c->lighting.lights[3].enabled; }},
    {VP_LIGHT4, [](Context* c) { return &c->lighting.lights[4].enabled; }},
    {VP_LIGHT5, [](Context* c) { return &c->lighting.lights[5].enabled; }},
    {VP_LIGHT6, [](Context* c) { return &c->lighting.lights[6].enabled; }},
    {VP_LIGHT7, [](Context* c) { return &c->lighting.lights[7].enabled; }},
    {VP_CULL_FACE, [](Context* c) { return &c->cull_face_enabled; }},
};

bool* CapabilityState(Context* c, VPenum cap) {
  for (const Capability& row : kCapabilities) {
    if (row.cap == cap) return row.state(c);
  }
  return nullptr;
}

void SetCapability(const char* call, VPenum cap, bool on) {
  Context* c = Current(call);
  if (!c) return;
  bool* state = CapabilityState(c, cap);
  if (state == nullptr) return Error(c, VP_INVALID_ENUM, std::string(call) + ": cap " + Hex(cap));
  *state = on;
}

// GL's mapping of an integer colour component to [-1, 1].
double IntColor(VPint v) { return (2.0 * double(v) + 1.0) / 4294967295.0; }

bool IsColorPname(VPenum p) { return p == VP_AMBIENT || p == VP_DIFFUSE || p == VP_SPECULAR; }

// How many values the vector forms read for a pname (0: an unknown pname,
// nothing is read).
int LightValues(VPenum p) {
  if (IsColorPname(p) || p == VP_POSITION) return 4;
  if (p == VP_SPOT_DIRECTION) return 3;
  if (p == VP_SPOT_EXPONENT || p == VP_SPOT_CUTOFF || p == VP_CONSTANT_ATTENUATION ||
      p == VP_LINEAR_ATTENUATION || p == VP_QUADRATIC_ATTENUATION) {
    return 1;
  }
  return 0;
}
int LightModelValues(VPenum p) {
  return p == VP_LIGHT_MODEL_AMBIENT ? 4
         : p == VP_LIGHT_MODEL_LOCAL_VIEWER || p == VP_LIGHT_MODEL_TWO_SIDE ? 1
                                                                           : 0;
}
int MaterialValues(VPenum p) {
  return p == VP_SHININESS ? 1
         : p == VP_AMBIENT || p == VP_DIFFUSE || p == VP_SPECULAR || p == VP_EMISSION ||
                 p == VP_AMBIENT_AND_DIFFUSE
             ? 4
             : 0;
}

// vpLight*: `values` as doubles (integer colours already mapped); `count`
// how many the call supplies (1 for the scalar forms).
void SetLight(const char* call, VPenum light, VPenum pname, const double* values, int count) {
  Context* c = Current(call);
  if (!c) return;
  if (light < VP_LIGHT0 || light >= VP_LIGHT0 + VP_MAX_LIGHTS_COUNT) {
    return Error(c, VP_INVALID_ENUM, std::string(call) + ": light " + Hex(light));
  }
  const bool vector_pname = IsColorPname(pname) || pname == VP_POSITION || pname == VP_SPOT_DIRECTION;
  const bool scalar_pname = pname == VP_SPOT_EXPONENT || pname == VP_SPOT_CUTOFF ||
                            pname == VP_CONSTANT_ATTENUATION || pname == VP_LINEAR_ATTENUATION ||
                            pname == VP_QUADRATIC_ATTENUATION;
  if (!scalar_pname && !(vector_pname && count > 1)) {
    return Error(c, VP_INVALID_ENUM, std::string(call) + ": pname " + Hex(pname) +
                                         (vector_pname ? " needs the vector form" : ""));
  }
  if (values == nullptr) return Error(c, VP_INVALID_VALUE, std::string(call) + ": params is null");
  const int n = pname == VP_SPOT_DIRECTION ? 3 : vector_pname ? 4 : 1;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      return Error(c, VP_INVALID_VALUE, std::string(call) + ": " + Hex(pname) + " value " +
                                            std::to_string(i) + " is not finite");
    }
  }
  const double v = values[0];
  LightSourceState& l = c->lighting.lights[light - VP_LIGHT0];
  const std::string what = std::string(call) + ": ";
  const Matrix4& mv = c->modelview.top();
  switch (pname) {
    case VP_AMBIENT: std::copy(values, values + 4, l.ambient.begin()); return;
    case VP_DIFFUSE: std::copy(values, values + 4, l.diffuse.begin()); return;
    case VP_SPECULAR: std::copy(values, values + 4, l.specular.begin()); return;
    case VP_POSITION:
      // Eye coordinates: the modelview at the call (GL 2.1 §2.14.1).
      for (int r = 0; r < 4; ++r) {
        l.position[r] = mv[r] * values[0] + mv[4 + r] * values[1] + mv[8 + r] * values[2] +
                        mv[12 + r] * values[3];
      }
      return;
    case VP_SPOT_DIRECTION:
      for (int r = 0; r < 3; ++r) {
        l.spot_direction[r] = mv[r] * values[0] + mv[4 + r] * values[1] + mv[8 + r] * values[2];
      }
      return;
    case VP_SPOT_EXPONENT:
      if (!(v >= 0 && v <= 128)) {
        return Error(c, VP_INVALID_VALUE, what + "VP_SPOT_EXPONENT " + Number(v) + " outside [0, 128]");
      }
      l.spot_exponent = v;
      return;
    case VP_SPOT_CUTOFF:
      if (!((v >= 0 && v <= 90) || v == 180)) {
        return Error(c, VP_INVALID_VALUE,
                     what + "VP_SPOT_CUTOFF " + Number(v) + " outside [0, 90] and not 180");
      }
      l.spot_cutoff = v;
      return;
    default:
      if (v < 0) {
        return Error(c, VP_INVALID_VALUE, what + "attenuation " + Hex(pname) + " " + Number(v) + " < 0");
      }
      (pname == VP_CONSTANT_ATTENUATION ? l.constant_attenuation
       : pname == VP_LINEAR_ATTENUATION ? l.linear_attenuation
                                        : l.quadratic_attenuation) = v;
      return;
  }
}

void SetLightModel(const char* call, VPenum pname, const double* values, int count) {
  Context* c = Current(call);
  if (!c) return;
  if (pname != VP_LIGHT_MODEL_AMBIENT && pname != VP_LIGHT_MODEL_LOCAL_VIEWER &&
      pname != VP_LIGHT_MODEL_TWO_SIDE) {
    return Error(c, VP_INVALID_ENUM, std::string(call) + ": pname " + Hex(pname));
  }
  if (pname == VP_LIGHT_MODEL_AMBIENT && count == 1) {
    return Error(c, VP_INVALID_ENUM,
                 std::string(call) + ": VP_LIGHT_MODEL_AMBIENT needs the vector form");
  }
  if (values == nullptr) return Error(c, VP_INVALID_VALUE, std::string(call) + ": params is null");
  const int n = pname == VP_LIGHT_MODEL_AMBIENT ? 4 : 1;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      return Error(c, VP_INVALID_VALUE, std::string(call) + ": value " + std::to_string(i) +
                                            " is not finite");
    }
  }
  if (pname == VP_LIGHT_MODEL_AMBIENT) {
    std::copy(values, values + 4, c->lighting.global_ambient.begin());
  } else if (pname == VP_LIGHT_MODEL_LOCAL_VIEWER) {
    c->lighting.local_viewer = values[0] != 0;
  } else {
    if (values[0] != 0) {
      return Error(c, VP_INVALID_VALUE, std::string(call) +
                                            ": VP_LIGHT_MODEL_TWO_SIDE: two-sided lighting is "
                                            "not modelled (front faces only)");
    }
    c->lighting.two_side = false;
  }
}

bool ValidFace(VPenum face) {
  return face == VP_FRONT || face == VP_BACK || face == VP_FRONT_AND_BACK;
}

void SetMaterial(const char* call, VPenum face, VPenum pname, const double* values, int count) {
  Context* c = Current(call);
  if (!c) return;
  if (!ValidFace(face)) return Error(c, VP_INVALID_ENUM, std::string(call) + ": face " + Hex(face));
  const bool vector_pname = pname == VP_AMBIENT || pname == VP_DIFFUSE || pname == VP_SPECULAR ||
                            pname == VP_EMISSION || pname == VP_AMBIENT_AND_DIFFUSE;
  if (pname != VP_SHININESS && !(vector_pname && count > 1)) {
    return Error(c, VP_INVALID_ENUM, std::string(call) + ": pname " + Hex(pname) +
                                         (vector_pname ? " needs the vector form" : ""));
  }
  if (values == nullptr) return Error(c, VP_INVALID_VALUE, std::string(call) + ": params is null");
  const int n = vector_pname ? 4 : 1;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      return Error(c, VP_INVALID_VALUE, std::string(call) + ": value " + std::to_string(i) +
                                            " is not finite");
    }
  }
  if (pname == VP_SHININESS && !(values[0] >= 0 && values[0] <= 128)) {
    return Error(c, VP_INVALID_VALUE,
                 std::string(call) + ": VP_SHININESS " + Number(values[0]) + " outside [0, 128]");
  }
  for (MaterialState* m : {&c->lighting.front, &c->lighting.back}) {
    if ((m == &c->lighting.front && face == VP_BACK) ||
        (m == &c->lighting.back && face == VP_FRONT)) {
      continue;
    }
    std::array<double, 4> v{};
    std::copy(values, values + n, v.begin());
    switch (pname) {
      case VP_AMBIENT: m->ambient = v; break;
      case VP_DIFFUSE: m->diffuse = v; break;
      case VP_SPECULAR: m->specular = v; break;
      case VP_EMISSION: m->emission = v; break;
      case VP_AMBIENT_AND_DIFFUSE: m->ambient = m->diffuse = v; break;
      default: m->shininess = values[0]; break;
    }
  }
}

void SetArrayPointer(const char* call, VertexArrayState* array, VPint size, VPenum type,
                     VPsizei stride, const void* pointer) {
  Context* c = Current(call);
  if (!c) return;
  if (type != VP_FLOAT) {
    return Error(c, VP_INVALID_ENUM, std::string(call) + ": type " + Hex(type) + " (only VP_FLOAT)");
  }
  if (stride < 0 || stride % 4 != 0 || (stride != 0 && stride < 4 * size)) {
    return Error(c, VP_INVALID_VALUE, std::string(call) + ": stride " + std::to_string(stride) +
                                          " (0 or a multiple of 4 >= " +
                                          std::to_string(4 * size) + ")");
  }
  array->size = size;
  array->type = type;
  array->stride = stride;
  array->pointer = pointer;
  array->buffer = c->array_buffer;
}

}  // namespace
}  // namespace vpsim

extern "C" {

void vpEnable(VPenum cap) {
  TraceCall t(CallId::kEnable);
  if (t) t->U32(cap);
  SetCapability("vpEnable", cap, true);
}

void vpDisable(VPenum cap) {
  TraceCall t(CallId::kDisable);
  if (t) t->U32(cap);
  SetCapability("vpDisable", cap, false);
}

VPboolean vpIsEnabled(VPenum cap) {
  Context* c = Current("vpIsEnabled");
  if (!c) return VP_FALSE;
  TraceCall t(CallId::kIsEnabled);
  const bool* state = CapabilityState(c, cap);
  const VPboolean result = state != nullptr && *state ? VP_TRUE : VP_FALSE;
  if (t) {
    t->U32(cap);
    t->U32(result);
  }
  if (state == nullptr) Error(c, VP_INVALID_ENUM, "vpIsEnabled: cap " + Hex(cap));
  return result;
}

void vpLightf(VPenum light, VPenum pname, VPfloat param) {
  TraceCall t(CallId::kLightf);
  if (t) {
    t->U32(light);
    t->U32(pname);
    t->F32(param);
  }
  const double v = param;
  SetLight("vpLightf", light, pname, &v, 1);
}

void vpLightfv(VPenum light, VPenum pname, const VPfloat* params) {
  TraceCall t(CallId::kLightfv);
  if (t) {
    t->U32(light);
    t->U32(pname);
    t.ClientPointer(params);
    if (params != nullptr) t->Section(trace::Section::kData, params, 4 * size_t(LightValues(pname)));
  }
  double v[4] = {0, 0, 0, 0};
  if (params != nullptr) {
    for (int i = 0; i < LightValues(pname); ++i) v[i] = params[i];
  }
  SetLight("vpLightfv", light, pname, params != nullptr ? v : nullptr, 4);
}

void vpLighti(VPenum light, VPenum pname, VPint param) {
  TraceCall t(CallId::kLighti);
  if (t) {
    t->U32(light);
    t->U32(pname);
    t->I32(param);
  }
  const double v = param;
  SetLight("vpLighti", light, pname, &v, 1);
}

void vpLightiv(VPenum light, VPenum pname, const VPint* params) {
  TraceCall t(CallId::kLightiv);
  if (t) {
    t->U32(light);
    t->U32(pname);
    t.ClientPointer(params);
    if (params != nullptr) t->Section(trace::Section::kData, params, 4 * size_t(LightValues(pname)));
  }
  double v[4] = {0, 0, 0, 0};
  if (params != nullptr) {
    for (int i = 0; i < LightValues(pname); ++i) {
      v[i] = IsColorPname(pname) ? IntColor(params[i]) : params[i];
    }
  }
  SetLight("vpLightiv", light, pname, params != nullptr ? v : nullptr, 4);
}

void vpLightModelf(VPenum pname, VPfloat param) {
  TraceCall t(CallId::kLightModelf);
  if (t) {
    t->U32(pname);
    t->F32(param);
  }
  const double v = param;
  SetLightModel("vpLightModelf", pname, &v, 1);
}

void vpLightModelfv(VPenum pname, const VPfloat* params) {
  TraceCall t(CallId::kLightModelfv);
  if (t) {
    t->U32(pname);
    t.ClientPointer(params);
    if (params != nullptr) {
      t->Section(trace::Section::kData, params, 4 * size_t(LightModelValues(pname)));
    }
  }
  double v[4] = {0, 0, 0, 0};
  if (params != nullptr) {
    for (int i = 0; i < LightModelValues(pname); ++i) v[i] = params[i];
  }
  SetLightModel("vpLightModelfv", pname, params != nullptr ? v : nullptr, 4);
}

void vpLightModeli(VPenum pname, VPint param) {
  TraceCall t(CallId::kLightModeli);
  if (t) {
    t->U32(pname);
    t->I32(param);
  }
  const double v = param;
  SetLightModel("vpLightModeli", pname, &v, 1);
}

void vpLightModeliv(VPenum pname, const VPint* params) {
  TraceCall t(CallId::kLightModeliv);
  if (t) {
    t->U32(pname);
    t.ClientPointer(params);
    if (params != nullptr) {
      t->Section(trace::Section::kData, params, 4 * size_t(LightModelValues(pname)));
    }
  }
  double v[4] = {0, 0, 0, 0};
  if (params != nullptr) {
    const bool ambient = pname == VP_LIGHT_MODEL_AMBIENT;
    for (int i = 0; i < LightModelValues(pname); ++i) {
      v[i] = ambient ? IntColor(params[i]) : params[i];
    }
  }
  SetLightModel("vpLightModeliv", pname, params != nullptr ? v : nullptr, 4);
}

void vpMaterialf(VPenum face, VPenum pname, VPfloat param) {
  TraceCall t(CallId::kMaterialf);
  if (t) {
    t->U32(face);
    t->U32(pname);
    t->F32(param);
  }
  const double v = param;
  SetMaterial("vpMaterialf", face, pname, &v, 1);
}

void vpMaterialfv(VPenum face, VPenum pname, const VPfloat* params) {
  TraceCall t(CallId::kMaterialfv);
  if (t) {
    t->U32(face);
    t->U32(pname);
    t.ClientPointer(params);
    if (params != nullptr) {
      t->Section(trace::Section::kData, params, 4 * size_t(MaterialValues(pname)));
    }
  }
  double v[4] = {0, 0, 0, 0};
  if (params != nullptr) {
    for (int i = 0; i < MaterialValues(pname); ++i) v[i] = params[i];
  }
  SetMaterial("vpMaterialfv", face, pname, params != nullptr ? v : nullptr, 4);
}

void vpColorMaterial(VPenum face, VPenum mode) {
  Context* c = Current("vpColorMaterial");
  if (!c) return;
  TraceCall t(CallId::kColorMaterial);
  if (t) {
    t->U32(face);
    t->U32(mode);
  }
  if (!ValidFace(face)) return Error(c, VP_INVALID_ENUM, "vpColorMaterial: face " + Hex(face));
  ColorMaterialMode m;
  switch (mode) {
    case VP_EMISSION: m = ColorMaterialMode::kEmission; break;
    case VP_AMBIENT: m = ColorMaterialMode::kAmbient; break;
    case VP_DIFFUSE: m = ColorMaterialMode::kDiffuse; break;
    case VP_SPECULAR: m = ColorMaterialMode::kSpecular; break;
    case VP_AMBIENT_AND_DIFFUSE: m = ColorMaterialMode::kAmbientAndDiffuse; break;
    default: return Error(c, VP_INVALID_ENUM, "vpColorMaterial: mode " + Hex(mode));
  }
  c->lighting.color_material_mode = m;
}

void vpShadeModel(VPenum mode) {
  Context* c = Current("vpShadeModel");
  if (!c) return;
  TraceCall t(CallId::kShadeModel);
  if (t) t->U32(mode);
  if (mode != VP_FLAT && mode != VP_SMOOTH) {
    return Error(c, VP_INVALID_ENUM, "vpShadeModel: mode " + Hex(mode));
  }
  c->lighting.flat_shading = mode == VP_FLAT;
}

void vpNormal3f(VPfloat nx, VPfloat ny, VPfloat nz) {
  Context* c = Current("vpNormal3f");
  if (!c) return;
  TraceCall t(CallId::kNormal3f);
  if (t) {
    t->F32(nx);
    t->F32(ny);
    t->F32(nz);
  }
  if (!std::isfinite(nx) || !std::isfinite(ny) || !std::isfinite(nz)) {
    return Error(c, VP_INVALID_VALUE, "vpNormal3f: a component is not finite");
  }
  c->current_normal[0] = nx;
  c->current_normal[1] = ny;
  c->current_normal[2] = nz;
}

static void SetColor(const char* call, const float v[4]) {
  Context* c = Current(call);
  if (!c) return;
  for (int i = 0; i < 4; ++i) {
    if (!(v[i] >= 0 && v[i] <= 1)) {
      return Error(c, VP_INVALID_VALUE, std::string(call) + ": component " + std::to_string(i) +
                                            " " + Number(v[i]) + " outside [0, 1]");
    }
  }
  std::copy(v, v + 4, c->current_color);
}

void vpColor3f(VPfloat r, VPfloat g, VPfloat b) {
  TraceCall t(CallId::kColor3f);
  if (t) {
    t->F32(r);
    t->F32(g);
    t->F32(b);
  }
  const float v[4] = {r, g, b, 1};
  SetColor("vpColor3f", v);
}

void vpColor4f(VPfloat r, VPfloat g, VPfloat b, VPfloat a) {
  TraceCall t(CallId::kColor4f);
  if (t) {
    t->F32(r);
    t->F32(g);
    t->F32(b);
    t->F32(a);
  }
  const float v[4] = {r, g, b, a};
  SetColor("vpColor4f", v);
}

void vpNormalPointer(VPenum type, VPsizei stride, const void* pointer) {
  Context* c = Current("vpNormalPointer");
  if (!c) return;
  TraceCall t(CallId::kNormalPointer);
  if (t) {
    t->U32(type);
    t->I32(stride);
    t.BufferPointer(pointer, c->array_buffer);
  }
  SetArrayPointer("vpNormalPointer", &c->normal_array, 3, type, stride, pointer);
}

void vpColorPointer(VPint size, VPenum type, VPsizei stride, const void* pointer) {
  Context* c = Current("vpColorPointer");
  if (!c) return;
  TraceCall t(CallId::kColorPointer);
  if (t) {
    t->I32(size);
    t->U32(type);
    t->I32(stride);
    t.BufferPointer(pointer, c->array_buffer);
  }
  if (size != 3 && size != 4) {
    return Error(c, VP_INVALID_VALUE, "vpColorPointer: size " + std::to_string(size) + " (3 or 4)");
  }
  SetArrayPointer("vpColorPointer", &c->color_array, size, type, stride, pointer);
}

}  // extern "C"
