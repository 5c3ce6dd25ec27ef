/* orbit_client: a C11 program that uses nothing but vpsim/vp.h. It builds a
 * UV sphere, keeps its vertices in a buffer object and its indices in client
 * memory, adds a ground quad from client-memory vertices, orbits the camera
 * around them for some frames and prints each frame's bus bytes and cycles.
 *
 *   orbit_client [--frames N] [--chip FILE.cfg] [--trace TRACE]
 *
 * With --trace it records its calls (vpStartTrace) for `vpsim replay TRACE`,
 * which prints the same statistics. Exit status 0 on success, 1 on an API
 * error, 2 on bad arguments. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vpsim/vp.h"

enum { kRings = 24, kSegments = 48 };

static int CheckError(const char* after) {
  const VPenum e = vpGetError();
  if (e == VP_NO_ERROR) return 0;
  fprintf(stderr, "orbit_client: error 0x%04X after %s: %s\n", e, after,
          vpGetErrorMessage());
  return 1;
}

int main(int argc, char** argv) {
  int frames = 8;
  const char* chip = NULL;
  const char* trace = NULL;
  for (int i = 1; i < argc; ++i) {
    if (i + 1 < argc && strcmp(argv[i], "--frames") == 0) {
      frames = atoi(argv[++i]);
    } else if (i + 1 < argc && strcmp(argv[i], "--chip") == 0) {
      chip = argv[++i];
    } else if (i + 1 < argc && strcmp(argv[i], "--trace") == 0) {
      trace = argv[++i];
    } else {
      fprintf(stderr,
              "usage: orbit_client [--frames N] [--chip FILE.cfg] [--trace "
              "TRACE]\n");
      return 2;
    }
  }
  if (frames < 1) {
    fprintf(stderr, "orbit_client: --frames must be at least 1\n");
    return 2;
  }

  char error[512] = "";
  VPcontext* context =
      chip != NULL ? vpCreateContextFromConfig(chip, error, sizeof error)
                   : vpCreateContext();
  if (context == NULL) {
    fprintf(stderr, "orbit_client: %s\n",
            error[0] != '\0' ? error : "no context");
    return 1;
  }
  vpMakeCurrent(context);
  /* Right after creation: replay starts from a fresh context. */
  if (trace != NULL) {
    vpStartTrace(trace);
    if (CheckError("vpStartTrace")) return 1;
  }

  /* The sphere: (kRings + 1) x (kSegments + 1) vertices, radius 1. */
  static VPfloat positions[(kRings + 1) * (kSegments + 1) * 3];
  static unsigned short indices[kRings * kSegments * 6];
  const double pi = 3.14159265358979323846;
  int n = 0;
  for (int r = 0; r <= kRings; ++r) {
    const double theta = pi * r / kRings;
    for (int s = 0; s <= kSegments; ++s) {
      const double phi = 2 * pi * s / kSegments;
      positions[n++] = (VPfloat)(sin(theta) * cos(phi));
      positions[n++] = (VPfloat)cos(theta);
      positions[n++] = (VPfloat)(sin(theta) * sin(phi));
    }
  }
  n = 0;
  for (int r = 0; r < kRings; ++r) {
    for (int s = 0; s < kSegments; ++s) {
      const unsigned short a = (unsigned short)(r * (kSegments + 1) + s);
      const unsigned short b = (unsigned short)(a + kSegments + 1);
      const unsigned short quad[6] = {a,
                                      b,
                                      (unsigned short)(a + 1),
                                      (unsigned short)(a + 1),
                                      b,
                                      (unsigned short)(b + 1)};
      for (int k = 0; k < 6; ++k) indices[n++] = quad[k];
    }
  }
  static const VPfloat ground[] = {-3, -1.2f, -3, 3, -1.2f, -3, 3,  -1.2f, 3,
                                   -3, -1.2f, -3, 3, -1.2f, 3,  -3, -1.2f, 3};

  VPuint buffer;
  vpGenBuffers(1, &buffer);
  vpViewport(0, 0, 800, 600);
  vpMatrixMode(VP_PROJECTION);
  vpLoadIdentity();
  vpFrustum(-0.4 * 800 / 600, 0.4 * 800 / 600, -0.4, 0.4, 1, 50);
  vpMatrixMode(VP_MODELVIEW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpPrecisionf(VP_SCREEN_TOLERANCE, 0.5f);
  if (CheckError("setup")) return 1;

  printf("%5s %10s %10s %10s %10s\n", "frame", "bytes_f32", "bytes_fix",
         "cycles_f32", "cycles_fix");
  for (int frame = 0; frame < frames; ++frame) {
    vpLoadIdentity();
    vpTranslatef(0, 0, -5);
    vpRotatef(15, 1, 0, 0);
    vpRotatef(360.0f * (float)frame / (float)frames, 0, 1, 0);

    vpBindBuffer(VP_ARRAY_BUFFER, buffer);
    if (frame == 0) {
      vpBufferData(VP_ARRAY_BUFFER, (VPsizeiptr)sizeof positions, positions,
                   VP_STATIC_DRAW);
    }
    vpVertexPointer(3, VP_FLOAT, 0, NULL);
    vpDrawElements(VP_TRIANGLES, (VPsizei)(sizeof indices / sizeof indices[0]),
                   VP_UNSIGNED_SHORT, indices);

    vpBindBuffer(VP_ARRAY_BUFFER, 0);
    vpVertexPointer(3, VP_FLOAT, 0, ground);
    vpDrawArrays(VP_TRIANGLES, 0, 6);
    vpSwapBuffers();
    if (CheckError("the frame")) return 1;

    VPframestats stats;
    vpGetFrameStats(&stats);
    printf("%5d %10llu %10llu %10llu %10llu\n", frame,
           (unsigned long long)stats.float32_bus_bytes,
           (unsigned long long)stats.bus_bytes,
           (unsigned long long)stats.float32_frame_cycles,
           (unsigned long long)stats.frame_cycles);
  }
  if (trace != NULL) {
    vpStopTrace();
    if (CheckError("vpStopTrace")) return 1;
  }
  vpDestroyContext(context);
  return 0;
}
