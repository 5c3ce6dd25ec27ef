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
#include <type_traits>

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

// A pointer argument that is an offset into the buffer bound to `target`
// when one is bound, client memory otherwise (vpVertexPointer, vpDrawElements).
struct BoundOffset {
  const void* pointer;
  VPenum target;
};

// What every traced entry point does first: find the current context (none:
// the orphan error "<name>: no current context" is set and the call does
// nothing) and open its trace block with the arguments. The name comes from
// the trace format's call table, so that an error message and a trace dump
// name a call alike; Fail prefixes it to the message.
class Call {
 public:
  template <typename... Args>
  explicit Call(CallId id, Args... args)
      : id_(id),
        name_(trace::Signature(uint32_t(id))->name),
        c_(Current(name_)),
        t_(id) {
    Trace(args...);
  }

  explicit operator bool() const { return c_ != nullptr; }
  Context* context() const { return c_; }
  CallId id() const { return id_; }
  const char* name() const { return name_; }
  TraceCall& trace() { return t_; }

  // Sets the context's sticky error to "<name>: <message>".
  void Fail(VPenum code, const std::string& message) const {
    Error(c_, code, std::string(name_) + ": " + message);
  }

  // Appends fields to the trace block, each in the width of its C type
  // (vp.h: VPenum/VPuint u32, VPint/VPsizei i32, VPsizeiptr/VPintptr i64,
  // VPfloat f32, VPdouble f64, a pointer as workloads/trace_format.h says).
  template <typename... Args>
  void Trace(Args... args) {
    if (t_) (Field(args), ...);
  }
  // The `bytes` of client memory at p the call read, if p is not null.
  void Section(const void* p, size_t bytes) {
    if (t_ && p != nullptr) t_->Section(trace::Section::kData, p, bytes);
  }

 private:
  template <typename T>
  void Field(T v) {
    if constexpr (std::is_same_v<T, BoundOffset>) {
      t_.BufferPointer(v.pointer, v.target == VP_ARRAY_BUFFER
                                      ? c_->array_buffer
                                      : c_->element_buffer);
    } else if constexpr (std::is_pointer_v<T>) {
      t_.ClientPointer(v);
    } else if constexpr (std::is_same_v<T, float>) {
      t_->F32(v);
    } else if constexpr (std::is_same_v<T, double>) {
      t_->F64(v);
    } else if constexpr (std::is_same_v<T, int32_t>) {
      t_->I32(v);
    } else if constexpr (std::is_same_v<T, uint32_t>) {
      t_->U32(v);
    } else {
      static_assert(std::is_same_v<T, int64_t>,
                    "a field type the trace format has no code for");
      t_->I64(v);
    }
  }

  CallId id_;
  const char* name_;
  Context* c_;
  TraceCall t_;
};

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

bool IsInteger(double v) { return v == std::floor(v); }
bool IsBoolean(double v) { return v == 0 || v == 1; }

// The pnames of vpPrecisionf and vpPrecisioni: one row each, with the rule
// a value must meet (checked as given: a float VP_VERTEX_BITS must be an
// integer, since converting NaN or 1e20 to int is undefined and 8.5 would
// be silently truncated), the rule's text for the error, and the state it
// sets.
struct PrecisionParam {
  VPenum pname;
  const char* name;
  bool (*valid)(double);
  const char* rule;
  void (*set)(Context*, double);
};
const PrecisionParam kPrecisionParams[] = {
    // Below 2^-16 px the tolerance needs more than 32 bits on any screen.
    {VP_SCREEN_TOLERANCE, "VP_SCREEN_TOLERANCE",
     [](double v) { return v >= 1.0 / 65536.0 && std::isfinite(v); },
     "must be a finite >= 2^-16 px",
     [](Context* c, double v) { c->precision.tolerance_px = v; }},
    {VP_VERTEX_BITS, "VP_VERTEX_BITS",
     [](double v) { return (v == 0 || (v >= 2 && v <= 32)) && IsInteger(v); },
     "0 = planned, or an integer 2..32",
     [](Context* c, double v) { c->precision.fixed_bits = int(v); }},
    {VP_SPATIAL_COHERENCE, "VP_SPATIAL_COHERENCE", IsBoolean, "must be 0 or 1",
     [](Context* c, double v) { c->precision.spatial_coherence = v == 1; }},
    {VP_NODE_CULLING, "VP_NODE_CULLING",
     [](double v) {
       const double all = VP_NODE_CULL_FRUSTUM | VP_NODE_CULL_BACK_FACE |
                          VP_NODE_CULL_EVEN_IF_COSTLIER;
       return v >= 0 && v <= all && IsInteger(v);
     },
     "a mask of VP_NODE_CULL_FRUSTUM 0x1, VP_NODE_CULL_BACK_FACE 0x2 and "
     "VP_NODE_CULL_EVEN_IF_COSTLIER 0x4",
     [](Context* c, double v) { c->node_culling = VPint(v); }},
    {VP_COLOR_BITS, "VP_COLOR_BITS",
     [](double v) { return v >= 1 && v <= 16 && IsInteger(v); },
     "an integer 1..16", [](Context* c, double v) { c->colour_bits = int(v); }},
    {VP_TEMPORAL_COHERENCE, "VP_TEMPORAL_COHERENCE", IsBoolean,
     "must be 0 or 1",
     [](Context* c, double v) { c->precision.temporal_coherence = v == 1; }},
};

// vpPrecisionf and vpPrecisioni: both take every pname of the table.
void SetPrecision(const Call& call, VPenum pname, double value) {
  for (const PrecisionParam& p : kPrecisionParams) {
    if (p.pname != pname) continue;
    if (!p.valid(value)) {
      return call.Fail(
          VP_INVALID_VALUE,
          std::string(p.name) + " " + Number(value) + " (" + p.rule + ")");
    }
    return p.set(call.context(), value);
  }
  call.Fail(VP_INVALID_ENUM, "pname " + Hex(pname));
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
  const BoundingCube* cube = nullptr;  // set by StaticCube
  BufferObject* buffer = nullptr;      // null: client memory
  size_t offset = 0, stride_bytes = 12;
};

