// Procedural scenes: geometry generated from a few parameters and a seed,
// standing in for the paper's procedural datasets (§8 lists scanned models;
// these add the shapes a T&L unit meets in practice: a height field, many
// small instanced parts, many spheres). Sizes are chosen by parameter, from
// thousands to millions of triangles.
//
// Determinism: the output is a pure function of the parameters, bit for bit
// for a given build and C library: the random numbers come from a 64-bit
// integer hash of (seed, index) (SplitMix64), not from <random>'s
// distributions, whose algorithms the standard leaves to the library; the
// round shapes use std::sin and std::cos, which libm may round differently
// on another platform (by an ulp).
//
// Where the model stops: the shapes are plausible, not measured data. The
// terrain is fractal value noise, not a scanned DEM; the assembly's parts are
// boxes, cylinders, hexagonal bolts and gears placed on a rack; the molecule
// is a self-avoiding-ish random walk of spheres with van der Waals-like radii.
#ifndef VPSIM_WORKLOADS_PROCEDURAL_H_
#define VPSIM_WORKLOADS_PROCEDURAL_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "workloads/mesh.h"

namespace vpsim {

// The triangles one generator may produce (stored plus instanced), checked
// before anything is allocated: 2^26 (67 M) is 64x the 1 M scale
// target and keeps a terrain's buffers (the only generator whose storage
// grows with the count) under 1 GB.
inline constexpr uint64_t kMaxProceduralTriangles = uint64_t{1} << 26;

// A height field over a square: (cells + 1)^2 vertices on a regular grid,
// 2 cells^2 triangles. Heights are `octaves` of value noise, each octave
// twice the frequency and `roughness` times the amplitude of the last.
struct TerrainParams {
  int cells = 128;         // per side, 1..5792 (2 cells^2 <= 2^26)
  double size = 10.0;      // side length, world units, > 0
  double height = 1.0;     // peak-to-peak scale of the heights, >= 0
  int octaves = 5;         // 1..16
  double roughness = 0.5;  // amplitude ratio per octave, (0, 1]
  uint64_t seed = 1;
};

// A rack of parts: `part_types` distinct part meshes (cycling box, cylinder,
// hexagonal bolt, gear), `parts` instances on a grid of slots with random
// type, quarter-turn orientation and scale. `segments` sets the
// tessellation of the round parts (triangles per part grow linearly with it).
struct AssemblyParams {
  int parts = 500;       // instances, 1..1,000,000
  int part_types = 8;    // distinct meshes, 1..64
  int segments = 24;     // around a round part, 3..1024
  double spacing = 1.0;  // slot pitch, world units, > 0
  uint64_t seed = 1;
};

// Spheres along a random walk: `atoms` instances of a unit UV sphere with
// `segments` slices and segments / 2 stacks (2 segments (stacks - 1)
// triangles), scaled by one of four element radii.
struct MoleculeParams {
  int atoms = 1000;          // 1..1,000,000
  int segments = 16;         // 4..512, even
  double bond_length = 1.5;  // world units, > 0
  uint64_t seed = 1;
};

// A generated scene: meshes (each drawn once per instance naming it) and
// instances with a model matrix (column-major, model to world).
struct ProceduralInstance {
  uint32_t mesh = 0;  // index into meshes
  std::array<double, 16> model{};
};
struct ProceduralScene {
  std::vector<Mesh> meshes;
  std::vector<ProceduralInstance> instances;
  uint64_t drawn_triangles() const;
};

// Triangle counts (stored in meshes times instances), from the parameters
// alone, without generating; the parameters must be valid.
uint64_t TerrainTriangles(const TerrainParams& p);
uint64_t AssemblyTriangles(const AssemblyParams& p);
uint64_t MoleculeTriangles(const MoleculeParams& p);

// Validate: every range above, and the triangle count within
// kMaxProceduralTriangles. The message names the parameter ("cells 9000:
// 2 cells^2 = ... triangles, above the limit ...").
Status Validate(const TerrainParams& p);
Status Validate(const AssemblyParams& p);
Status Validate(const MoleculeParams& p);

// The generators CHECK that the parameters are valid (call Validate first).
// Meshes carry unit normals (analytic for spheres and round parts, area
// weighted for the terrain) and name their source "procedural:KIND".
ProceduralScene GenerateTerrain(const TerrainParams& p);
ProceduralScene GenerateAssembly(const AssemblyParams& p);
ProceduralScene GenerateMolecule(const MoleculeParams& p);

}  // namespace vpsim

#endif  // VPSIM_WORKLOADS_PROCEDURAL_H_
