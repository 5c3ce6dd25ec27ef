/* vpsim driver API: an OpenGL-1.x-like interface to the simulated
 * variable-precision T&L chip. C (C99 or later) and C++.
 *
 * Names follow GL with a vp/VP_ prefix and GL's enum values where GL has the
 * enum. Errors follow GL: a call that fails records an error code, changes no
 * state, and the first error sticks until vpGetError reads it. vpsim adds
 * vpGetErrorMessage, which says which call and which argument failed.
 *
 * Where vpsim deviates from GL 1.x, on purpose, so that nothing is silently
 * clamped or dropped:
 *  - vpViewport with a size above VP_MAX_VIEWPORT_DIM, and vpDepthRange with a
 *    value outside [0, 1], are VP_INVALID_VALUE (GL clamps).
 *  - A draw with VP_VERTEX_ARRAY disabled is VP_INVALID_OPERATION (GL draws
 *    nothing).
 *  - vpVertexPointer takes size 3 and type VP_FLOAT only; a stride must be a
 *    multiple of 4 bytes.
 *  - Only VP_TRIANGLES are drawn. Every vertex of a draw is transformed; a
 *    trailing incomplete triangle is, as in GL, not assembled.
 *  - Lighting (GL 2.1 §2.14): front faces only; VP_LIGHT_MODEL_TWO_SIDE set
 *    to a nonzero value is VP_INVALID_VALUE (not modelled, rather than
 *    ignored). Non-finite light, material or colour values are
 *    VP_INVALID_VALUE. Colours (vpColor*, colour arrays) must lie in [0, 1]:
 *    outside is VP_INVALID_VALUE (for arrays, at the draw) where GL would
 *    clamp. vpNormalPointer and vpColorPointer take VP_FLOAT only.
 *  - vpShadeModel(VP_FLAT) is recorded state: the output vertices carry
 *    their own (smooth) colours; a flat-shaded triangle takes the colour of
 *    its last vertex (GL's provoking vertex) at triangle setup, which this
 *    model does not include.
 *
 * Threads: one current context per thread (vpMakeCurrent). Calls with no
 * current context record VP_INVALID_OPERATION in a per-thread slot that
 * vpGetError reads when no context is current.
 */
#ifndef VPSIM_VP_H_
#define VPSIM_VP_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef unsigned int VPenum;
typedef unsigned char VPboolean;
typedef int VPint;
typedef unsigned int VPuint;
typedef int VPsizei;
typedef float VPfloat;
typedef double VPdouble;
typedef ptrdiff_t VPsizeiptr;
typedef ptrdiff_t VPintptr;
typedef uint64_t VPuint64;
typedef struct VPcontext VPcontext;

#define VP_FALSE 0
#define VP_TRUE 1

/* Errors (GL values). */
#define VP_NO_ERROR 0
#define VP_INVALID_ENUM 0x0500
#define VP_INVALID_VALUE 0x0501
#define VP_INVALID_OPERATION 0x0502
#define VP_STACK_OVERFLOW 0x0503
#define VP_STACK_UNDERFLOW 0x0504
#define VP_OUT_OF_MEMORY 0x0505

/* Primitives and types. */
#define VP_TRIANGLES 0x0004
#define VP_UNSIGNED_BYTE 0x1401
#define VP_UNSIGNED_SHORT 0x1403
#define VP_UNSIGNED_INT 0x1405
#define VP_FLOAT 0x1406

/* Matrices. */
#define VP_MATRIX_MODE 0x0BA0
#define VP_MODELVIEW 0x1700
#define VP_PROJECTION 0x1701
#define VP_MODELVIEW_STACK_DEPTH 0x0BA3
#define VP_PROJECTION_STACK_DEPTH 0x0BA4
#define VP_MODELVIEW_MATRIX 0x0BA6
#define VP_PROJECTION_MATRIX 0x0BA7
#define VP_MAX_MODELVIEW_STACK_DEPTH 0x0D36
#define VP_MAX_PROJECTION_STACK_DEPTH 0x0D38
#define VP_VIEWPORT 0x0BA2
#define VP_DEPTH_RANGE 0x0B70
#define VP_MAX_VIEWPORT_DIMS 0x0D3A

