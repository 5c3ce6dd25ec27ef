#include "workloads/trace_replay.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "api/context.h"

namespace vpsim {
namespace {

using trace::CallId;
using trace::PointerKind;

// Non-null memory for a pointer the call will not read (a zero-length
// section, a count <= 0): null would be a different call.
const float kNothing[4] = {0, 0, 0, 0};

// The largest vpGenBuffers count replay allocates for: the recording client
// needed 4 bytes per name and the API a map entry each, so a larger count is
// a corrupt or crafted trace rather than a workload.
constexpr int32_t kMaxGenBuffers = 1 << 24;

VPint Binding(VPenum pname) {
  VPint v = 0;
  vpGetIntegerv(pname, &v);
  return v;
}

std::string Hex(uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04X", v);
  return text;
}

template <typename T>
std::vector<T> Copy(std::span<const uint8_t> bytes) {
  // The sections sit at arbitrary byte offsets; the API reads floats and
  // names through typed pointers, so they need aligned copies.
  std::vector<T> out(bytes.size() / sizeof(T));
  if (!out.empty())
    std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

// Points the vertex array at client memory without changing the array buffer
// binding (vpVertexPointer takes the binding as it finds it).
void PointVertices(const void* pointer) {
  const VPint bound = Binding(VP_ARRAY_BUFFER_BINDING);
  if (bound != 0) vpBindBuffer(VP_ARRAY_BUFFER, 0);
  vpVertexPointer(3, VP_FLOAT, 0, pointer);
  if (bound != 0) vpBindBuffer(VP_ARRAY_BUFFER, VPuint(bound));
}

// Points the normal and colour arrays at a draw's recorded client-memory
// sections for the draw (shifted back by `first` vertices, which the API
// adds), and back at null after it; the array buffer binding is kept.
class ClientAttributes {
 public:
  ClientAttributes(const TraceCall& c, size_t first, VPint color_size)
      : color_size_(color_size) {
    if (c.has_normals) {
      normals_ = Copy<float>(c.normals);
      pointed_normals_ = true;
      Point([&] {
        vpNormalPointer(VP_FLOAT, 0, Shift(normals_, first, 3));
      });
    }
    if (c.has_colors) {
      colors_ = Copy<float>(c.colors);
      pointed_colors_ = true;
      Point([&] { vpColorPointer(4, VP_FLOAT, 0, Shift(colors_, first, 4)); });
    }
  }
  ~ClientAttributes() {
    if (pointed_normals_) Point([] { vpNormalPointer(VP_FLOAT, 0, nullptr); });
    if (pointed_colors_) {
      Point([&] { vpColorPointer(color_size_, VP_FLOAT, 0, nullptr); });
    }
  }
  ClientAttributes(const ClientAttributes&) = delete;
  ClientAttributes& operator=(const ClientAttributes&) = delete;

 private:
  template <typename F>
  static void Point(F f) {
    const VPint bound = Binding(VP_ARRAY_BUFFER_BINDING);
    if (bound != 0) vpBindBuffer(VP_ARRAY_BUFFER, 0);
    f();
    if (bound != 0) vpBindBuffer(VP_ARRAY_BUFFER, VPuint(bound));
  }
  static const void* Shift(const std::vector<float>& v, size_t first, size_t floats) {
    const float* base = v.empty() ? kNothing : v.data();
    return reinterpret_cast<const void*>(reinterpret_cast<uintptr_t>(base) -
                                         uintptr_t(first) * floats * 4);
  }
  VPint color_size_;
  std::vector<float> normals_, colors_;
  bool pointed_normals_ = false, pointed_colors_ = false;
};

void CollectFrame(uint64_t frame, ReplayResult* result) {
  ReplayFrame f;
  f.frame = frame;
  vpGetFrameStats(&f.stats);
  const VPuint n = vpGetStatCount();
  for (VPuint i = 0; i < n; ++i) {
    VPstatinfo info;
    vpGetStat(i, &info);
    f.all_stats.emplace_back(std::string(info.group) + "." + info.name,
                             info.value);
  }
  result->frames.push_back(std::move(f));
}

}  // namespace

Status ReplayTrace(const Trace& trace, const ReplayOptions& options,
                   ReplayResult* result) {
  VPenum mode = 0;
  if (options.mode == "uniform") {
    mode = VP_UNIFORM_FIXED;
  } else if (options.mode == "float32") {
    mode = VP_FLOAT32;
  } else if (!options.mode.empty()) {
    return Status::Error("replay: mode " + options.mode +
                         ": expected uniform or float32");
  }
  VPenum fidelity = 0;
  if (options.fidelity == "approximate") {
    fidelity = VP_APPROXIMATE_FIDELITY;
  } else if (options.fidelity == "cycle") {
    fidelity = VP_CYCLE_FIDELITY;
  } else if (!options.fidelity.empty()) {
    return Status::Error("replay: fidelity " + options.fidelity +
                         ": expected approximate or cycle");
  }
  char error[1024] = "";
  VPcontext* context =
      options.chip_config_path.empty()
          ? vpCreateContext()
          : vpCreateContextFromConfig(options.chip_config_path.c_str(), error,
                                      sizeof error);
  if (context == nullptr) {
    return Status::Error(error[0] != '\0' ? error
                                          : "replay: cannot create a context");
  }
  struct Destroy {
    VPcontext* context;
    ~Destroy() { vpDestroyContext(context); }
  } destroy{context};
  vpMakeCurrent(context);
  *result = ReplayResult();
  if (mode != 0) vpHint(VP_PRECISION_MODE, mode);
  if (fidelity != 0) vpHint(VP_FIDELITY_HINT, fidelity);
  if (options.prepare_context) {
    if (Status s = options.prepare_context(context); !s.ok()) return s;
  }

  VPint int_scratch[16];
  VPdouble double_scratch[16];
  VPframestats stats_scratch;
  VPstatinfo stat_scratch;
  std::vector<VPoutputvertex> output_scratch;
  VPint color_size = 4;  // of the last vpColorPointer, restored after draws
  for (const TraceCall& c : trace.calls) {
    auto fail = [&](const std::string& reason) {
      return Status::Error(trace.name + ": offset " + std::to_string(c.offset) +
                           ": " + trace::Signature(uint32_t(c.id))->name +
                           ": " + reason);
    };
    const bool null = c.pointer == PointerKind::kNull;
    ++result->calls;
    switch (c.id) {
      case CallId::kGetError: {
        const VPenum e = vpGetError();
        if (e != VP_NO_ERROR) ++result->errors;
        if (e != c.U32(0) && result->error_mismatches++ == 0) {
          result->first_mismatch = "offset " + std::to_string(c.offset) +
                                   ": vpGetError returned " + Hex(e) +
                                   ", recorded " + Hex(c.U32(0));
        }
        break;
      }
      case CallId::kGetErrorMessage:
        vpGetErrorMessage();
        break;
      case CallId::kMatrixMode:
        vpMatrixMode(c.U32(0));
        break;
      case CallId::kLoadIdentity:
        vpLoadIdentity();
        break;
      case CallId::kLoadMatrixf:
      case CallId::kMultMatrixf: {
        const std::vector<float> m = Copy<float>(c.data);
        const float* p = c.has_data ? m.data() : nullptr;
        c.id == CallId::kLoadMatrixf ? vpLoadMatrixf(p) : vpMultMatrixf(p);
        break;
      }
      case CallId::kLoadMatrixd:
      case CallId::kMultMatrixd: {
        const std::vector<double> m = Copy<double>(c.data);
        const double* p = c.has_data ? m.data() : nullptr;
        c.id == CallId::kLoadMatrixd ? vpLoadMatrixd(p) : vpMultMatrixd(p);
        break;
      }
      case CallId::kPushMatrix:
        vpPushMatrix();
        break;
      case CallId::kPopMatrix:
        vpPopMatrix();
        break;
      case CallId::kTranslatef:
        vpTranslatef(c.F32(0), c.F32(1), c.F32(2));
        break;
      case CallId::kTranslated:
        vpTranslated(c.F64(0), c.F64(1), c.F64(2));
        break;
      case CallId::kRotatef:
        vpRotatef(c.F32(0), c.F32(1), c.F32(2), c.F32(3));
        break;
      case CallId::kRotated:
        vpRotated(c.F64(0), c.F64(1), c.F64(2), c.F64(3));
        break;
      case CallId::kScalef:
        vpScalef(c.F32(0), c.F32(1), c.F32(2));
        break;
      case CallId::kScaled:
        vpScaled(c.F64(0), c.F64(1), c.F64(2));
        break;
      case CallId::kFrustum:
        vpFrustum(c.F64(0), c.F64(1), c.F64(2), c.F64(3), c.F64(4), c.F64(5));
        break;
      case CallId::kOrtho:
        vpOrtho(c.F64(0), c.F64(1), c.F64(2), c.F64(3), c.F64(4), c.F64(5));
        break;
      case CallId::kViewport:
        vpViewport(c.I32(0), c.I32(1), c.I32(2), c.I32(3));
        break;
      case CallId::kDepthRange:
        vpDepthRange(c.F64(0), c.F64(1));
        break;
      case CallId::kEnableClientState:
        vpEnableClientState(c.U32(0));
        break;
      case CallId::kDisableClientState:
        vpDisableClientState(c.U32(0));
        break;
      case CallId::kVertexPointer: {
        const bool bound = Binding(VP_ARRAY_BUFFER_BINDING) != 0;
        if (c.pointer == PointerKind::kOffset && !bound) {
          return fail("a buffer offset with no array buffer bound");
        }
        if (c.pointer == PointerKind::kClient && bound) {
          return fail("client memory with an array buffer bound");
        }
        // Client memory is aimed at the recorded vertices by each draw that
        // read it; until then it is null.
        const void* p =
            c.pointer == PointerKind::kOffset
                ? reinterpret_cast<const void*>(uintptr_t(c.pointer_value))
                : nullptr;
        vpVertexPointer(c.I32(0), c.U32(1), c.I32(2), p);
        break;
      }
      case CallId::kGenBuffers: {
        if (c.I32(0) > kMaxGenBuffers) {
          return fail("count " + std::to_string(c.I32(0)) + " beyond " +
                      std::to_string(kMaxGenBuffers));
        }
        std::vector<VPuint> names(size_t(std::max(c.I32(0), 1)));
        vpGenBuffers(c.I32(0), null ? nullptr : names.data());
        break;
      }
      case CallId::kDeleteBuffers: {
        const std::vector<VPuint> names = Copy<VPuint>(c.data);
        const VPuint* p = null ? nullptr
                          : c.has_data
                              ? names.data()
                              : reinterpret_cast<const VPuint*>(kNothing);
        vpDeleteBuffers(c.I32(0), p);
        break;
      }
      case CallId::kBindBuffer:
        vpBindBuffer(c.U32(0), c.U32(1));
        break;
      case CallId::kBufferData:
        // Without a section the call failed before reading: null fails alike.
        vpBufferData(c.U32(0), VPsizeiptr(c.I64(1)),
                     c.has_data ? c.data.data() : nullptr, c.U32(3));
        break;
      case CallId::kBufferSubData: {
        // The recorded bytes if the call read them; a client pointer it did
        // not read (size 0) stays non-null; one that failed earlier becomes
        // null, which fails at the same check or at "data is null", unread.
        const void* p = nullptr;
        if (c.has_data) {
          p = c.data.empty() ? static_cast<const void*>(kNothing)
                             : c.data.data();
        } else if (!null && c.I64(2) == 0) {
          p = kNothing;
        }
        vpBufferSubData(c.U32(0), VPintptr(c.I64(1)), VPsizeiptr(c.I64(2)), p);
        break;
      }
      case CallId::kIsBuffer:
        vpIsBuffer(c.U32(0));
        break;
      case CallId::kDrawArrays: {
        const ClientAttributes attributes(c, size_t(std::max(c.I32(1), 0)), color_size);
        if (!c.has_vertices) {
          vpDrawArrays(c.U32(0), c.I32(1), c.I32(2));
          break;
        }
        const std::vector<float> vertices = Copy<float>(c.vertices);
        const float* base = vertices.empty() ? kNothing : vertices.data();
        // The API adds first * 12 bytes to the pointer; the copy holds only
        // the vertices from first on.
        PointVertices(reinterpret_cast<const void*>(
            reinterpret_cast<uintptr_t>(base) - uintptr_t(c.I32(1)) * 12));
        SetClientVertexLimit(size_t(std::max(c.I32(1), 0)) + vertices.size() / 3);
        vpDrawArrays(c.U32(0), c.I32(1), c.I32(2));
        SetClientVertexLimit(SIZE_MAX);
        PointVertices(nullptr);
        break;
      }
      case CallId::kDrawElements: {
        const bool element_bound =
            Binding(VP_ELEMENT_ARRAY_BUFFER_BINDING) != 0;
        if (c.pointer == PointerKind::kOffset && !element_bound) {
          return fail("an index buffer offset with no element buffer bound");
        }
        if (c.pointer == PointerKind::kClient && element_bound) {
          return fail("client indices with an element buffer bound");
        }
        const void* indices =
            c.pointer == PointerKind::kOffset
                ? reinterpret_cast<const void*>(uintptr_t(c.pointer_value))
            : c.has_indices
                ? (c.indices.empty() ? static_cast<const void*>(kNothing)
                                     : c.indices.data())
                : nullptr;
        if (!c.has_vertices && !c.has_normals && !c.has_colors) {
          vpDrawElements(c.U32(0), c.I32(1), c.U32(2), indices);
          break;
        }
        const ClientAttributes attributes(c, 0, color_size);
        const std::vector<float> vertices = Copy<float>(c.vertices);
        if (c.has_vertices) PointVertices(vertices.empty() ? kNothing : vertices.data());
        // Indices from an element buffer are read from the buffer replay has
        // rebuilt, as the live draw read them (a static buffer's stay
        // resident on the chip: same bus bytes); the API is told how many
        // vertices the copy holds, so an index beyond it (a crafted trace
        // whose recorded indices differ from the buffer's) fails the draw
        // instead of reading past the copy.
        SetClientVertexLimit(c.has_vertices ? vertices.size() / 3 : SIZE_MAX);
        vpDrawElements(c.U32(0), c.I32(1), c.U32(2), indices);
        SetClientVertexLimit(SIZE_MAX);
        if (c.has_vertices) PointVertices(nullptr);
        break;
      }
      case CallId::kEnable:
        vpEnable(c.U32(0));
        break;
      case CallId::kDisable:
        vpDisable(c.U32(0));
        break;
      case CallId::kIsEnabled:
        vpIsEnabled(c.U32(0));
        break;
      case CallId::kLightf:
        vpLightf(c.U32(0), c.U32(1), c.F32(2));
        break;
      case CallId::kLighti:
        vpLighti(c.U32(0), c.U32(1), c.I32(2));
        break;
      case CallId::kLightModelf:
        vpLightModelf(c.U32(0), c.F32(1));
        break;
      case CallId::kLightModeli:
        vpLightModeli(c.U32(0), c.I32(1));
        break;
      case CallId::kMaterialf:
        vpMaterialf(c.U32(0), c.U32(1), c.F32(2));
        break;
      case CallId::kLightfv:
      case CallId::kLightiv:
      case CallId::kLightModelfv:
      case CallId::kLightModeliv:
      case CallId::kMaterialfv: {
        // The reader checked the data against what the pname reads; four
        // values of room whatever the pname.
        uint32_t values[4] = {0, 0, 0, 0};
        if (c.has_data) std::memcpy(values, c.data.data(), std::min<size_t>(c.data.size(), 16));
        const void* p = null ? nullptr : values;
        switch (c.id) {
          case CallId::kLightfv:
            vpLightfv(c.U32(0), c.U32(1), static_cast<const VPfloat*>(p));
            break;
          case CallId::kLightiv:
            vpLightiv(c.U32(0), c.U32(1), static_cast<const VPint*>(p));
            break;
          case CallId::kLightModelfv:
            vpLightModelfv(c.U32(0), static_cast<const VPfloat*>(p));
            break;
          case CallId::kLightModeliv:
            vpLightModeliv(c.U32(0), static_cast<const VPint*>(p));
            break;
          default:
            vpMaterialfv(c.U32(0), c.U32(1), static_cast<const VPfloat*>(p));
            break;
        }
        break;
      }
      case CallId::kColorMaterial:
        vpColorMaterial(c.U32(0), c.U32(1));
        break;
      case CallId::kShadeModel:
        vpShadeModel(c.U32(0));
        break;
      case CallId::kNormal3f:
        vpNormal3f(c.F32(0), c.F32(1), c.F32(2));
        break;
      case CallId::kColor3f:
        vpColor3f(c.F32(0), c.F32(1), c.F32(2));
        break;
      case CallId::kColor4f:
        vpColor4f(c.F32(0), c.F32(1), c.F32(2), c.F32(3));
        break;
      case CallId::kNormalPointer:
      case CallId::kColorPointer: {
        const bool bound = Binding(VP_ARRAY_BUFFER_BINDING) != 0;
        if (c.pointer == PointerKind::kOffset && !bound) {
          return fail("a buffer offset with no array buffer bound");
        }
        if (c.pointer == PointerKind::kClient && bound) {
          return fail("client memory with an array buffer bound");
        }
        const void* p = c.pointer == PointerKind::kOffset
                            ? reinterpret_cast<const void*>(uintptr_t(c.pointer_value))
                            : nullptr;
        if (c.id == CallId::kNormalPointer) {
          vpNormalPointer(c.U32(0), c.I32(1), p);
        } else {
          vpColorPointer(c.I32(0), c.U32(1), c.I32(2), p);
          if (c.I32(0) == 3 || c.I32(0) == 4) color_size = c.I32(0);
        }
        break;
      }
      case CallId::kHint: {
        VPenum m = c.U32(1);
        if (mode != 0 && c.U32(0) == VP_PRECISION_MODE &&
            (m == VP_FLOAT32 || m == VP_UNIFORM_FIXED)) {
          m = mode;
        }
        if (fidelity != 0 && c.U32(0) == VP_FIDELITY_HINT) m = fidelity;
        vpHint(c.U32(0), m);
        break;
      }
      case CallId::kPrecisionf:
        vpPrecisionf(c.U32(0), c.F32(1));
        break;
      case CallId::kPrecisioni:
        vpPrecisioni(c.U32(0), c.I32(1));
        break;
      case CallId::kCullFace:
        vpCullFace(c.U32(0));
        break;
      case CallId::kFrontFace:
        vpFrontFace(c.U32(0));
        break;
      case CallId::kGetIntegerv:
        vpGetIntegerv(c.U32(0), null ? nullptr : int_scratch);
        break;
      case CallId::kGetDoublev:
        vpGetDoublev(c.U32(0), null ? nullptr : double_scratch);
        break;
      case CallId::kFinish:
      case CallId::kSwapBuffers:
        c.id == CallId::kFinish ? vpFinish() : vpSwapBuffers();
        CollectFrame(uint64_t(c.I64(0)), result);
        break;
      case CallId::kGetFrameStats:
        vpGetFrameStats(null ? nullptr : &stats_scratch);
        break;
      case CallId::kGetStatCount:
        vpGetStatCount();
        break;
      case CallId::kGetStat:
        vpGetStat(c.U32(0), null ? nullptr : &stat_scratch);
        break;
      case CallId::kGetOutputVertexCount:
        vpGetOutputVertexCount();
        break;
      case CallId::kReadOutputVertices: {
        VPoutputvertex* out = nullptr;
        if (!null) {
          // Sized by what the call may write, never by the recorded count
          // alone: an out-of-range request fails before writing.
          const uint64_t available = vpGetOutputVertexCount();
          if (uint64_t(c.U32(0)) + c.U32(1) <= available && c.U32(1) > 0) {
            output_scratch.resize(c.U32(1));
          } else {
            output_scratch.resize(1);
          }
          out = output_scratch.data();
        }
        vpReadOutputVertices(c.U32(0), c.U32(1), out);
        break;
      }
      case CallId::kBegin:
      case CallId::kEnd:
        break;
    }
  }
  return Status::Ok();
}

}  // namespace vpsim