bool ResolvePositions(const Call& call, PositionSource* out) {
  Context* c = call.context();
  const VertexArrayState& va = c->vertex_array;
  if (!va.enabled) {
    call.Fail(VP_INVALID_OPERATION, "VP_VERTEX_ARRAY is not enabled");
    return false;
  }
  const size_t stride_bytes = va.stride == 0 ? 12 : size_t(va.stride);
  out->stride_floats = stride_bytes / 4;
  if (va.buffer == 0) {
    if (va.pointer == nullptr) {
      call.Fail(VP_INVALID_OPERATION, "vertex pointer is null");
      return false;
    }
    out->base = static_cast<const float*>(va.pointer);
    out->available = c->client_vertex_limit;
    return true;
  }
  auto it = c->buffers.find(va.buffer);
  if (it == c->buffers.end()) {
    call.Fail(VP_INVALID_OPERATION,
              "vertex buffer " + std::to_string(va.buffer) + " was deleted");
    return false;
  }
  BufferObject& buffer = *it->second;
  const size_t offset = reinterpret_cast<size_t>(va.pointer);
  if (offset % 4 != 0 || offset > buffer.data.size()) {
    call.Fail(VP_INVALID_OPERATION, "vertex pointer offset " +
                                        std::to_string(offset) +
                                        " is outside the buffer or unaligned");
    return false;
  }
  const size_t bytes = buffer.data.size() - offset;
  out->available = bytes < 12 ? 0 : (bytes - 12) / stride_bytes + 1;
  out->base = reinterpret_cast<const float*>(buffer.data.data() + offset);
  out->buffer = &buffer;
  out->offset = offset;
  out->stride_bytes = stride_bytes;
  return true;
}