/* Vertex arrays and buffer objects. */
#define VP_VERTEX_ARRAY 0x8074
#define VP_ARRAY_BUFFER 0x8892
#define VP_ELEMENT_ARRAY_BUFFER 0x8893
#define VP_ARRAY_BUFFER_BINDING 0x8894
#define VP_ELEMENT_ARRAY_BUFFER_BINDING 0x8895
#define VP_STREAM_DRAW 0x88E0
#define VP_STATIC_DRAW 0x88E4
#define VP_DYNAMIC_DRAW 0x88E8

/* Capabilities (vpEnable, vpDisable, vpIsEnabled) and lighting (GL values). */
#define VP_LIGHTING 0x0B50
#define VP_LIGHT0 0x4000 /* VP_LIGHT0 + i, i < VP_MAX_LIGHTS_COUNT */
#define VP_LIGHT1 0x4001
#define VP_LIGHT2 0x4002
#define VP_LIGHT3 0x4003
#define VP_LIGHT4 0x4004
#define VP_LIGHT5 0x4005
#define VP_LIGHT6 0x4006
#define VP_LIGHT7 0x4007
#define VP_NORMALIZE 0x0BA1
#define VP_RESCALE_NORMAL 0x803A
#define VP_COLOR_MATERIAL 0x0B57
#define VP_MAX_LIGHTS 0x0D31
#define VP_MAX_LIGHTS_COUNT 8
/* vpLight pnames */
#define VP_AMBIENT 0x1200
#define VP_DIFFUSE 0x1201
#define VP_SPECULAR 0x1202
#define VP_POSITION 0x1203
#define VP_SPOT_DIRECTION 0x1204
#define VP_SPOT_EXPONENT 0x1205
#define VP_SPOT_CUTOFF 0x1206
#define VP_CONSTANT_ATTENUATION 0x1207
#define VP_LINEAR_ATTENUATION 0x1208
#define VP_QUADRATIC_ATTENUATION 0x1209
/* vpMaterial pnames and faces */
#define VP_EMISSION 0x1600
#define VP_SHININESS 0x1601
#define VP_AMBIENT_AND_DIFFUSE 0x1602
#define VP_FRONT 0x0404
#define VP_BACK 0x0405
#define VP_FRONT_AND_BACK 0x0408
/* vpLightModel pnames */
#define VP_LIGHT_MODEL_LOCAL_VIEWER 0x0B51
#define VP_LIGHT_MODEL_TWO_SIDE 0x0B52
#define VP_LIGHT_MODEL_AMBIENT 0x0B53
/* vpShadeModel */
#define VP_SHADE_MODEL 0x0B54
#define VP_FLAT 0x1D00
#define VP_SMOOTH 0x1D01
/* Client arrays */
#define VP_NORMAL_ARRAY 0x8075
#define VP_COLOR_ARRAY 0x8076

/* Precision (vpsim). */
#define VP_PRECISION_MODE 0x10001     /* vpHint target, vpGetIntegerv */
#define VP_FLOAT32 0x10002            /* IEEE single precision baseline */
#define VP_UNIFORM_FIXED 0x10003      /* one bit width per draw, §3.5 */
#define VP_VIEW_DEPENDENT 0x10004     /* per octree node bits, §4 */
#define VP_SCREEN_TOLERANCE 0x10005   /* pixels, > 0; default 1 */
#define VP_VERTEX_BITS 0x10006        /* 2..32 set by the client; 0 = planned */
/* Coherence (§5, vpsim enums 0x10300-0x103FF). vpPrecisioni(pname, 0 or 1),
 * vpGetIntegerv. VP_SPATIAL_COHERENCE: view-dependent draws of static
 * buffers send each octree node's vertices as deltas from its centre
 * (§5.1); the output vertices are bit for bit the same, the bus carries
 * fewer bits. Default 0. */
#define VP_SPATIAL_COHERENCE 0x10300
/* VP_TEMPORAL_COHERENCE: view-dependent draws of static buffers keep each
 * octree leaf's vertices on the chip and, from frame to frame, send only the
 * new matrix: the chip applies dM to the kept sums (§5.2), bit for bit a
 * fresh transform. With VP_SPATIAL_COHERENCE too, the spatio-temporal form
 * (§5.2): each leaf is kept as centre + deltas and the chip applies dM to
 * both, so its multiplies have two narrow operands; a draw that cannot be
 * kept (culled, or lit) goes as spatial blocks. Default 0. */
#define VP_TEMPORAL_COHERENCE 0x10301

