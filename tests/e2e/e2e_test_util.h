// Helpers shared by the end-to-end tests that draw a mesh through the API.
#ifndef VPSIM_TESTS_E2E_E2E_TEST_UTIL_H_
#define VPSIM_TESTS_E2E_E2E_TEST_UTIL_H_

#include "vpsim/vp.h"
#include "workloads/mesh.h"

namespace vpsim::e2e_test {

// A new context, made current, that draws `mesh` with vpDrawElements from
// static buffers: its positions in the array buffer (the vertex array on),
// its 32-bit indices in the element buffer, whose name goes to
// *element_buffer when asked. Viewport, matrices and precision are the
// caller's.
inline VPcontext* CreateMeshContext(const Mesh& mesh,
                                    VPuint* element_buffer = nullptr) {
  VPcontext* context = vpCreateContext();
  vpMakeCurrent(context);
  VPuint buffers[2];
  vpGenBuffers(2, buffers);
  if (element_buffer != nullptr) *element_buffer = buffers[1];
  vpBindBuffer(VP_ARRAY_BUFFER, buffers[0]);
  vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(mesh.positions.size() * 4),
               mesh.positions.data(), VP_STATIC_DRAW);
  vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, buffers[1]);
  vpBufferData(VP_ELEMENT_ARRAY_BUFFER, VPsizeiptr(mesh.indices.size() * 4),
               mesh.indices.data(), VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  return context;
}

}  // namespace vpsim::e2e_test

#endif  // VPSIM_TESTS_E2E_E2E_TEST_UTIL_H_