// The cube of a static buffer's vertices [first, first + count) (the ones
// the draw references; BufferObject::CachedCube), computed once; none for
// client memory or a dynamic buffer, whose draws get a cube each. A
// non-finite vertex leaves it unset, and the driver's own check names it.
void StaticCube(PositionSource* source, size_t first, size_t count) {
  BufferObject* buffer = source->buffer;
  if (buffer == nullptr || buffer->usage != VP_STATIC_DRAW || count == 0) return;
  for (const BufferObject::CachedCube& cached : buffer->cubes) {
    if (cached.offset == source->offset && cached.stride == source->stride_bytes &&
        cached.first == first && cached.count == count) {
      source->cube = &cached.cube;
      return;
    }
  }
  BoundingCube cube;
  if (!ComputeBoundingCube(source->base + first * source->stride_floats, source->stride_floats,
                           count, &cube)
           .ok()) {
    return;
  }
  if (buffer->cubes.size() >= BufferObject::kMaxCachedCubes) {
    buffer->cubes.erase(buffer->cubes.begin());
  }
  buffer->cubes.push_back({source->offset, source->stride_bytes, first, count, cube, nullptr});
  source->cube = &buffer->cubes.back().cube;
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
bool ResolveAttributes(const Call& call, size_t vertices, DrawCall* out) {
  Context* c = call.context();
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
        call.Fail(VP_INVALID_OPERATION,
                  std::string(slot.name) + " pointer is null");
        return false;
      }
      *slot.base = static_cast<const float*>(a.pointer);
      continue;
    }
    auto it = c->buffers.find(a.buffer);
    if (it == c->buffers.end() || it->second == nullptr) {
      call.Fail(VP_INVALID_OPERATION, std::string(slot.name) + " buffer " +
                                          std::to_string(a.buffer) +
                                          " was deleted");
      return false;
    }
    const std::vector<uint8_t>& data = it->second->data;
    const size_t offset = reinterpret_cast<size_t>(a.pointer);
    const size_t available =
        offset % 4 != 0 || offset > data.size() || data.size() - offset < element
            ? 0
            : (data.size() - offset - element) / stride + 1;
    if (vertices > available) {
      call.Fail(VP_INVALID_OPERATION,
                std::string(slot.name) + " array holds " +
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

// m becomes the current matrix (`mult`: right-multiplies it, GL's rule).
void LoadMatrix(const Call& call, const Matrix4& m, bool mult) {
  Context* c = call.context();
  if (!AllFinite(m)) {
    return call.Fail(VP_INVALID_VALUE, "matrix has a non-finite entry");
  }
  if (!mult) {
    c->current_stack().top() = m;
    return;
  }
  // Finite factors can still overflow; an infinite matrix would reach the
  // chip, which CHECKs its transform.
  const Matrix4 product = Multiply(c->current_stack().top(), m);
  if (!AllFinite(product)) {
    return call.Fail(VP_INVALID_VALUE,
                     "the product with the current matrix overflows");
  }
  c->current_stack().top() = product;
}

// vpLoadMatrix{f,d} and vpMultMatrix{f,d}: 16 column-major values at m.
template <typename T>
void LoadMatrixCall(CallId id, const T* m, bool mult) {
  Call call(id, m);
  call.Section(m, 16 * sizeof(T));
  if (!call) return;
  if (m == nullptr) return call.Fail(VP_INVALID_VALUE, "m is null");
  LoadMatrix(call, ToMatrix(m), mult);
}

// vpTranslate*, vpRotate*, vpScale*: the arguments traced as given (f32 or
// f64), the matrix multiplied onto the current one.
template <typename... Args>
void MultTransform(CallId id, const Matrix4& m, Args... args) {
  Call call(id, args...);
  if (call) LoadMatrix(call, m, true);
}

// vpEnableClientState and vpDisableClientState.
void SetClientState(CallId id, VPenum array, bool enabled) {
  Call call(id, array);
  if (!call) return;
  VertexArrayState* a = ClientArray(call.context(), array);
  if (a == nullptr) return call.Fail(VP_INVALID_ENUM, "array " + Hex(array));
  a->enabled = enabled;
}

// vpFinish and vpSwapBuffers: the trace notes the frame's ordinal.
void EndFrame(CallId id) {
  Call call(id);
  if (!call) return;
  if (TraceCall& t = call.trace()) t->I64(int64_t(t->next_frame()));
  call.context()->EndFrame();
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
  Call call(CallId::kMatrixMode, mode);
  Context* c = call.context();
  if (!c) return;
  if (mode != VP_MODELVIEW && mode != VP_PROJECTION) {
    return call.Fail(VP_INVALID_ENUM, "mode " + Hex(mode));
  }
  c->matrix_mode = mode;
}

void vpLoadIdentity(void) {
  Call call(CallId::kLoadIdentity);
  Context* c = call.context();
  if (!c) return;
  c->current_stack().top() = IdentityMatrix();
}

void vpLoadMatrixf(const VPfloat* m) {
  LoadMatrixCall(CallId::kLoadMatrixf, m, false);
}
void vpLoadMatrixd(const VPdouble* m) {
  LoadMatrixCall(CallId::kLoadMatrixd, m, false);
}
void vpMultMatrixf(const VPfloat* m) {
  LoadMatrixCall(CallId::kMultMatrixf, m, true);
}
void vpMultMatrixd(const VPdouble* m) {
  LoadMatrixCall(CallId::kMultMatrixd, m, true);
}

void vpPushMatrix(void) {
  Call call(CallId::kPushMatrix);
  Context* c = call.context();
  if (!c) return;
  if (!c->current_stack().Push()) {
    call.Fail(VP_STACK_OVERFLOW,
              "stack full at depth " +
                  std::to_string(c->current_stack().max_depth()));
  }
}

void vpPopMatrix(void) {
  Call call(CallId::kPopMatrix);
  Context* c = call.context();
  if (!c) return;
  if (!c->current_stack().Pop()) {
    call.Fail(VP_STACK_UNDERFLOW, "only one matrix on the stack");
  }
}

void vpTranslatef(VPfloat x, VPfloat y, VPfloat z) {
  MultTransform(CallId::kTranslatef, TranslationMatrix(x, y, z), x, y, z);
}
void vpTranslated(VPdouble x, VPdouble y, VPdouble z) {
  MultTransform(CallId::kTranslated, TranslationMatrix(x, y, z), x, y, z);
}
void vpRotatef(VPfloat angle, VPfloat x, VPfloat y, VPfloat z) {
  MultTransform(CallId::kRotatef, RotationMatrix(angle, x, y, z), angle, x, y,
                z);
}
void vpRotated(VPdouble angle, VPdouble x, VPdouble y, VPdouble z) {
  MultTransform(CallId::kRotated, RotationMatrix(angle, x, y, z), angle, x, y,
                z);
}
void vpScalef(VPfloat x, VPfloat y, VPfloat z) {
  MultTransform(CallId::kScalef, ScaleMatrix(x, y, z), x, y, z);
}
void vpScaled(VPdouble x, VPdouble y, VPdouble z) {
  MultTransform(CallId::kScaled, ScaleMatrix(x, y, z), x, y, z);
}

// `t` is the top plane in vpFrustum and vpOrtho.
void vpFrustum(VPdouble l, VPdouble r, VPdouble b, VPdouble t, VPdouble n,
               VPdouble f) {
  Call call(CallId::kFrustum, l, r, b, t, n, f);
  if (!call) return;
  // GL: near or far <= 0, left == right, bottom == top or near == far.
  if (!(n > 0) || !(f > 0) || l == r || b == t || n == f) {
    return call.Fail(
        VP_INVALID_VALUE,
        "needs near > 0, far > 0, near != far, left != right, bottom != top");
  }
  LoadMatrix(call, FrustumMatrix(l, r, b, t, n, f), true);
}

void vpOrtho(VPdouble l, VPdouble r, VPdouble b, VPdouble t, VPdouble n,
             VPdouble f) {
  Call call(CallId::kOrtho, l, r, b, t, n, f);
  if (!call) return;
  if (l == r || b == t || n == f) {
    return call.Fail(VP_INVALID_VALUE,
                     "left == right, bottom == top or near == far");
  }
  LoadMatrix(call, OrthoMatrix(l, r, b, t, n, f), true);
}

void vpViewport(VPint x, VPint y, VPsizei width, VPsizei height) {
  Call call(CallId::kViewport, x, y, width, height);
  Context* c = call.context();
  if (!c) return;
  if (width <= 0 || height <= 0 || width > VP_MAX_VIEWPORT_DIM ||
      height > VP_MAX_VIEWPORT_DIM) {
    return call.Fail(VP_INVALID_VALUE,
                     "width " + std::to_string(width) + ", height " +
                         std::to_string(height) + " outside [1, " +
                         std::to_string(VP_MAX_VIEWPORT_DIM) + "]");
  }
  // Not std::abs: abs(INT_MIN) is undefined (in practice negative, and passed).
  if (x < -VP_MAX_VIEWPORT_DIM || x > VP_MAX_VIEWPORT_DIM || y < -VP_MAX_VIEWPORT_DIM ||
      y > VP_MAX_VIEWPORT_DIM) {
    return call.Fail(VP_INVALID_VALUE,
                     "x or y beyond +-" + std::to_string(VP_MAX_VIEWPORT_DIM));
  }
  c->viewport.x = x;
  c->viewport.y = y;
  c->viewport.width = width;
  c->viewport.height = height;
}

void vpDepthRange(VPdouble n, VPdouble f) {
  Call call(CallId::kDepthRange, n, f);
  Context* c = call.context();
  if (!c) return;
  const bool near_ok = n >= 0 && n <= 1;
  if (!near_ok || !(f >= 0 && f <= 1)) {
    return call.Fail(VP_INVALID_VALUE, (near_ok ? "far_val " + Number(f)
                                                : "near_val " + Number(n)) +
                                           " outside [0, 1]");
  }
  c->viewport.depth_near = n;
  c->viewport.depth_far = f;
}

// --------------------------------------------------- arrays and buffers --

void vpEnableClientState(VPenum array) {
  SetClientState(CallId::kEnableClientState, array, true);
}

void vpDisableClientState(VPenum array) {
  SetClientState(CallId::kDisableClientState, array, false);
}

void vpVertexPointer(VPint size, VPenum type, VPsizei stride, const void* pointer) {
  Call call(CallId::kVertexPointer, size, type, stride,
            BoundOffset{pointer, VP_ARRAY_BUFFER});
  Context* c = call.context();
  if (!c) return;
  if (type != VP_FLOAT) {
    return call.Fail(VP_INVALID_ENUM, "type " + Hex(type) + " (only VP_FLOAT)");
  }
  if (size != 3) {
    return call.Fail(VP_INVALID_VALUE,
                     "size " + std::to_string(size) + " (only 3)");
  }
  if (stride < 0 || stride % 4 != 0 || (stride != 0 && stride < 12)) {
    return call.Fail(VP_INVALID_VALUE, "stride " + std::to_string(stride) +
                                           " (0 or a multiple of 4 >= 12)");
  }
  c->vertex_array.size = size;
  c->vertex_array.type = type;
  c->vertex_array.stride = stride;
  c->vertex_array.pointer = pointer;
  c->vertex_array.buffer = c->array_buffer;
}

void vpGenBuffers(VPsizei n, VPuint* buffers) {
  Call call(CallId::kGenBuffers, n, buffers);
  Context* c = call.context();
  if (!c) return;
  if (n < 0) return call.Fail(VP_INVALID_VALUE, "n < 0");
  if (n > 0 && buffers == nullptr) {
    return call.Fail(VP_INVALID_VALUE, "buffers is null");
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
    call.Fail(VP_OUT_OF_MEMORY, "out of memory");
  }
}

void vpDeleteBuffers(VPsizei n, const VPuint* buffers) {
  Call call(CallId::kDeleteBuffers, n, buffers);
  // The names are read only when the call is valid (it checks n and the
  // pointer before it reads).
  if (n > 0) call.Section(buffers, size_t(n) * sizeof(VPuint));
  Context* c = call.context();
  if (!c) return;
  if (n < 0) return call.Fail(VP_INVALID_VALUE, "n < 0");
  if (n > 0 && buffers == nullptr) {
    return call.Fail(VP_INVALID_VALUE, "buffers is null");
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
  Call call(CallId::kBindBuffer, target, buffer);
  Context* c = call.context();
  if (!c) return;
  if (!ValidBufferTarget(target)) {
    return call.Fail(VP_INVALID_ENUM, "target " + Hex(target));
  }
  if (buffer != 0) {
    try {
      std::unique_ptr<BufferObject>& slot = c->buffers[buffer];
      if (!slot) slot = std::make_unique<BufferObject>();
    } catch (const std::bad_alloc&) {
      return call.Fail(VP_OUT_OF_MEMORY, "out of memory");
    }
  }
  (target == VP_ARRAY_BUFFER ? c->array_buffer : c->element_buffer) = buffer;
}

void vpBufferData(VPenum target, VPsizeiptr size, const void* data, VPenum usage) {
  Call call(CallId::kBufferData, target, size, data, usage);
  Context* c = call.context();
  if (!c) return;
  if (!ValidBufferTarget(target)) {
    return call.Fail(VP_INVALID_ENUM, "target " + Hex(target));
  }
  if (usage != VP_STATIC_DRAW && usage != VP_DYNAMIC_DRAW && usage != VP_STREAM_DRAW) {
    return call.Fail(VP_INVALID_ENUM, "usage " + Hex(usage));
  }
  if (size < 0) return call.Fail(VP_INVALID_VALUE, "size < 0");
  BufferObject* buffer = Bound(c, target);
  if (buffer == nullptr) {
    return call.Fail(VP_INVALID_OPERATION, "no buffer bound to the target");
  }
  if (size > kMaxBufferBytes) {
    return call.Fail(VP_OUT_OF_MEMORY, "size " + std::to_string(size) +
                                           " exceeds the " +
                                           std::to_string(kMaxBufferBytes) +
                                           "-byte buffer limit");
  }
  try {
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    if (data != nullptr && size > 0) {
      call.Section(data, size_t(size));
      std::memcpy(bytes.data(), data, size_t(size));
    }
    buffer->data = std::move(bytes);
  } catch (const std::bad_alloc&) {
    return call.Fail(VP_OUT_OF_MEMORY, "out of memory");
  }
  buffer->usage = usage;
  buffer->cubes.clear();
  buffer->widened.clear();
  buffer->version = ++c->data_versions;
}

void vpBufferSubData(VPenum target, VPintptr offset, VPsizeiptr size, const void* data) {
  Call call(CallId::kBufferSubData, target, offset, size, data);
  Context* c = call.context();
  if (!c) return;
  if (!ValidBufferTarget(target)) {
    return call.Fail(VP_INVALID_ENUM, "target " + Hex(target));
  }
  if (offset < 0 || size < 0) {
    return call.Fail(VP_INVALID_VALUE, "offset or size < 0");
  }
  BufferObject* buffer = Bound(c, target);
  if (buffer == nullptr) {
    return call.Fail(VP_INVALID_OPERATION, "no buffer bound to the target");
  }
  if (size_t(offset) > buffer->data.size() ||
      size_t(size) > buffer->data.size() - size_t(offset)) {
    // The end in size_t: offset + size can overflow VPintptr (undefined).
    return call.Fail(VP_INVALID_VALUE,
                     "range [" + std::to_string(offset) + ", " +
                         std::to_string(size_t(offset) + size_t(size)) +
                         ") beyond the buffer's " +
                         std::to_string(buffer->data.size()) + " bytes");
  }
  if (size > 0 && data == nullptr) {
    return call.Fail(VP_INVALID_VALUE, "data is null");
  }
  if (size > 0) {
    call.Section(data, size_t(size));
    std::memcpy(buffer->data.data() + offset, data, size_t(size));
  }
  buffer->cubes.clear();
  buffer->widened.clear();
  buffer->version = ++c->data_versions;
}

VPboolean vpIsBuffer(VPuint buffer) {
  Call call(CallId::kIsBuffer, buffer);
  Context* c = call.context();
  if (!c) return VP_FALSE;
  auto it = c->buffers.find(buffer);
  const VPboolean result = it != c->buffers.end() && it->second != nullptr ? VP_TRUE : VP_FALSE;
  call.Trace(uint32_t(result));
  return result;
}

// --------------------------------------------------------------- draws --

void vpDrawArrays(VPenum mode, VPint first, VPsizei count) {
  Call call(CallId::kDrawArrays, mode, first, count);
  Context* c = call.context();
  if (!c) return;
  TraceCall& t = call.trace();
  if (mode != VP_TRIANGLES) {
    return call.Fail(VP_INVALID_ENUM,
                     "mode " + Hex(mode) + " (only VP_TRIANGLES)");
  }
  if (first < 0 || count < 0) {
    return call.Fail(VP_INVALID_VALUE, "first or count < 0");
  }
  PositionSource source;
  if (!ResolvePositions(call, &source)) return;
  if (size_t(first) + size_t(count) > source.available) {
    return call.Fail(VP_INVALID_OPERATION,
                     "vertices [" + std::to_string(first) + ", " +
                         std::to_string(size_t(first) + size_t(count)) +
                         ") beyond the buffer's " +
                         std::to_string(source.available));
  }
  // Client memory is gone at replay: the vertices the draw reads go along.
  if (t && c->vertex_array.buffer == 0) {
    t->VertexSection(source.base, source.stride_floats, size_t(first), size_t(count));
  }
  StaticCube(&source, size_t(first), size_t(count));
  DrawCall draw = BaseCall(c, source);
  if (!ResolveAttributes(call, size_t(first) + size_t(count), &draw)) return;
  if (t)
    TraceAttributes(current_recorder, c, draw, size_t(first), size_t(count));
  draw.positions = source.base + size_t(first) * source.stride_floats;
  if (draw.normals != nullptr)
    draw.normals += size_t(first) * draw.normal_stride_floats;
  if (draw.colors != nullptr)
    draw.colors += size_t(first) * draw.color_stride_floats;
  draw.vertex_count = size_t(count);
  c->Draw(draw, uint32_t(first), call.name());
}

void vpDrawElements(VPenum mode, VPsizei count, VPenum type, const void* indices) {
  Call call(CallId::kDrawElements, mode, count, type,
            BoundOffset{indices, VP_ELEMENT_ARRAY_BUFFER});
  Context* c = call.context();
  if (!c) return;
  TraceCall& t = call.trace();
  if (mode != VP_TRIANGLES) {
    return call.Fail(VP_INVALID_ENUM,
                     "mode " + Hex(mode) + " (only VP_TRIANGLES)");
  }
  if (type != VP_UNSIGNED_BYTE && type != VP_UNSIGNED_SHORT && type != VP_UNSIGNED_INT) {
    return call.Fail(VP_INVALID_ENUM, "type " + Hex(type));
  }
  if (count < 0) return call.Fail(VP_INVALID_VALUE, "count < 0");
  const size_t index_size = type == VP_UNSIGNED_BYTE ? 1 : type == VP_UNSIGNED_SHORT ? 2 : 4;
  const uint8_t* index_bytes = static_cast<const uint8_t*>(indices);
  if (c->element_buffer != 0) {
    BufferObject* buffer = Bound(c, VP_ELEMENT_ARRAY_BUFFER);
    const size_t offset = reinterpret_cast<size_t>(indices);
    if (buffer == nullptr || offset > buffer->data.size() ||
        size_t(count) * index_size > buffer->data.size() - offset) {
      return call.Fail(VP_INVALID_OPERATION,
                       "indices beyond the element buffer");
    }
    index_bytes = buffer->data.data() + offset;
  } else if (indices == nullptr && count > 0) {
    return call.Fail(VP_INVALID_OPERATION, "indices is null");
  }
  PositionSource source;
  if (!ResolvePositions(call, &source)) return;
  DrawCall draw = BaseCall(c, source);
  std::vector<uint32_t> widened;
  uint32_t largest = 0, smallest = 0;
  BufferObject* element = c->element_buffer != 0 ? Bound(c, VP_ELEMENT_ARRAY_BUFFER) : nullptr;
  if (element != nullptr && element->usage == VP_STATIC_DRAW && count > 0) {
    const size_t offset = reinterpret_cast<size_t>(indices);
    if (offset % index_size != 0) {
      return call.Fail(VP_INVALID_OPERATION,
                       "offset " + std::to_string(offset) +
                           " is not a multiple of the index size");
    }
    if (c->element_buffer >= (VPuint{1} << 30)) {
      return call.Fail(VP_OUT_OF_MEMORY,
                       "element buffer name " +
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
        return call.Fail(VP_OUT_OF_MEMORY, "out of memory");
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
    smallest = range->min;
    draw.resident = &w->resident;
    draw.first_index = uint32_t(first);
    draw.index_min = range->min;
    draw.index_max = range->max;
    draw.index_count = size_t(count);
  } else {
    try {
      widened.resize(size_t(count));
    } catch (const std::bad_alloc&) {
      return call.Fail(VP_OUT_OF_MEMORY, "out of memory");
    }
    for (size_t i = 0; i < size_t(count); ++i) {
      widened[i] = ReadIndex(index_bytes, index_size, i);
      largest = std::max(largest, widened[i]);
      smallest = i == 0 ? widened[i] : std::min(smallest, widened[i]);
    }
    draw.indices = widened.data();
    draw.index_count = widened.size();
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
    return call.Fail(VP_INVALID_OPERATION,
                     "index " + std::to_string(largest) +
                         " beyond the vertex buffer's " +
                         std::to_string(source.available) + " vertices");
  }
  draw.vertex_count = count > 0 ? size_t(largest) + 1 : 0;
  if (count > 0) {
    StaticCube(&source, smallest, size_t(largest) - smallest + 1);
    draw.static_cube = source.cube;
  }
  if (!ResolveAttributes(call, draw.vertex_count, &draw)) return;
  if (t && c->vertex_array.buffer == 0) {
    t->VertexSection(source.base, source.stride_floats, 0, draw.vertex_count);
  }
  if (t) TraceAttributes(current_recorder, c, draw, 0, draw.vertex_count);
  c->Draw(draw, 0, call.name());
}

// ------------------------------------------------------------ precision --

void vpHint(VPenum target, VPenum mode) {
  Call call(CallId::kHint, target, mode);
  Context* c = call.context();
  if (!c) return;
  if (target == VP_FIDELITY_HINT) {
    if (mode == VP_APPROXIMATE_FIDELITY) return c->SetFidelity(Fidelity::kApproximate);
    if (mode == VP_CYCLE_FIDELITY) return c->SetFidelity(Fidelity::kCycle);
    return call.Fail(
        VP_INVALID_ENUM,
        "VP_FIDELITY_HINT mode " + Hex(mode) +
            " (expected VP_APPROXIMATE_FIDELITY or VP_CYCLE_FIDELITY)");
  }
  if (target == VP_OUTPUT_HINT) {
    if (mode == VP_FULL_OUTPUT) return c->SetTimingOnly(false);
    if (mode == VP_TIMING_ONLY) return c->SetTimingOnly(true);
    return call.Fail(VP_INVALID_ENUM,
                     "VP_OUTPUT_HINT mode " + Hex(mode) +
                         " (expected VP_FULL_OUTPUT or VP_TIMING_ONLY)");
  }
  if (target != VP_PRECISION_MODE) {
    return call.Fail(VP_INVALID_ENUM, "target " + Hex(target));
  }
  if (mode == VP_FLOAT32) {
    c->precision.mode = PrecisionMode::kFloat32;
  } else if (mode == VP_UNIFORM_FIXED) {
    c->precision.mode = PrecisionMode::kUniformFixed;
  } else if (mode == VP_VIEW_DEPENDENT) {
    c->precision.mode = PrecisionMode::kViewDependent;
  } else {
    call.Fail(VP_INVALID_ENUM, "precision mode " + Hex(mode));
  }
}

void vpPrecisionf(VPenum pname, VPfloat value) {
  Call call(CallId::kPrecisionf, pname, value);
  if (call) SetPrecision(call, pname, value);
}

void vpPrecisioni(VPenum pname, VPint value) {
  Call call(CallId::kPrecisioni, pname, value);
  if (call) SetPrecision(call, pname, value);
}

// -------------------------------------------------------------- culling --

void vpCullFace(VPenum mode) {
  Call call(CallId::kCullFace, mode);
  Context* c = call.context();
  if (!c) return;
  if (mode != VP_FRONT && mode != VP_BACK && mode != VP_FRONT_AND_BACK) {
    return call.Fail(
        VP_INVALID_ENUM,
        "mode " + Hex(mode) + " (VP_FRONT, VP_BACK or VP_FRONT_AND_BACK)");
  }
  c->cull_face_mode = mode;
}

void vpFrontFace(VPenum mode) {
  Call call(CallId::kFrontFace, mode);
  Context* c = call.context();
  if (!c) return;
  if (mode != VP_CW && mode != VP_CCW) {
    return call.Fail(VP_INVALID_ENUM,
                     "mode " + Hex(mode) + " (VP_CW or VP_CCW)");
  }
  c->front_face = mode;
}

// -------------------------------------------------------------- queries --

void vpGetDoublev(VPenum pname, VPdouble* params) {
  Call call(CallId::kGetDoublev, pname, params);
  Context* c = call.context();
  if (!c) return;
  if (params == nullptr) return call.Fail(VP_INVALID_VALUE, "params is null");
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
      return call.Fail(VP_INVALID_ENUM, "pname " + Hex(pname));
  }
}

void vpGetIntegerv(VPenum pname, VPint* params) {
  Call call(CallId::kGetIntegerv, pname, params);
  Context* c = call.context();
  if (!c) return;
  if (params == nullptr) return call.Fail(VP_INVALID_VALUE, "params is null");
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
      return call.Fail(VP_INVALID_ENUM, "pname " + Hex(pname));
  }
}

// --------------------------------------------------------------- frames --

void vpFinish(void) { EndFrame(CallId::kFinish); }

void vpSwapBuffers(void) { EndFrame(CallId::kSwapBuffers); }

void vpGetFrameStats(VPframestats* stats) {
  Call call(CallId::kGetFrameStats, stats);
  Context* c = call.context();
  if (!c) return;
  if (stats == nullptr) return call.Fail(VP_INVALID_VALUE, "stats is null");
  *stats = c->last_frame_stats();
}

VPuint vpGetStatCount(void) {
  Call call(CallId::kGetStatCount);
  Context* c = call.context();
  if (!c) return 0;
  const VPuint n = VPuint(c->driver().last_frame_stats().size());
  call.Trace(n);
  return n;
}

void vpGetStat(VPuint index, VPstatinfo* info) {
  Call call(CallId::kGetStat, index, info);
  Context* c = call.context();
  if (!c) return;
  const std::vector<StatValue>& rows = c->driver().last_frame_stats();
  if (info == nullptr) return call.Fail(VP_INVALID_VALUE, "info is null");
  if (index >= rows.size()) {
    return call.Fail(VP_INVALID_VALUE,
                     "index " + std::to_string(index) +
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
  Call call(CallId::kGetOutputVertexCount);
  Context* c = call.context();
  if (!c) return 0;
  const VPuint n = VPuint(c->driver().chip().last_frame_output().vertex_count());
  call.Trace(n);
  return n;
}

void vpReadOutputVertices(VPuint first, VPuint count, VPoutputvertex* out) {
  Call call(CallId::kReadOutputVertices, first, count, out);
  Context* c = call.context();
  if (!c) return;
  const FrameOutput& output = c->driver().chip().last_frame_output();
  if (output.timing_only) {
    return call.Fail(VP_INVALID_OPERATION,
                     "the last frame ran with vpHint(VP_OUTPUT_HINT, "
                     "VP_TIMING_ONLY): it has no output vertices");
  }
  if (size_t(first) + size_t(count) > output.vertex_count()) {
    return call.Fail(
        VP_INVALID_VALUE,
        "[" + std::to_string(first) + ", " +
            std::to_string(size_t(first) + count) + ") beyond the " +
            std::to_string(output.vertex_count()) + " output vertices");
  }
  if (count > 0 && out == nullptr) {
    return call.Fail(VP_INVALID_VALUE, "out is null");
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

void SetCapability(const Call& call, VPenum cap, bool on) {
  Context* c = call.context();
  bool* state = CapabilityState(c, cap);
  if (state == nullptr) return call.Fail(VP_INVALID_ENUM, "cap " + Hex(cap));
  *state = on;
}

// GL's mapping of an integer colour component to [-1, 1].
double IntColor(VPint v) { return (2.0 * double(v) + 1.0) / 4294967295.0; }

bool IsColorPname(VPenum p) { return p == VP_AMBIENT || p == VP_DIFFUSE || p == VP_SPECULAR; }

// The values vector form call.id() reads at params: trace::VectorValues of
// its pname (the trace reader's count too, so a replay reads what was
// recorded), traced, and as doubles in v, the rest 0; null when params is.
// `int_colors`: GL maps integer colour components to [-1, 1].
template <typename T>
const double* ReadVector(Call& call, VPenum pname, const T* params,
                         bool int_colors, double v[4]) {
  const int n = trace::VectorValues(call.id(), pname);
  call.Section(params, 4 * size_t(n));
  if (params == nullptr) return nullptr;
  std::fill(v, v + 4, 0.0);
  for (int i = 0; i < n; ++i) {
    if constexpr (std::is_integral_v<T>) {
      v[i] = int_colors ? IntColor(params[i]) : params[i];
    } else {
      v[i] = params[i];
    }
  }
  return v;
}

// vpLight*: `values` as doubles (integer colours already mapped); `count`
// how many the call supplies (1 for the scalar forms).
void SetLight(const Call& call, VPenum light, VPenum pname,
              const double* values, int count) {
  Context* c = call.context();
  if (light < VP_LIGHT0 || light >= VP_LIGHT0 + VP_MAX_LIGHTS_COUNT) {
    return call.Fail(VP_INVALID_ENUM, "light " + Hex(light));
  }
  const bool vector_pname = IsColorPname(pname) || pname == VP_POSITION || pname == VP_SPOT_DIRECTION;
  const bool scalar_pname = pname == VP_SPOT_EXPONENT || pname == VP_SPOT_CUTOFF ||
                            pname == VP_CONSTANT_ATTENUATION || pname == VP_LINEAR_ATTENUATION ||
                            pname == VP_QUADRATIC_ATTENUATION;
  if (!scalar_pname && !(vector_pname && count > 1)) {
    return call.Fail(
        VP_INVALID_ENUM,
        "pname " + Hex(pname) + (vector_pname ? " needs the vector form" : ""));
  }
  if (values == nullptr) return call.Fail(VP_INVALID_VALUE, "params is null");
  const int n = pname == VP_SPOT_DIRECTION ? 3 : vector_pname ? 4 : 1;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      return call.Fail(
          VP_INVALID_VALUE,
          Hex(pname) + " value " + std::to_string(i) + " is not finite");
    }
  }
  const double v = values[0];
  LightSourceState& l = c->lighting.lights[light - VP_LIGHT0];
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
        return call.Fail(VP_INVALID_VALUE,
                         "VP_SPOT_EXPONENT " + Number(v) + " outside [0, 128]");
      }
      l.spot_exponent = v;
      return;
    case VP_SPOT_CUTOFF:
      if (!((v >= 0 && v <= 90) || v == 180)) {
        return call.Fail(VP_INVALID_VALUE, "VP_SPOT_CUTOFF " + Number(v) +
                                               " outside [0, 90] and not 180");
      }
      l.spot_cutoff = v;
      return;
    default:
      if (v < 0) {
        return call.Fail(VP_INVALID_VALUE, "attenuation " + Hex(pname) + " " +
                                               Number(v) + " < 0");
      }
      (pname == VP_CONSTANT_ATTENUATION ? l.constant_attenuation
       : pname == VP_LINEAR_ATTENUATION ? l.linear_attenuation
                                        : l.quadratic_attenuation) = v;
      return;
  }
}

void SetLightModel(const Call& call, VPenum pname, const double* values,
                   int count) {
  Context* c = call.context();
  if (pname != VP_LIGHT_MODEL_AMBIENT && pname != VP_LIGHT_MODEL_LOCAL_VIEWER &&
      pname != VP_LIGHT_MODEL_TWO_SIDE) {
    return call.Fail(VP_INVALID_ENUM, "pname " + Hex(pname));
  }
  if (pname == VP_LIGHT_MODEL_AMBIENT && count == 1) {
    return call.Fail(VP_INVALID_ENUM,
                     "VP_LIGHT_MODEL_AMBIENT needs the vector form");
  }
  if (values == nullptr) return call.Fail(VP_INVALID_VALUE, "params is null");
  const int n = pname == VP_LIGHT_MODEL_AMBIENT ? 4 : 1;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      return call.Fail(VP_INVALID_VALUE,
                       "value " + std::to_string(i) + " is not finite");
    }
  }
  if (pname == VP_LIGHT_MODEL_AMBIENT) {
    std::copy(values, values + 4, c->lighting.global_ambient.begin());
  } else if (pname == VP_LIGHT_MODEL_LOCAL_VIEWER) {
    c->lighting.local_viewer = values[0] != 0;
  } else {
    if (values[0] != 0) {
      return call.Fail(VP_INVALID_VALUE,
                       "VP_LIGHT_MODEL_TWO_SIDE: two-sided lighting is "
                       "not modelled (the chip lights front faces only and "
                       "outputs one colour per vertex; GL's per-polygon "
                       "choice of the back colour is triangle setup, "
                       "outside the model); set it to 0");
    }
    c->lighting.two_side = false;
  }
}

bool ValidFace(VPenum face) {
  return face == VP_FRONT || face == VP_BACK || face == VP_FRONT_AND_BACK;
}

void SetMaterial(const Call& call, VPenum face, VPenum pname,
                 const double* values, int count) {
  Context* c = call.context();
  if (!ValidFace(face)) return call.Fail(VP_INVALID_ENUM, "face " + Hex(face));
  const bool vector_pname = pname == VP_AMBIENT || pname == VP_DIFFUSE || pname == VP_SPECULAR ||
                            pname == VP_EMISSION || pname == VP_AMBIENT_AND_DIFFUSE;
  if (pname != VP_SHININESS && !(vector_pname && count > 1)) {
    return call.Fail(
        VP_INVALID_ENUM,
        "pname " + Hex(pname) + (vector_pname ? " needs the vector form" : ""));
  }
  if (values == nullptr) return call.Fail(VP_INVALID_VALUE, "params is null");
  const int n = vector_pname ? 4 : 1;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      return call.Fail(VP_INVALID_VALUE,
                       "value " + std::to_string(i) + " is not finite");
    }
  }
  if (pname == VP_SHININESS && !(values[0] >= 0 && values[0] <= 128)) {
    return call.Fail(VP_INVALID_VALUE,
                     "VP_SHININESS " + Number(values[0]) + " outside [0, 128]");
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

void SetArrayPointer(const Call& call, VertexArrayState* array, VPint size,
                     VPenum type, VPsizei stride, const void* pointer) {
  Context* c = call.context();
  if (type != VP_FLOAT) {
    return call.Fail(VP_INVALID_ENUM, "type " + Hex(type) + " (only VP_FLOAT)");
  }
  if (stride < 0 || stride % 4 != 0 || (stride != 0 && stride < 4 * size)) {
    return call.Fail(VP_INVALID_VALUE, "stride " + std::to_string(stride) +
                                           " (0 or a multiple of 4 >= " +
                                           std::to_string(4 * size) + ")");
  }
  array->size = size;
  array->type = type;
  array->stride = stride;
  array->pointer = pointer;
  array->buffer = c->array_buffer;
}

// vpEnable and vpDisable.
void SetCapabilityCall(CallId id, VPenum cap, bool on) {
  Call call(id, cap);
  if (call) SetCapability(call, cap, on);
}

}  // namespace
}  // namespace vpsim