/* Simulation fidelity (vpsim). Per context; applies to the frame ended by
 * the next vpSwapBuffers or vpFinish, and after. Neither changes a bus byte
 * or (with full output) an output vertex. */
#define VP_FIDELITY_HINT 0x10200        /* vpHint target, vpGetIntegerv */
#define VP_APPROXIMATE_FIDELITY 0x10201 /* per-batch analytic timing, default */
#define VP_CYCLE_FIDELITY 0x10202       /* cycle-stepped timing reference */
#define VP_OUTPUT_HINT 0x10203          /* vpHint target, vpGetIntegerv */
#define VP_FULL_OUTPUT 0x10204          /* window coordinates kept, default */
/* Cycles and bytes only: the chip clip-tests exactly but skips divide,
 * viewport and output storage; every statistic is the same as with
 * VP_FULL_OUTPUT; vpReadOutputVertices is then VP_INVALID_OPERATION. */
#define VP_TIMING_ONLY 0x10205

/* Face culling (GL values). VP_CULL_FACE is the capability of vpEnable; only
 * with it enabled may the driver skip back-facing octree nodes. */
#define VP_FRONT 0x0404
#define VP_BACK 0x0405
#define VP_FRONT_AND_BACK 0x0408
#define VP_CW 0x0900
#define VP_CCW 0x0901
#define VP_CULL_FACE 0x0B44
#define VP_CULL_FACE_MODE 0x0B45
#define VP_FRONT_FACE 0x0B46

/* Node culling (vpsim; enums 0x10400-0x104FF). vpPrecisioni(VP_NODE_CULLING,
 * mask) lets the driver skip the octree nodes of a view-dependent draw of a
 * static buffer whose triangles GL would not draw: beyond a clip plane
 * (VP_NODE_CULL_FRUSTUM) or, with VP_CULL_FACE enabled, culled faces per
 * vpCullFace / vpFrontFace (VP_NODE_CULL_BACK_FACE). A vertex is skipped only
 * if every triangle that uses it is; every vertex that is output is the same
 * bit for bit as without culling. A culled draw sends its kept triangles'
 * indices with the frame; when that costs more bus bytes than sending the
 * draw whole (resident indices), the draw is sent whole unless
 * VP_NODE_CULL_EVEN_IF_COSTLIER is set too. Default 0 (off). Another value
 * is VP_INVALID_VALUE. */
#define VP_NODE_CULLING 0x10400
#define VP_NODE_CULL_FRUSTUM 0x1
#define VP_NODE_CULL_BACK_FACE 0x2
/* vpsim lighting enums: 0x10100-0x101FF. */
#define VP_COLOR_BITS 0x10100         /* vpPrecisioni: output colour bits 1..16, default 8 */
#define VP_NODE_CULL_EVEN_IF_COSTLIER 0x4

#define VP_MAX_VIEWPORT_DIM 16384
#define VP_MAX_MODELVIEW_DEPTH 32
#define VP_MAX_PROJECTION_DEPTH 4

/* Contexts. vpCreateContext uses the built-in chip (GeForce2-class).
 * vpCreateContextFromConfig reads a chip configuration file; on failure it
 * returns NULL and writes the reason (file, line, key) into error. */
VPcontext* vpCreateContext(void);
VPcontext* vpCreateContextFromConfig(const char* config_path, char* error,
                                     size_t error_size);
void vpMakeCurrent(VPcontext* context);
void vpDestroyContext(VPcontext* context);

/* Tracing (vpsim). vpStartTrace records every later call of the current
 * context, including calls that fail, with the memory the calls read
 * (buffer data, matrices, the client-memory vertices and indices a draw
 * reads), to a binary trace file (workloads/trace_format.h) that
 * `vpsim replay` plays back on any chip configuration. Replay starts from a
 * fresh context, so start the trace right after creating the context.
 * vpStopTrace, or vpDestroyContext, ends the trace and closes the file.
 * Errors: VP_INVALID_VALUE for a null path; VP_INVALID_OPERATION if the
 * context already records, if the file cannot be created, for vpStopTrace
 * without a trace, and for vpStopTrace when writing the trace failed (the
 * message names the path and the reason). vpStartTrace and vpStopTrace are
 * not themselves recorded. */
void vpStartTrace(const char* path);
void vpStopTrace(void);

VPenum vpGetError(void);
/* Message of the error vpGetError would return next ("" if none). Valid until
 * the next vp call. */
