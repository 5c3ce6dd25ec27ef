#include "workloads/procedural.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "api/matrix_stack.h"
#include "core/check.h"

namespace vpsim {
namespace {

constexpr double kPi = std::numbers::pi;

// SplitMix64 (Steele, Lea, Flood 2014): a bijective 64-bit mix, so
// (seed, index) pairs give independent-looking values without state.
uint64_t Mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Uniform in [0, 1), 53 bits.
double Unit(uint64_t seed, uint64_t index) {
  return double(Mix(Mix(seed) ^ index) >> 11) * 0x1.0p-53;
}

// Quarter turns are exact: no sin/cos rounding in CAD-like placements.
std::array<double, 16> QuarterTurns(int axis, int turns) {
  static constexpr int kCos[4] = {1, 0, -1, 0};
  static constexpr int kSin[4] = {0, 1, 0, -1};
  const double c = kCos[turns & 3], s = kSin[turns & 3];
  std::array<double, 16> m = IdentityMatrix();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  m[i * 4 + i] = c;
  m[j * 4 + i] = -s;
  m[i * 4 + j] = s;
  m[j * 4 + j] = c;
  return m;
}

std::array<double, 16> TranslateScale(double x, double y, double z,
                                      double scale) {
  std::array<double, 16> m{};
  m[0] = m[5] = m[10] = scale;
  m[12] = x;
  m[13] = y;
  m[14] = z;
  m[15] = 1.0;
  return m;
}

void AddVertex(Mesh& mesh, double x, double y, double z, double nx, double ny,
               double nz) {
  mesh.positions.insert(mesh.positions.end(), {float(x), float(y), float(z)});
  const double length = std::sqrt(nx * nx + ny * ny + nz * nz);
  mesh.normals.insert(
      mesh.normals.end(),
      {float(nx / length), float(ny / length), float(nz / length)});
}

void AddTriangle(Mesh& mesh, size_t a, size_t b, size_t c) {
  mesh.indices.insert(mesh.indices.end(),
                      {uint32_t(a), uint32_t(b), uint32_t(c)});
}

// A prism over a star-shaped outline in the xz plane, counter-clockwise seen
// from +y (points (r cos a, -r sin a)), from y0 to y1, with fan caps from the
// centre. smooth: radial side normals (a round part); else one per face.
void AddPrism(Mesh& mesh, const std::vector<std::array<double, 2>>& outline,
              double y0, double y1, bool smooth) {
  const size_t n = outline.size();
  for (size_t k = 0; k < n; ++k) {
    const auto& p = outline[k];
    const auto& q = outline[(k + 1) % n];
    const double nx = -(q[1] - p[1]), nz = q[0] - p[0];  // edge x (0, 1, 0)
    const size_t base = mesh.vertex_count();
    if (smooth) {
      AddVertex(mesh, p[0], y0, p[1], p[0], 0, p[1]);
      AddVertex(mesh, q[0], y0, q[1], q[0], 0, q[1]);
      AddVertex(mesh, q[0], y1, q[1], q[0], 0, q[1]);
      AddVertex(mesh, p[0], y1, p[1], p[0], 0, p[1]);
    } else {
      AddVertex(mesh, p[0], y0, p[1], nx, 0, nz);
      AddVertex(mesh, q[0], y0, q[1], nx, 0, nz);
      AddVertex(mesh, q[0], y1, q[1], nx, 0, nz);
      AddVertex(mesh, p[0], y1, p[1], nx, 0, nz);
    }
    AddTriangle(mesh, base, base + 1, base + 2);
    AddTriangle(mesh, base, base + 2, base + 3);
  }
  for (const double y : {y1, y0}) {
    const double ny = y == y1 ? 1.0 : -1.0;
    const size_t centre = mesh.vertex_count();
    AddVertex(mesh, 0, y, 0, 0, ny, 0);
    for (const auto& p : outline) AddVertex(mesh, p[0], y, p[1], 0, ny, 0);
    for (size_t k = 0; k < n; ++k) {
      const size_t a = centre + 1 + k, b = centre + 1 + (k + 1) % n;
      if (y == y1) {
        AddTriangle(mesh, centre, a, b);
      } else {
        AddTriangle(mesh, centre, b, a);
      }
    }
  }
}

std::vector<std::array<double, 2>> Circle(int points, double radius,
                                          double phase = 0.0) {
  std::vector<std::array<double, 2>> outline;
  for (int k = 0; k < points; ++k) {
    const double a = phase + 2.0 * kPi * k / points;
    outline.push_back({radius * std::cos(a), -radius * std::sin(a)});
  }
  return outline;
}

// Triangles of one prism over an n-point outline: 2 per side, n per cap.
constexpr uint64_t PrismTriangles(uint64_t n) { return 4 * n; }

int GearPoints(int segments) { return 4 * std::max(3, segments / 2); }

// Part type t: shape t % 4, stretched along y by variant t / 4.
uint64_t PartTriangles(int type, int segments) {
  switch (type % 4) {
    case 0:
      return PrismTriangles(4);  // box
    case 1:
      return PrismTriangles(uint64_t(segments));  // cylinder
    case 2:
      return PrismTriangles(6) + PrismTriangles(uint64_t(segments));
    default:
      return PrismTriangles(uint64_t(GearPoints(segments)));  // gear
  }
}

Mesh MakePart(int type, int segments) {
  Mesh mesh;
  mesh.source = "procedural:assembly";
  const double stretch = 1.0 + 0.25 * (type / 4);
  switch (type % 4) {
    case 0:
      AddPrism(mesh, Circle(4, 0.45 * std::sqrt(2.0), kPi / 4), -0.4 * stretch,
               0.4 * stretch, false);
      break;
    case 1:
      AddPrism(mesh, Circle(segments, 0.35), -0.4 * stretch, 0.4 * stretch,
               true);
      break;
    case 2:  // a bolt: hexagonal head on a round shaft
      AddPrism(mesh, Circle(6, 0.3), 0.2 * stretch, 0.4 * stretch, false);
      AddPrism(mesh, Circle(segments, 0.14), -0.4 * stretch, 0.2 * stretch,
               true);
      break;
    default: {
      const int n = GearPoints(segments);
      std::vector<std::array<double, 2>> outline;
      for (int k = 0; k < n; ++k) {
        const double a = 2.0 * kPi * k / n;
        const double r = (k % 4) < 2 ? 0.45 : 0.36;  // tooth, then gap
        outline.push_back({r * std::cos(a), -r * std::sin(a)});
      }
      AddPrism(mesh, outline, -0.12 * stretch, 0.12 * stretch, false);
      break;
    }
  }
  return mesh;
}

int Stacks(int segments) { return segments / 2; }

Status RangeError(const char* name, double value, const char* range) {
  char text[160];
  std::snprintf(text, sizeof text, "%s %.17g: expected %s", name, value, range);
  return Status::Error(text);
}

Status CheckTriangles(const char* formula, uint64_t triangles) {
  if (triangles > kMaxProceduralTriangles) {
    return Status::Error(std::string(formula) + " = " +
                         std::to_string(triangles) +
                         " triangles, above the limit of " +
                         std::to_string(kMaxProceduralTriangles));
  }
  return Status::Ok();
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

uint64_t ProceduralScene::drawn_triangles() const {
  uint64_t n = 0;
  for (const ProceduralInstance& i : instances) {
    n += meshes[i.mesh].triangle_count();
  }
  return n;
}

uint64_t TerrainTriangles(const TerrainParams& p) {
  return 2 * uint64_t(p.cells) * uint64_t(p.cells);
}

uint64_t AssemblyTriangles(const AssemblyParams& p) {
  // Instance i has type Mix-chosen; bound by the largest type so the check
  // needs no generation. Exact count: ProceduralScene::drawn_triangles.
  uint64_t most = 0;
  for (int t = 0; t < p.part_types; ++t) {
    most = std::max(most, PartTriangles(t, p.segments));
  }
  return most * uint64_t(p.parts);
}

uint64_t MoleculeTriangles(const MoleculeParams& p) {
  return 2 * uint64_t(p.segments) * uint64_t(Stacks(p.segments) - 1) *
         uint64_t(p.atoms);
}

Status Validate(const TerrainParams& p) {
  if (p.cells < 1 || p.cells > 5792) {
    return RangeError("cells", p.cells, "an integer in [1, 5792]");
  }
  if (!Positive(p.size)) return RangeError("size", p.size, "a number > 0");
  if (!std::isfinite(p.height) || p.height < 0) {
    return RangeError("height", p.height, "a number >= 0");
  }
  if (p.octaves < 1 || p.octaves > 16) {
    return RangeError("octaves", p.octaves, "an integer in [1, 16]");
  }
  if (!(p.roughness > 0 && p.roughness <= 1)) {
    return RangeError("roughness", p.roughness, "a number in (0, 1]");
  }
  return CheckTriangles("2 cells^2", TerrainTriangles(p));
}

Status Validate(const AssemblyParams& p) {
  if (p.parts < 1 || p.parts > 1000000) {
    return RangeError("parts", p.parts, "an integer in [1, 1000000]");
  }
  if (p.part_types < 1 || p.part_types > 64) {
    return RangeError("part_types", p.part_types, "an integer in [1, 64]");
  }
  if (p.segments < 3 || p.segments > 1024) {
    return RangeError("segments", p.segments, "an integer in [3, 1024]");
  }
  if (!Positive(p.spacing)) {
    return RangeError("spacing", p.spacing, "a number > 0");
  }
  return CheckTriangles("parts x triangles of the largest part",
                        AssemblyTriangles(p));
}

Status Validate(const MoleculeParams& p) {
  if (p.atoms < 1 || p.atoms > 1000000) {
    return RangeError("atoms", p.atoms, "an integer in [1, 1000000]");
  }
  if (p.segments < 4 || p.segments > 512 || p.segments % 2 != 0) {
    return RangeError("segments", p.segments, "an even integer in [4, 512]");
  }
  if (!Positive(p.bond_length)) {
    return RangeError("bond_length", p.bond_length, "a number > 0");
  }
  return CheckTriangles("atoms x 2 segments (segments / 2 - 1)",
                        MoleculeTriangles(p));
}

ProceduralScene GenerateTerrain(const TerrainParams& p) {
  VPSIM_CHECK_MSG(Validate(p).ok(), Validate(p).message().c_str());
  const int n = p.cells + 1;
  // Value noise: lattice values in [-1, 1] at integer points, smoothstep
  // interpolated; octave o has 2^(o+2) lattice cells across the square.
  auto lattice = [&](int octave, int64_t x, int64_t z) {
    const uint64_t key = (uint64_t(uint32_t(x)) << 32) | uint32_t(z);
    return 2.0 * Unit(p.seed + uint64_t(octave) * 0x632BE59BD9B4E019ull, key) -
           1.0;
  };
  double amplitude_sum = 0.0;
  for (int o = 0; o < p.octaves; ++o) amplitude_sum += std::pow(p.roughness, o);
  ProceduralScene scene;
  Mesh& mesh = scene.meshes.emplace_back();
  mesh.source = "procedural:terrain";
  mesh.positions.resize(size_t(n) * n * 3);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double u = double(i) / p.cells, v = double(j) / p.cells;
      double h = 0.0, amplitude = 1.0;
      for (int o = 0; o < p.octaves; ++o) {
        const double frequency = double(int64_t{4} << o);
        const double x = u * frequency, z = v * frequency;
        const double fx = std::floor(x), fz = std::floor(z);
        const int64_t x0 = int64_t(fx), z0 = int64_t(fz);
        double tx = x - fx, tz = z - fz;
        tx = tx * tx * (3 - 2 * tx);
        tz = tz * tz * (3 - 2 * tz);
        const double a = lattice(o, x0, z0), b = lattice(o, x0 + 1, z0);
        const double c = lattice(o, x0, z0 + 1), d = lattice(o, x0 + 1, z0 + 1);
        h += amplitude * ((a * (1 - tx) + b * tx) * (1 - tz) +
                          (c * (1 - tx) + d * tx) * tz);
        amplitude *= p.roughness;
      }
      float* xyz = &mesh.positions[(size_t(j) * n + i) * 3];
      xyz[0] = float((u - 0.5) * p.size);
      xyz[1] = float(0.5 * p.height * h / amplitude_sum);
      xyz[2] = float((v - 0.5) * p.size);
    }
  }
  mesh.indices.reserve(size_t(TerrainTriangles(p)) * 3);
  for (int j = 0; j < p.cells; ++j) {
    for (int i = 0; i < p.cells; ++i) {
      const uint32_t a = uint32_t(j * n + i), b = a + uint32_t(n);
      // (i, j), (i, j + 1), (i + 1, j) faces +y: counter-clockwise from above.
      mesh.indices.insert(mesh.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
  // Area-weighted vertex normals (the cross product's length is twice the
  // triangle's area).
  std::vector<double> sums(mesh.positions.size(), 0.0);
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    const float* v[3];
    for (int k = 0; k < 3; ++k) v[k] = &mesh.positions[mesh.indices[t + k] * 3];
    const double e1[3] = {v[1][0] - v[0][0], v[1][1] - v[0][1],
                          v[1][2] - v[0][2]};
    const double e2[3] = {v[2][0] - v[0][0], v[2][1] - v[0][1],
                          v[2][2] - v[0][2]};
    const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1],
                         e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    for (int k = 0; k < 3; ++k) {
      for (int axis = 0; axis < 3; ++axis) {
        sums[mesh.indices[t + k] * 3 + axis] += c[axis];
      }
    }
  }
  mesh.normals.resize(mesh.positions.size());
  for (size_t i = 0; i < sums.size(); i += 3) {
    // Every grid vertex belongs to a triangle facing +y, so the sum is
    // never zero.
    const double length =
        std::sqrt(sums[i] * sums[i] + sums[i + 1] * sums[i + 1] +
                  sums[i + 2] * sums[i + 2]);
    for (int axis = 0; axis < 3; ++axis) {
      mesh.normals[i + axis] = float(sums[i + axis] / length);
    }
  }
  scene.instances.push_back({0, IdentityMatrix()});
  return scene;
}

ProceduralScene GenerateAssembly(const AssemblyParams& p) {
  VPSIM_CHECK_MSG(Validate(p).ok(), Validate(p).message().c_str());
  ProceduralScene scene;
  for (int t = 0; t < p.part_types; ++t) {
    scene.meshes.push_back(MakePart(t, p.segments));
    VPSIM_CHECK(scene.meshes.back().triangle_count() ==
                PartTriangles(t, p.segments));
  }
  // Slots on a cube of side ceil(cbrt(parts)), centred on the origin.
  int side = 1;
  while (uint64_t(side) * side * side < uint64_t(p.parts)) ++side;
  const double centre = 0.5 * (side - 1);
  scene.instances.reserve(size_t(p.parts));
  for (int i = 0; i < p.parts; ++i) {
    const uint64_t key = uint64_t(i) * 8;
    const int ix = i % side, iy = (i / side) % side, iz = i / (side * side);
    const uint32_t type =
        uint32_t(Unit(p.seed, key) * p.part_types) % uint32_t(p.part_types);
    const int turns_y = int(Unit(p.seed, key + 1) * 4) & 3;
    const int turns_x = int(Unit(p.seed, key + 2) * 4) & 3;
    const double scale = p.spacing * (0.6 + 0.4 * Unit(p.seed, key + 3));
    const double jitter = 0.1 * p.spacing;
    const auto place = TranslateScale(
        p.spacing * (ix - centre) + jitter * (Unit(p.seed, key + 4) - 0.5),
        p.spacing * (iy - centre) + jitter * (Unit(p.seed, key + 5) - 0.5),
        p.spacing * (iz - centre) + jitter * (Unit(p.seed, key + 6) - 0.5),
        scale);
    scene.instances.push_back(
        {type, Multiply(place, Multiply(QuarterTurns(1, turns_y),
                                        QuarterTurns(0, turns_x)))});
  }
  return scene;
}

ProceduralScene GenerateMolecule(const MoleculeParams& p) {
  VPSIM_CHECK_MSG(Validate(p).ok(), Validate(p).message().c_str());
  ProceduralScene scene;
  Mesh& sphere = scene.meshes.emplace_back();
  sphere.source = "procedural:molecule";
  const int slices = p.segments, stacks = Stacks(p.segments);
  AddVertex(sphere, 0, 1, 0, 0, 1, 0);
  for (int s = 1; s < stacks; ++s) {
    const double polar = kPi * s / stacks;
    for (int k = 0; k < slices; ++k) {
      const double a = 2.0 * kPi * k / slices;
      const double x = std::sin(polar) * std::cos(a);
      const double y = std::cos(polar);
      const double z = -std::sin(polar) * std::sin(a);
      AddVertex(sphere, x, y, z, x, y, z);
    }
  }
  AddVertex(sphere, 0, -1, 0, 0, -1, 0);
  const size_t south = sphere.vertex_count() - 1;
  auto ring = [&](int s, int k) {
    return 1 + size_t(s - 1) * slices + size_t(k % slices);
  };
  for (int k = 0; k < slices; ++k)
    AddTriangle(sphere, 0, ring(1, k), ring(1, k + 1));
  for (int s = 1; s + 1 < stacks; ++s) {
    for (int k = 0; k < slices; ++k) {
      AddTriangle(sphere, ring(s, k), ring(s + 1, k), ring(s + 1, k + 1));
      AddTriangle(sphere, ring(s, k), ring(s + 1, k + 1), ring(s, k + 1));
    }
  }
  for (int k = 0; k < slices; ++k) {
    AddTriangle(sphere, south, ring(stacks - 1, k + 1), ring(stacks - 1, k));
  }
  // Element radii: 0.4 x van der Waals (H 1.20, C 1.70, N 1.55, O 1.52 Å),
  // in units of a 1.5 Å bond; ball-and-stick proportions.
  static constexpr double kRadius[4] = {1.20, 1.70, 1.55, 1.52};
  static constexpr double kShare[4] = {0.3, 0.8, 0.9, 1.0};  // H C N O
  double position[3] = {0, 0, 0}, direction[3] = {1, 0, 0};
  scene.instances.reserve(size_t(p.atoms));
  for (int i = 0; i < p.atoms; ++i) {
    const uint64_t key = uint64_t(i) * 4;
    const double pick = Unit(p.seed, key);
    int element = 0;
    while (pick >= kShare[element]) ++element;
    const double radius = 0.4 * kRadius[element] / 1.5 * p.bond_length;
    scene.instances.push_back(
        {0, TranslateScale(position[0], position[1], position[2], radius)});
    // The next bond: the last direction plus a random unit vector, so the
    // chain wanders without folding straight back.
    const double z = 2.0 * Unit(p.seed, key + 1) - 1.0;
    const double phi = 2.0 * kPi * Unit(p.seed, key + 2);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    double d[3] = {direction[0] + 1.2 * r * std::cos(phi),
                   direction[1] + 1.2 * r * std::sin(phi),
                   direction[2] + 1.2 * z};
    double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (length < 1e-6) {  // the random vector cancelled the last one
      d[0] = -direction[1];
      d[1] = direction[0];
      d[2] = direction[2];
      length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    for (int axis = 0; axis < 3; ++axis) {
      direction[axis] = d[axis] / length;
      position[axis] += p.bond_length * direction[axis];
    }
  }
  return scene;
}

}  // namespace vpsim