extern "C" {

void vpEnable(VPenum cap) { SetCapabilityCall(CallId::kEnable, cap, true); }

void vpDisable(VPenum cap) { SetCapabilityCall(CallId::kDisable, cap, false); }

VPboolean vpIsEnabled(VPenum cap) {
  Call call(CallId::kIsEnabled, cap);
  Context* c = call.context();
  if (!c) return VP_FALSE;
  const bool* state = CapabilityState(c, cap);
  const VPboolean result = state != nullptr && *state ? VP_TRUE : VP_FALSE;
  call.Trace(uint32_t(result));
  if (state == nullptr) call.Fail(VP_INVALID_ENUM, "cap " + Hex(cap));
  return result;
}

// The scalar forms pass their one value as a double, the vector forms the
// values ReadVector read (count 4: the vector form).

void vpLightf(VPenum light, VPenum pname, VPfloat param) {
  Call call(CallId::kLightf, light, pname, param);
  const double v = param;
  if (call) SetLight(call, light, pname, &v, 1);
}

void vpLightfv(VPenum light, VPenum pname, const VPfloat* params) {
  Call call(CallId::kLightfv, light, pname, params);
  double v[4];
  const double* values = ReadVector(call, pname, params, false, v);
  if (call) SetLight(call, light, pname, values, 4);
}

void vpLighti(VPenum light, VPenum pname, VPint param) {
  Call call(CallId::kLighti, light, pname, param);
  const double v = param;
  if (call) SetLight(call, light, pname, &v, 1);
}

void vpLightiv(VPenum light, VPenum pname, const VPint* params) {
  Call call(CallId::kLightiv, light, pname, params);
  double v[4];
  const double* values =
      ReadVector(call, pname, params, IsColorPname(pname), v);
  if (call) SetLight(call, light, pname, values, 4);
}

void vpLightModelf(VPenum pname, VPfloat param) {
  Call call(CallId::kLightModelf, pname, param);
  const double v = param;
  if (call) SetLightModel(call, pname, &v, 1);
}

void vpLightModelfv(VPenum pname, const VPfloat* params) {
  Call call(CallId::kLightModelfv, pname, params);
  double v[4];
  const double* values = ReadVector(call, pname, params, false, v);
  if (call) SetLightModel(call, pname, values, 4);
}

void vpLightModeli(VPenum pname, VPint param) {
  Call call(CallId::kLightModeli, pname, param);
  const double v = param;
  if (call) SetLightModel(call, pname, &v, 1);
}

void vpLightModeliv(VPenum pname, const VPint* params) {
  Call call(CallId::kLightModeliv, pname, params);
  double v[4];
  const double* values =
      ReadVector(call, pname, params, pname == VP_LIGHT_MODEL_AMBIENT, v);
  if (call) SetLightModel(call, pname, values, 4);
}

void vpMaterialf(VPenum face, VPenum pname, VPfloat param) {
  Call call(CallId::kMaterialf, face, pname, param);
  const double v = param;
  if (call) SetMaterial(call, face, pname, &v, 1);
}

void vpMaterialfv(VPenum face, VPenum pname, const VPfloat* params) {
  Call call(CallId::kMaterialfv, face, pname, params);
  double v[4];
  const double* values = ReadVector(call, pname, params, false, v);
  if (call) SetMaterial(call, face, pname, values, 4);
}

void vpColorMaterial(VPenum face, VPenum mode) {
  Call call(CallId::kColorMaterial, face, mode);
  Context* c = call.context();
  if (!c) return;
  if (!ValidFace(face)) return call.Fail(VP_INVALID_ENUM, "face " + Hex(face));
  ColorMaterialMode m;
  switch (mode) {
    case VP_EMISSION: m = ColorMaterialMode::kEmission; break;
    case VP_AMBIENT: m = ColorMaterialMode::kAmbient; break;
    case VP_DIFFUSE: m = ColorMaterialMode::kDiffuse; break;
    case VP_SPECULAR: m = ColorMaterialMode::kSpecular; break;
    case VP_AMBIENT_AND_DIFFUSE: m = ColorMaterialMode::kAmbientAndDiffuse; break;
    default:
      return call.Fail(VP_INVALID_ENUM, "mode " + Hex(mode));
  }
  c->lighting.color_material_mode = m;
}

void vpShadeModel(VPenum mode) {
  Call call(CallId::kShadeModel, mode);
  Context* c = call.context();
  if (!c) return;
  if (mode != VP_FLAT && mode != VP_SMOOTH) {
    return call.Fail(VP_INVALID_ENUM, "mode " + Hex(mode));
  }
  c->lighting.flat_shading = mode == VP_FLAT;
}

void vpNormal3f(VPfloat nx, VPfloat ny, VPfloat nz) {
  Call call(CallId::kNormal3f, nx, ny, nz);
  Context* c = call.context();
  if (!c) return;
  if (!std::isfinite(nx) || !std::isfinite(ny) || !std::isfinite(nz)) {
    return call.Fail(VP_INVALID_VALUE, "a component is not finite");
  }
  c->current_normal[0] = nx;
  c->current_normal[1] = ny;
  c->current_normal[2] = nz;
}

// vpColor3f (alpha 1) and vpColor4f.
static void SetColor(const Call& call, const float v[4]) {
  if (!call) return;
  for (int i = 0; i < 4; ++i) {
    if (!(v[i] >= 0 && v[i] <= 1)) {
      return call.Fail(VP_INVALID_VALUE, "component " + std::to_string(i) +
                                             " " + Number(v[i]) +
                                             " outside [0, 1]");
    }
  }
  std::copy(v, v + 4, call.context()->current_color);
}

void vpColor3f(VPfloat r, VPfloat g, VPfloat b) {
  const float v[4] = {r, g, b, 1};
  SetColor(Call(CallId::kColor3f, r, g, b), v);
}

void vpColor4f(VPfloat r, VPfloat g, VPfloat b, VPfloat a) {
  const float v[4] = {r, g, b, a};
  SetColor(Call(CallId::kColor4f, r, g, b, a), v);
}

void vpNormalPointer(VPenum type, VPsizei stride, const void* pointer) {
  Call call(CallId::kNormalPointer, type, stride,
            BoundOffset{pointer, VP_ARRAY_BUFFER});
  Context* c = call.context();
  if (!c) return;
  SetArrayPointer(call, &c->normal_array, 3, type, stride, pointer);
}

void vpColorPointer(VPint size, VPenum type, VPsizei stride, const void* pointer) {
  Call call(CallId::kColorPointer, size, type, stride,
            BoundOffset{pointer, VP_ARRAY_BUFFER});
  Context* c = call.context();
  if (!c) return;
  if (size != 3 && size != 4) {
    return call.Fail(VP_INVALID_VALUE,
                     "size " + std::to_string(size) + " (3 or 4)");
  }
  SetArrayPointer(call, &c->color_array, size, type, stride, pointer);
}

}  // extern "C"
