#include "analysis/osmesa_rasteriser.h"

#include <dlfcn.h>

#include <cstring>
#include <mutex>

#include "core/check.h"

#if VPSIM_HAVE_OSMESA_HEADERS
#include <GL/gl.h>
#include <GL/osmesa.h>
#endif

#ifndef VPSIM_OSMESA_LIBRARY
#define VPSIM_OSMESA_LIBRARY "libOSMesa.so.8"
#endif

#if defined(__SANITIZE_ADDRESS__)
#define VPSIM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VPSIM_ASAN 1
#endif
#endif

#if VPSIM_HAVE_OSMESA_HEADERS && defined(VPSIM_ASAN)
// Mesa keeps allocations of its own past OSMesaDestroyContext (the buffers
// OSMesaMakeCurrent makes, llvmpipe's state) and the library is never
// unloaded (see the header); LeakSanitizer is told about Mesa's, not
// vpsim's. Any program that links this file rasterises with OSMesa; the
// Mesa oracle test (tests/oracle), which does not, has its own.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

namespace vpsim::analysis {

#if VPSIM_HAVE_OSMESA_HEADERS

struct OsmesaRasteriser::Gl {
  OSMesaContext (*CreateContextExt)(GLenum, GLint, GLint, GLint, OSMesaContext);
  GLboolean (*MakeCurrent)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  void (*DestroyContext)(OSMesaContext);
  OSMESAproc (*GetProcAddress)(const char*);
  void (*ClearColor)(GLclampf, GLclampf, GLclampf, GLclampf);
  void (*ClearDepth)(GLclampd);
  void (*Clear)(GLbitfield);
  void (*Enable)(GLenum);
  void (*Disable)(GLenum);
  void (*DepthFunc)(GLenum);
  void (*ShadeModel)(GLenum);
  void (*Viewport)(GLint, GLint, GLsizei, GLsizei);
  void (*MatrixMode)(GLenum);
  void (*LoadIdentity)();
  void (*Ortho)(GLdouble, GLdouble, GLdouble, GLdouble, GLdouble, GLdouble);
  void (*EnableClientState)(GLenum);
  void (*VertexPointer)(GLint, GLenum, GLsizei, const void*);
  void (*ColorPointer)(GLint, GLenum, GLsizei, const void*);
  void (*DrawElements)(GLenum, GLsizei, GLenum, const void*);
  void (*Finish)();
  GLenum (*GetError)();
};

namespace {

// The library handle, opened once per process (see the header: never closed).
void* OsmesaLibrary(std::string* why_not) {
  static std::once_flag once;
  static void* handle = nullptr;
  static std::string error;
  std::call_once(once, [] {
    int flags = RTLD_NOW | RTLD_LOCAL;
#if !defined(VPSIM_ASAN)
    flags |= RTLD_DEEPBIND;
#endif
    handle = dlopen(VPSIM_OSMESA_LIBRARY, flags);
    if (handle == nullptr) {
      const char* e = dlerror();
      error = std::string("cannot load ") + VPSIM_OSMESA_LIBRARY + " (" +
              (e != nullptr ? e : "unknown dlopen error") +
              "); install libosmesa6-dev (scripts/install-deps.sh)";
    }
  });
  if (handle == nullptr) *why_not = error;
  return handle;
}

template <typename F>
bool Symbol(void* library, const char* name, F* out, std::string* why_not) {
  void* p = dlsym(library, name);
  if (p == nullptr) {
    *why_not = std::string(VPSIM_OSMESA_LIBRARY) + " has no " + name;
    return false;
  }
  *out = reinterpret_cast<F>(p);
  return true;
}

template <typename F>
bool Proc(OSMESAproc (*get)(const char*), const char* name, F* out,
          std::string* why_not) {
  OSMESAproc p = get(name);
  if (p == nullptr) {
    *why_not = std::string("OSMesaGetProcAddress(\"") + name + "\") is null";
    return false;
  }
  *out = reinterpret_cast<F>(p);
  return true;
}

}  // namespace

std::unique_ptr<OsmesaRasteriser> OsmesaRasteriser::Create(int width, int height,
                                                           std::string* why_not) {
  VPSIM_CHECK(width >= 1 && width <= 16384 && height >= 1 && height <= 16384);
  void* library = OsmesaLibrary(why_not);
  if (library == nullptr) return nullptr;
  auto gl = std::make_unique<Gl>();
  if (!Symbol(library, "OSMesaCreateContextExt", &gl->CreateContextExt, why_not) ||
      !Symbol(library, "OSMesaMakeCurrent", &gl->MakeCurrent, why_not) ||
      !Symbol(library, "OSMesaDestroyContext", &gl->DestroyContext, why_not) ||
      !Symbol(library, "OSMesaGetProcAddress", &gl->GetProcAddress, why_not)) {
    return nullptr;
  }
  auto get = gl->GetProcAddress;
  if (!Proc(get, "glClearColor", &gl->ClearColor, why_not) ||
      !Proc(get, "glClearDepth", &gl->ClearDepth, why_not) ||
      !Proc(get, "glClear", &gl->Clear, why_not) ||
      !Proc(get, "glEnable", &gl->Enable, why_not) ||
      !Proc(get, "glDisable", &gl->Disable, why_not) ||
      !Proc(get, "glDepthFunc", &gl->DepthFunc, why_not) ||
      !Proc(get, "glShadeModel", &gl->ShadeModel, why_not) ||
      !Proc(get, "glViewport", &gl->Viewport, why_not) ||
      !Proc(get, "glMatrixMode", &gl->MatrixMode, why_not) ||
      !Proc(get, "glLoadIdentity", &gl->LoadIdentity, why_not) ||
      !Proc(get, "glOrtho", &gl->Ortho, why_not) ||
      !Proc(get, "glEnableClientState", &gl->EnableClientState, why_not) ||
      !Proc(get, "glVertexPointer", &gl->VertexPointer, why_not) ||
      !Proc(get, "glColorPointer", &gl->ColorPointer, why_not) ||
      !Proc(get, "glDrawElements", &gl->DrawElements, why_not) ||
      !Proc(get, "glFinish", &gl->Finish, why_not) ||
      !Proc(get, "glGetError", &gl->GetError, why_not)) {
    return nullptr;
  }
  OSMesaContext context = gl->CreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (context == nullptr) {
    *why_not = "OSMesaCreateContextExt(OSMESA_RGBA, depth 24) failed";
    return nullptr;
  }
  return std::unique_ptr<OsmesaRasteriser>(
      new OsmesaRasteriser(width, height, std::move(gl), context));
}

OsmesaRasteriser::OsmesaRasteriser(int width, int height, std::unique_ptr<Gl> gl,
                                   void* context)
    : width_(width),
      height_(height),
      gl_(std::move(gl)),
      context_(context),
      buffer_(size_t(width) * size_t(height) * 4) {}

OsmesaRasteriser::~OsmesaRasteriser() {
  gl_->DestroyContext(static_cast<OSMesaContext>(context_));
}

void OsmesaRasteriser::Draw(const std::vector<RasterVertex>& vertices,
                            const std::vector<uint32_t>& indices,
                            std::vector<uint8_t>* rgba8) {
  VPSIM_CHECK(indices.size() % 3 == 0);
  for (uint32_t i : indices) VPSIM_CHECK(i < vertices.size());
  const Gl& gl = *gl_;
  VPSIM_CHECK_MSG(gl.MakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(),
                                 GL_UNSIGNED_BYTE, width_, height_) == GL_TRUE,
                  "OSMesaMakeCurrent failed");
  gl.Viewport(0, 0, width_, height_);
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadIdentity();
  // z_eye = -near = 0 -> NDC -1, z_eye = -far = +1 -> NDC +1: a vertex's z
  // (window depth in [0, 1]) becomes depth (z_ndc + 1) / 2 = z unchanged.
  gl.Ortho(0, width_, 0, height_, 0, -1);
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  gl.Disable(GL_LIGHTING);
  gl.Disable(GL_DITHER);
  gl.Disable(GL_BLEND);
  gl.Disable(GL_CULL_FACE);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.ShadeModel(GL_SMOOTH);
  gl.ClearColor(0, 0, 0, 1);
  gl.ClearDepth(1);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!indices.empty()) {
    gl.EnableClientState(GL_VERTEX_ARRAY);
    gl.EnableClientState(GL_COLOR_ARRAY);
    gl.VertexPointer(3, GL_DOUBLE, sizeof(RasterVertex), &vertices[0].x);
    gl.ColorPointer(3, GL_DOUBLE, sizeof(RasterVertex), &vertices[0].rgb[0]);
    gl.DrawElements(GL_TRIANGLES, GLsizei(indices.size()), GL_UNSIGNED_INT, indices.data());
  }
  gl.Finish();
  const GLenum e = gl.GetError();
  VPSIM_CHECK_MSG(e == GL_NO_ERROR, "Mesa raised a GL error drawing window-space triangles");
  // Release the context: Mesa's GLX driver (VTK's windows) and OSMesa share
  // libglapi's current dispatch, so leave no OSMesa context current behind.
  gl.MakeCurrent(nullptr, nullptr, 0, 0, 0);
  *rgba8 = buffer_;
}

#else  // !VPSIM_HAVE_OSMESA_HEADERS

struct OsmesaRasteriser::Gl {};

std::unique_ptr<OsmesaRasteriser> OsmesaRasteriser::Create(int, int, std::string* why_not) {
  *why_not = "vpsim was built without the OSMesa headers (GL/osmesa.h from libosmesa6-dev)";
  return nullptr;
}

OsmesaRasteriser::OsmesaRasteriser(int width, int height, std::unique_ptr<Gl> gl,
                                   void* context)
    : width_(width), height_(height), gl_(std::move(gl)), context_(context) {}

OsmesaRasteriser::~OsmesaRasteriser() = default;

void OsmesaRasteriser::Draw(const std::vector<RasterVertex>&, const std::vector<uint32_t>&,
                            std::vector<uint8_t>*) {
  VPSIM_CHECK_MSG(false, "no OSMesa: Create() never returns a rasteriser");
}

#endif

}  // namespace vpsim::analysis
