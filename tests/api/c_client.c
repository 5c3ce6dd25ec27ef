/* A C11 client of the driver API that uses nothing but vpsim/vp.h: sets up a
 * perspective view, draws an indexed quad and a triangle from client arrays,
 * ends the frame and reads the statistics and output vertices back. Prints one
 * line; exit status 0 on success, 1 on any failure (registered with ctest). */
#include <stdio.h>
#include <string.h>

#include "vpsim/vp.h"

static int failures = 0;

static void Check(int ok, const char* what) {
  if (!ok) {
    fprintf(stderr, "api_c_client: FAILED: %s\n", what);
    ++failures;
  }
}

static void CheckNoError(const char* after) {
  const VPenum e = vpGetError();
  if (e != VP_NO_ERROR) {
    fprintf(stderr, "api_c_client: error 0x%04X after %s\n", e, after);
    ++failures;
  }
}

int main(void) {
  /* A unit quad (two triangles) and one more triangle, at z = 0. */
  static const VPfloat positions[] = {
      -1.0f, -1.0f, 0.0f, 1.0f,  -1.0f, 0.0f, 1.0f, 1.0f, 0.0f,
      -1.0f, 1.0f,  0.0f, -0.5f, -0.5f, 0.5f, 0.5f, -0.5f, 0.5f,
      0.0f,  0.5f,  0.5f};
  static const VPuint indices[] = {0, 1, 2, 0, 2, 3, 4, 5, 6};
  const VPuint vertex_count = 7;
  VPframestats stats;
  VPoutputvertex out[7];
  VPint mode = 0;
  VPuint i;

  VPcontext* context = vpCreateContext();
  Check(context != NULL, "vpCreateContext");
  if (context == NULL) return 1;
  vpMakeCurrent(context);

  vpMatrixMode(VP_PROJECTION);
  vpLoadIdentity();
  vpFrustum(-1.0, 1.0, -0.75, 0.75, 1.0, 100.0);
  vpMatrixMode(VP_MODELVIEW);
  vpLoadIdentity();
  vpTranslatef(0.0f, 0.0f, -4.0f);
  vpRotatef(30.0f, 0.0f, 1.0f, 0.0f);
  vpViewport(0, 0, 640, 480);
  vpDepthRange(0.0, 1.0);
  CheckNoError("the view setup");

  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, positions);
  vpDrawElements(VP_TRIANGLES, (VPsizei)(sizeof indices / sizeof indices[0]),
                 VP_UNSIGNED_INT, indices);
  CheckNoError("vpDrawElements");
  vpSwapBuffers();
  CheckNoError("vpSwapBuffers");

  memset(&stats, 0, sizeof stats);
  vpGetFrameStats(&stats);
  Check(stats.frame == 1, "frame counter is 1");
  Check(stats.draws == 1, "one draw");
  Check(stats.vertices == vertex_count, "all vertices transformed");
  Check(stats.bus_bytes > 0, "bus bytes counted");
  Check(stats.bus_bytes < stats.float32_bus_bytes, "fewer bus bytes than float32");
  Check(stats.vertex_bits_min >= 2 && stats.vertex_bits_max <= 32, "vertex bits");

  Check(vpGetOutputVertexCount() == vertex_count, "output vertex count");
  vpReadOutputVertices(0, vertex_count, out);
  CheckNoError("vpReadOutputVertices");
  for (i = 0; i < vertex_count; ++i) {
    Check(out[i].vertex == i && out[i].draw == 0, "output vertex mapping");
    Check(out[i].clipped == 0, "every vertex is in view");
    Check(out[i].x > 0.0 && out[i].x < 640.0 && out[i].y > 0.0 && out[i].y < 480.0,
          "window coordinates on screen");
    Check(out[i].bits >= stats.vertex_bits_min && out[i].bits <= stats.vertex_bits_max,
          "bits per vertex");
  }
  /* The view is symmetric about y = 0 before the rotation about y. */
  Check(out[0].y < out[3].y, "vertex 3 above vertex 0");

  vpMatrixMode(0x1702); /* GL_TEXTURE: not a vpsim matrix mode */
  Check(strstr(vpGetErrorMessage(), "vpMatrixMode") != NULL, "error message names the call");
  Check(vpGetError() == VP_INVALID_ENUM, "bad vpMatrixMode is VP_INVALID_ENUM");
  Check(vpGetError() == VP_NO_ERROR, "the error is reported once");
  vpGetIntegerv(VP_MATRIX_MODE, &mode);
  Check(mode == VP_MODELVIEW, "the bad call changed nothing");

  vpDestroyContext(context);
  printf("api_c_client: %s (%llu vertices, %llu of %llu float32 bus bytes, bits %u..%u)\n",
         failures == 0 ? "ok" : "FAILED", (unsigned long long)stats.vertices,
         (unsigned long long)stats.bus_bytes, (unsigned long long)stats.float32_bus_bytes,
         stats.vertex_bits_min, stats.vertex_bits_max);
  return failures == 0 ? 0 : 1;
}