const char* vpGetErrorMessage(void);

/* Matrices (GL semantics, column-major). */
void vpMatrixMode(VPenum mode);
void vpLoadIdentity(void);
void vpLoadMatrixf(const VPfloat* m);
void vpLoadMatrixd(const VPdouble* m);
void vpMultMatrixf(const VPfloat* m);
void vpMultMatrixd(const VPdouble* m);
void vpPushMatrix(void);
void vpPopMatrix(void);
void vpTranslatef(VPfloat x, VPfloat y, VPfloat z);
void vpTranslated(VPdouble x, VPdouble y, VPdouble z);
void vpRotatef(VPfloat angle, VPfloat x, VPfloat y, VPfloat z);
void vpRotated(VPdouble angle, VPdouble x, VPdouble y, VPdouble z);
void vpScalef(VPfloat x, VPfloat y, VPfloat z);
void vpScaled(VPdouble x, VPdouble y, VPdouble z);
void vpFrustum(VPdouble left, VPdouble right, VPdouble bottom, VPdouble top,
               VPdouble near_val, VPdouble far_val);
void vpOrtho(VPdouble left, VPdouble right, VPdouble bottom, VPdouble top,
             VPdouble near_val, VPdouble far_val);
void vpViewport(VPint x, VPint y, VPsizei width, VPsizei height);
void vpDepthRange(VPdouble near_val, VPdouble far_val);

/* Vertex arrays and buffer objects. With a buffer bound to VP_ARRAY_BUFFER,
 * vpVertexPointer's pointer is a byte offset into it; with one bound to
 * VP_ELEMENT_ARRAY_BUFFER, vpDrawElements' indices pointer is one. */
void vpEnableClientState(VPenum array);
void vpDisableClientState(VPenum array);
void vpVertexPointer(VPint size, VPenum type, VPsizei stride,
                     const void* pointer);
void vpGenBuffers(VPsizei n, VPuint* buffers);
void vpDeleteBuffers(VPsizei n, const VPuint* buffers);
void vpBindBuffer(VPenum target, VPuint buffer);
void vpBufferData(VPenum target, VPsizeiptr size, const void* data,
                  VPenum usage);
void vpBufferSubData(VPenum target, VPintptr offset, VPsizeiptr size,
                     const void* data);
VPboolean vpIsBuffer(VPuint buffer);

void vpDrawArrays(VPenum mode, VPint first, VPsizei count);
void vpDrawElements(VPenum mode, VPsizei count, VPenum type,
                    const void* indices);

/* Capabilities. VP_INVALID_ENUM for an unknown cap. */
void vpEnable(VPenum cap);
void vpDisable(VPenum cap);
VPboolean vpIsEnabled(VPenum cap);

/* Lighting (GL 2.1 §2.14, fixed function; paper §6). vpLight's position and
 * spot direction are transformed by the modelview current at the call, as in
 * GL. Invalid values give GL's errors: spot exponent outside [0, 128], cutoff
 * outside [0, 90] and not 180, negative attenuation, shininess outside
 * [0, 128] are VP_INVALID_VALUE; unknown lights, pnames, faces and modes
 * VP_INVALID_ENUM. vpLighti/iv and vpLightModeli/iv map integer colours as
 * GL does ((2c + 1) / (2^32 - 1)). */
void vpLightf(VPenum light, VPenum pname, VPfloat param);
void vpLightfv(VPenum light, VPenum pname, const VPfloat* params);
void vpLighti(VPenum light, VPenum pname, VPint param);
void vpLightiv(VPenum light, VPenum pname, const VPint* params);
void vpLightModelf(VPenum pname, VPfloat param);
void vpLightModelfv(VPenum pname, const VPfloat* params);
void vpLightModeli(VPenum pname, VPint param);
void vpLightModeliv(VPenum pname, const VPint* params);
void vpMaterialf(VPenum face, VPenum pname, VPfloat param);
void vpMaterialfv(VPenum face, VPenum pname, const VPfloat* params);
void vpColorMaterial(VPenum face, VPenum mode);
void vpShadeModel(VPenum mode);
/* Current normal and colour (used where the arrays are disabled). */
void vpNormal3f(VPfloat nx, VPfloat ny, VPfloat nz);
void vpColor3f(VPfloat r, VPfloat g, VPfloat b);
void vpColor4f(VPfloat r, VPfloat g, VPfloat b, VPfloat a);
/* Normal and colour arrays: VP_FLOAT; colour size 3 or 4; strides 0 or a
 * multiple of 4 at least the element size. Pointers are buffer offsets with
 * a buffer bound to VP_ARRAY_BUFFER, as for vpVertexPointer. */
void vpNormalPointer(VPenum type, VPsizei stride, const void* pointer);
void vpColorPointer(VPint size, VPenum type, VPsizei stride, const void* pointer);

/* Precision. */
void vpHint(VPenum target, VPenum mode);
void vpPrecisionf(VPenum pname, VPfloat value);
void vpPrecisioni(VPenum pname, VPint value);

/* Face culling (GL semantics): which faces are culled (default VP_BACK)
 * and which winding is front (default VP_CCW, in window coordinates). A bad
 * mode is VP_INVALID_ENUM. */
void vpCullFace(VPenum mode);
void vpFrontFace(VPenum mode);

/* State queries. */
void vpGetIntegerv(VPenum pname, VPint* params);
void vpGetDoublev(VPenum pname, VPdouble* params);

/* Frame boundary: the frame's stream goes to the chip, which executes it;
 * its statistics and output vertices become readable. */
void vpFinish(void);
void vpSwapBuffers(void);

/* Statistics of the last completed frame. */
typedef struct VPframestats {
  VPuint64 frame;             /* number of frames completed */
  VPuint64 draws;
  VPuint64 vertices;          /* transformed */
  VPuint64 clipped_vertices;  /* outside the view volume */
  VPuint64 bus_bytes;         /* all categories below, and the width words of
                                 spatial blocks (vpGetStat
                                 bus.precision_header_bytes) */
  VPuint64 bus_header_bytes, bus_command_bytes, bus_position_bytes,
      bus_index_bytes, bus_padding_bytes;
  VPuint64 bus_normal_bytes, bus_colour_bytes, bus_light_state_bytes;
  VPuint64 lit_vertices;
  VPuint64 lighting_issues, float32_lighting_issues; /* lighting unit SIMD issues, the
                                                        fixed point's fallbacks included */
  VPuint64 float32_bus_bytes;     /* the same draws as float32 */
  double bus_bytes_ratio;         /* bus_bytes / float32_bus_bytes */
  double lane_occupancy;          /* transform: active / issued lanes */
  double bit_utilisation;         /* transform: operand / datapath bits */
  double bits_per_coordinate;     /* Table 2 */
  double equivalent_32bit_ops_per_coordinate; /* Table 3, per MAC */
  VPuint64 frame_cycles;          /* modelled T&L cycles */
  VPuint64 float32_frame_cycles;  /* the same draws as float32 */
  double speedup;                 /* float32_frame_cycles / frame_cycles */
  /* command, bus, fetch, transform, lighting, divide, output */
  VPuint64 stage_cycles[7];
  VPuint vertex_bits_min, vertex_bits_max; /* 32 for float32 */
  VPuint paper_bits_max, guard_bits_max;
} VPframestats;
void vpGetFrameStats(VPframestats* stats);

/* Every statistic of the last frame, by index: group ("bus"), name
 * ("position_bytes"), unit ("bytes"), description and value. */
typedef struct VPstatinfo {
  const char* group;
  const char* name;
  const char* unit;
  const char* description;
  double value;
} VPstatinfo;
VPuint vpGetStatCount(void);
void vpGetStat(VPuint index, VPstatinfo* info);

/* Output vertices of the last completed frame, in draw order. */
typedef struct VPoutputvertex {
  double x, y;      /* window coordinates, pixels */
  double z;         /* window depth, in the depth range */
  double w;         /* clip w */
  VPuint clipped;   /* 1: outside the view volume; x, y, z are 0 */
  VPuint bits;      /* bits per coordinate it was sent with; 0 = float32 */
  VPuint draw;      /* index of its draw in the frame */
  VPuint vertex;    /* index into that draw's vertex array */
  /* Colour, RGBA in [0, 1]: lit, or the vertex colour with lighting off.
   * Fixed-point streams give k / (2^VP_COLOR_BITS - 1); float32 the float. */
  double r, g, b, a;
} VPoutputvertex;
VPuint vpGetOutputVertexCount(void);
void vpReadOutputVertices(VPuint first, VPuint count, VPoutputvertex* out);

#ifdef __cplusplus
}
#endif

#endif /* VPSIM_VP_H_ */
