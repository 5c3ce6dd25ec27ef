#include "workloads/scene.h"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <numbers>

#include "api/matrix_stack.h"
#include "core/check.h"
#include "vpsim/vp.h"
#include "workloads/mesh_loader.h"
#include "workloads/yaml_reader.h"

namespace vpsim {
namespace {

// The scene schema's value checks, beyond the shared ones (yaml_reader.h).
class Reader : public YamlReader {
 public:
  using YamlReader::YamlReader;

  std::string Text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, "expected a string");
    return node.Scalar();
  }

  uint64_t Seed(const YAML::Node& node, const std::string& key) const {
    const std::string text = Plain(node, key, "an integer");
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    // strtoull accepts "-1" and wraps it: digits only.
    const bool digits = !text.empty() && text.find_first_not_of("0123456789") ==
                                             std::string::npos;
    if (!digits || *end != '\0' || errno != 0) {
      Fail(node, key,
           "expected an integer in [0, 2^64 - 1], got '" + text + "'");
    }
    return v;
  }

  // n numbers; for a colour 3 are allowed and alpha is 1.
  template <size_t N>
  std::array<double, N> Vector(const YAML::Node& node, const std::string& key,
                               double lo, double hi,
                               bool three_allowed = false) const {
    if (!node.IsSequence() ||
        !(node.size() == N || (three_allowed && node.size() == 3))) {
      Fail(node, key,
           "expected a list of " + std::to_string(N) + " numbers" +
               (three_allowed ? " (or 3, alpha 1)" : "") + Got(node));
    }
    std::array<double, N> v{};
    if (three_allowed) v[N - 1] = 1.0;
    for (size_t i = 0; i < node.size(); ++i) {
      v[i] = Number(node[i], key + "[" + std::to_string(i) + "]", lo, hi);
    }
    return v;
  }

  std::array<double, 3> Direction(const YAML::Node& node,
                                  const std::string& key) const {
    const auto v = Vector<3>(node, key, -1e30, 1e30);
    if (!(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > 0)) {
      Fail(node, key, "a direction must not be zero");
    }
    return v;
  }

  std::array<double, 4> Colour(const YAML::Node& node,
                               const std::string& key) const {
    return Vector<4>(node, key, 0.0, 1.0, true);
  }
};

const double kBig = 1e30;  // coordinates: finite and far from overflow

Matrix4 ParseTransform(const Reader& r, const YAML::Node& node,
                       const std::string& key) {
  r.CheckMap(node, key, {"translate", "rotate", "scale", "matrix"});
  if (node["matrix"]) {
    if (node["translate"] || node["rotate"] || node["scale"]) {
      r.Fail(node, key, "matrix excludes translate, rotate and scale");
    }
    const YAML::Node m = node["matrix"];
    if (!m.IsSequence() || m.size() != 16) {
      r.Fail(m, key + ".matrix", "expected 16 numbers, column-major");
    }
    Matrix4 out{};
    for (size_t i = 0; i < 16; ++i) {
      out[i] = r.Number(m[i], key + ".matrix[" + std::to_string(i) + "]", -kBig,
                        kBig);
    }
    return out;
  }
  Matrix4 scale = IdentityMatrix(), rotate = IdentityMatrix(), translate = IdentityMatrix();
  if (const YAML::Node s = node["scale"]) {
    std::array<double, 3> v{};
    if (s.IsSequence()) {
      v = r.Vector<3>(s, key + ".scale", -kBig, kBig);
    } else {
      const double k = r.Number(s, key + ".scale", -kBig, kBig);
      v = {k, k, k};
    }
    for (double x : v) {
      if (x == 0) r.Fail(s, key + ".scale", "a zero scale flattens the mesh");
    }
    scale[0] = v[0];
    scale[5] = v[1];
    scale[10] = v[2];
  }
  if (const YAML::Node rot = node["rotate"]) {
    r.CheckMap(rot, key + ".rotate", {"axis", "degrees"});
    if (!rot["axis"] || !rot["degrees"]) {
      r.Fail(rot, key + ".rotate", "needs axis and degrees");
    }
    const auto a = r.Direction(rot["axis"], key + ".rotate.axis");
    const double degrees =
        r.Number(rot["degrees"], key + ".rotate.degrees", -1e6, 1e6);
    // glRotate's matrix.
    const double length = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double x = a[0] / length, y = a[1] / length, z = a[2] / length;
    const double angle = degrees * std::numbers::pi / 180.0;
    const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
    const double m[3][3] = {
        {t * x * x + c, t * x * y - s * z, t * x * z + s * y},
        {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
        {t * x * z - s * y, t * y * z + s * x, t * z * z + c}};
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) rotate[col * 4 + row] = m[row][col];
    }
  }
  if (const YAML::Node t = node["translate"]) {
    const auto v = r.Vector<3>(t, key + ".translate", -kBig, kBig);
    translate[12] = v[0];
    translate[13] = v[1];
    translate[14] = v[2];
  }
  return Multiply(translate, Multiply(rotate, scale));
}

// A procedural generator's parameter named by the first word of Validate's
// message ("cells 9000: ..."), for the line.
template <typename Params>
void CheckProcedural(const Reader& r, const YAML::Node& node,
                     const std::string& key, const Params& params) {
  if (Status s = Validate(params); !s.ok()) {
    const std::string param = s.message().substr(0, s.message().find(' '));
    const YAML::Node at = node[param];
    r.Fail(at ? at : node, key + (at ? "." + param : ""), s.message(),
           Reader::Line(node));
  }
}

SceneMesh ParseMesh(const Reader& r, const std::string& name,
                    const YAML::Node& node, const std::string& key,
                    const std::string& folder) {
  SceneMesh mesh;
  mesh.name = name;
  mesh.line = Reader::Line(node);
  r.CheckMap(node, key, {"file", "optional", "procedural"});
  if (bool(node["file"]) == bool(node["procedural"])) {
    r.Fail(node, key, "needs exactly one of file and procedural");
  }
  if (node["optional"] && !node["file"]) {
    r.Fail(node["optional"], key + ".optional", "only for a file mesh");
  }
  if (node["file"]) {
    mesh.file = Resolve(folder, r.Text(node["file"], key + ".file"));
    if (mesh.file.empty()) r.Fail(node["file"], key + ".file", "empty path");
    if (const YAML::Node o = node["optional"]) {
      const std::string v = r.Plain(o, key + ".optional", "true or false");
      if (v != "true" && v != "false") {
        r.Fail(o, key + ".optional", "expected true or false, got '" + v + "'");
      }
      mesh.optional = v == "true";
    }
    return mesh;
  }
  const YAML::Node p = node["procedural"];
  const std::string pkey = key + ".procedural";
  if (!p.IsMap() || !p["type"]) r.Fail(p, pkey, "needs a type");
  const std::string type = r.Text(p["type"], pkey + ".type");
  auto integer = [&](const char* param, int* out, int64_t lo, int64_t hi) {
    if (p[param]) *out = int(r.Integer(p[param], pkey + "." + param, lo, hi));
  };
  auto number = [&](const char* param, double* out) {
    if (p[param]) *out = r.Number(p[param], pkey + "." + param, -kBig, kBig);
  };
  auto seed = [&](uint64_t* out) {
    if (p["seed"]) *out = r.Seed(p["seed"], pkey + ".seed");
  };
  // Integers are read within int's range here; Validate has the real ones.
  constexpr int64_t kLo = -(int64_t{1} << 31), kHi = (int64_t{1} << 31) - 1;
  if (type == "terrain") {
    mesh.kind = SceneMesh::Kind::kTerrain;
    r.CheckMap(
        p, pkey,
        {"type", "cells", "size", "height", "octaves", "roughness", "seed"});
    TerrainParams& t = mesh.terrain;
    integer("cells", &t.cells, kLo, kHi);
    number("size", &t.size);
    number("height", &t.height);
    integer("octaves", &t.octaves, kLo, kHi);
    number("roughness", &t.roughness);
    seed(&t.seed);
    CheckProcedural(r, p, pkey, t);
  } else if (type == "assembly") {
    mesh.kind = SceneMesh::Kind::kAssembly;
    r.CheckMap(p, pkey,
               {"type", "parts", "part_types", "segments", "spacing", "seed"});
    AssemblyParams& a = mesh.assembly;
    integer("parts", &a.parts, kLo, kHi);
    integer("part_types", &a.part_types, kLo, kHi);
    integer("segments", &a.segments, kLo, kHi);
    number("spacing", &a.spacing);
    seed(&a.seed);
    CheckProcedural(r, p, pkey, a);
  } else if (type == "molecule") {
    mesh.kind = SceneMesh::Kind::kMolecule;
    r.CheckMap(p, pkey, {"type", "atoms", "segments", "bond_length", "seed"});
    MoleculeParams& m = mesh.molecule;
    integer("atoms", &m.atoms, kLo, kHi);
    integer("segments", &m.segments, kLo, kHi);
    number("bond_length", &m.bond_length);
    seed(&m.seed);
    CheckProcedural(r, p, pkey, m);
  } else {
    r.Fail(p["type"], pkey + ".type",
           "unknown generator '" + type +
               "' (expected terrain, assembly or "
               "molecule)");
  }
  return mesh;
}

// Instances a mesh brings itself (a procedural assembly or molecule), and an
// upper bound of its triangles per instance; file meshes: 1 and unknown (0).
void ProceduralSize(const SceneMesh& mesh, uint64_t* instances,
                    uint64_t* triangles) {
  switch (mesh.kind) {
    case SceneMesh::Kind::kFile:
      *instances = 1;
      *triangles = 0;
      return;
    case SceneMesh::Kind::kTerrain:
      *instances = 1;
      *triangles = TerrainTriangles(mesh.terrain);
      return;
    case SceneMesh::Kind::kAssembly:
      *instances = uint64_t(mesh.assembly.parts);
      *triangles = AssemblyTriangles(mesh.assembly);
      return;
    case SceneMesh::Kind::kMolecule:
      *instances = uint64_t(mesh.molecule.atoms);
      *triangles = MoleculeTriangles(mesh.molecule);
      return;
  }
}

void ParseCamera(const Reader& r, const YAML::Node& node, SceneCamera* c) {
  const std::string key = "camera";
  r.CheckMap(node, key,
             {"fov_degrees", "far_over_near", "near", "far", "path"});
  if (node["fov_degrees"]) {
    c->fov_degrees =
        r.Number(node["fov_degrees"], key + ".fov_degrees", 0, 180, true, true);
  }
  if (node["far_over_near"]) {
    c->far_over_near = r.Number(node["far_over_near"], key + ".far_over_near",
                                1, 1e7, true, false);
  }
  if (node["near"])
    c->near = r.Number(node["near"], key + ".near", 0, kBig, true);
  if (node["far"]) {
    if (!node["near"]) r.Fail(node["far"], key + ".far", "needs near as well");
    c->far = r.Number(node["far"], key + ".far", c->near, kBig, true);
  }
  const YAML::Node path = node["path"];
  if (!path) r.Fail(node, key + ".path", "required");
  const std::string pkey = key + ".path";
  if (!path.IsMap() || !path["type"]) r.Fail(path, pkey, "needs a type");
  const std::string type = r.Text(path["type"], pkey + ".type");
  if (type == "orbit") {
    c->path = SceneCamera::PathType::kOrbit;
    r.CheckMap(path, pkey,
               {"type", "frames", "center", "radius", "distance_scale",
                "elevation_degrees"});
    if (!path["frames"]) r.Fail(path, pkey + ".frames", "required");
    c->frames =
        int(r.Integer(path["frames"], pkey + ".frames", 1, kMaxSceneFrames));
    if (path["center"]) {
      c->has_center = true;
      c->center = r.Vector<3>(path["center"], pkey + ".center", -kBig, kBig);
    }
    if (path["radius"]) {
      c->radius = r.Number(path["radius"], pkey + ".radius", 0, kBig, true);
    }
    if (path["distance_scale"]) {
      if (path["radius"]) {
        r.Fail(path["distance_scale"], pkey + ".distance_scale",
               "excludes radius (it scales the derived radius)");
      }
      c->distance_scale =
          r.Number(path["distance_scale"], pkey + ".distance_scale", 0.01, 1e6);
    }
    if (path["elevation_degrees"]) {
      // At the poles the view is parallel to up (camera_path.h).
      c->elevation_degrees =
          r.Number(path["elevation_degrees"], pkey + ".elevation_degrees", -90,
                   90, true, true);
    }
    return;
  }
  if (type != "fly-through") {
    r.Fail(path["type"], pkey + ".type",
           "unknown path '" + type + "' (expected orbit or fly-through)");
  }
  c->path = SceneCamera::PathType::kFlyThrough;
  r.CheckMap(path, pkey, {"type", "frames", "interpolation", "keys"});
  if (!node["near"]) {
    r.Fail(node, key + ".near",
           "required for a fly-through (the eye may be inside the scene, so "
           "there is no distance to derive it from)");
  }
  if (path["interpolation"]) {
    const std::string i =
        r.Text(path["interpolation"], pkey + ".interpolation");
    if (i == "linear") {
      c->interpolation = CameraInterpolation::kLinear;
    } else if (i == "catmull-rom") {
      c->interpolation = CameraInterpolation::kCatmullRom;
    } else {
      r.Fail(path["interpolation"], pkey + ".interpolation",
             "expected linear or catmull-rom, got '" + i + "'");
    }
  }
  const YAML::Node keys = path["keys"];
  if (!keys || !keys.IsSequence() || keys.size() == 0) {
    r.Fail(keys ? keys : path, pkey + ".keys", "expected a list of keys",
           Reader::Line(path));
  }
  for (size_t k = 0; k < keys.size(); ++k) {
    const YAML::Node kn = keys[k];
    const std::string kkey = pkey + ".keys[" + std::to_string(k) + "]";
    r.CheckMap(kn, kkey, {"frame", "eye", "target", "up"});
    if (!kn["frame"] || !kn["eye"] || !kn["target"]) {
      r.Fail(kn, kkey, "needs frame, eye and target");
    }
    CameraKey key_frame;
    key_frame.frame =
        double(r.Integer(kn["frame"], kkey + ".frame", 0, kMaxSceneFrames - 1));
    if (k == 0 && key_frame.frame != 0) {
      r.Fail(kn["frame"], kkey + ".frame", "the first key must be at frame 0");
    }
    if (k > 0 && !(key_frame.frame > c->keys.back().frame)) {
      r.Fail(kn["frame"], kkey + ".frame", "key frames must increase strictly");
    }
    const auto eye = r.Vector<3>(kn["eye"], kkey + ".eye", -kBig, kBig);
    const auto target =
        r.Vector<3>(kn["target"], kkey + ".target", -kBig, kBig);
    std::array<double, 3> up = {0, 1, 0};
    if (kn["up"]) up = r.Direction(kn["up"], kkey + ".up");
    for (int i = 0; i < 3; ++i) {
      key_frame.pose.eye[i] = eye[i];
      key_frame.pose.target[i] = target[i];
      key_frame.pose.up[i] = up[i];
    }
    c->keys.push_back(key_frame);
  }
  const int last = int(c->keys.back().frame);
  c->frames = last + 1;
  if (path["frames"]) {
    c->frames = int(
        r.Integer(path["frames"], pkey + ".frames", last + 1, kMaxSceneFrames));
  }
  // Every frame's look-at must be defined; after the last key the pose holds.
  for (int f = 0; f <= last; ++f) {
    if (!ValidLookAt(FlyThroughPose(c->keys, c->interpolation, f))) {
      r.Fail(keys, pkey + ".keys",
             "at frame " + std::to_string(f) +
                 " the eye meets the target or looks along up");
    }
  }
}

SceneLight ParseLight(const Reader& r, const YAML::Node& node,
                      const std::string& key) {
  SceneLight light;
  if (!node.IsMap() || !node["type"]) r.Fail(node, key, "needs a type");
  const std::string type = r.Text(node["type"], key + ".type");
  if (type == "directional") {
    light.type = SceneLight::Type::kDirectional;
    r.CheckMap(node, key,
               {"type", "direction", "ambient", "diffuse", "specular"});
    if (node["direction"]) {
      const auto d = r.Direction(node["direction"], key + ".direction");
      light.position = {d[0], d[1], d[2], 0.0};
    }
  } else if (type == "point" || type == "spot") {
    const bool spot = type == "spot";
    light.type = spot ? SceneLight::Type::kSpot : SceneLight::Type::kPoint;
    if (spot) {
      r.CheckMap(
          node, key,
          {"type", "position", "ambient", "diffuse", "specular", "attenuation",
           "spot_direction", "spot_exponent", "spot_cutoff_degrees"});
      light.spot_cutoff_degrees = 45.0;
    } else {
      r.CheckMap(node, key,
                 {"type", "position", "ambient", "diffuse", "specular",
                  "attenuation"});
    }
    if (!node["position"]) r.Fail(node, key + ".position", "required");
    const auto p =
        r.Vector<3>(node["position"], key + ".position", -kBig, kBig);
    light.position = {p[0], p[1], p[2], 1.0};
    if (const YAML::Node a = node["attenuation"]) {
      const std::string akey = key + ".attenuation";
      r.CheckMap(a, akey, {"constant", "linear", "quadratic"});
      if (a["constant"]) {
        light.constant_attenuation =
            r.Number(a["constant"], akey + ".constant", 0, kBig);
      }
      if (a["linear"]) {
        light.linear_attenuation =
            r.Number(a["linear"], akey + ".linear", 0, kBig);
      }
      if (a["quadratic"]) {
        light.quadratic_attenuation =
            r.Number(a["quadratic"], akey + ".quadratic", 0, kBig);
      }
      if (light.constant_attenuation == 0 && light.linear_attenuation == 0 &&
          light.quadratic_attenuation == 0) {
        r.Fail(a, akey, "all three factors zero divide by zero");
      }
    }
    if (spot) {
      if (node["spot_direction"]) {
        light.spot_direction =
            r.Direction(node["spot_direction"], key + ".spot_direction");
      }
      if (node["spot_exponent"]) {
        light.spot_exponent =
            r.Number(node["spot_exponent"], key + ".spot_exponent", 0, 128);
      }
      if (node["spot_cutoff_degrees"]) {
        light.spot_cutoff_degrees = r.Number(
            node["spot_cutoff_degrees"], key + ".spot_cutoff_degrees", 0, 90);
      }
    }
  } else {
    r.Fail(
        node["type"], key + ".type",
        "unknown light '" + type + "' (expected directional, point or spot)");
  }
  if (node["ambient"])
    light.ambient = r.Colour(node["ambient"], key + ".ambient");
  if (node["diffuse"])
    light.diffuse = r.Colour(node["diffuse"], key + ".diffuse");
  if (node["specular"]) {
    light.specular = r.Colour(node["specular"], key + ".specular");
  }
  return light;
}

SceneMaterial ParseMaterial(const Reader& r, const std::string& name,
                            const YAML::Node& node, const std::string& key) {
  SceneMaterial m;
  m.name = name;
  r.CheckMap(node, key,
             {"ambient", "diffuse", "specular", "emission", "shininess"});
  if (node["ambient"]) m.ambient = r.Colour(node["ambient"], key + ".ambient");
  if (node["diffuse"]) m.diffuse = r.Colour(node["diffuse"], key + ".diffuse");
  if (node["specular"])
    m.specular = r.Colour(node["specular"], key + ".specular");
  if (node["emission"])
    m.emission = r.Colour(node["emission"], key + ".emission");
  if (node["shininess"]) {
    m.shininess = r.Number(node["shininess"], key + ".shininess", 0, 128);
  }
  return m;
}

// A map of named entries, names non-empty and unique.
template <typename F>
void ForEachNamed(const Reader& r, const YAML::Node& node,
                  const std::string& key, F&& f) {
  if (!node.IsMap()) r.Fail(node, key, "expected a map from names to entries");
  std::vector<std::string> names;
  for (const auto& entry : node) {
    const YAML::Node name_node = entry.first;
    const YAML::Node value = entry.second;
    if (!name_node.IsScalar() || name_node.Scalar().empty()) {
      r.Fail(name_node, key, "a name must be a non-empty string");
    }
    const std::string name = name_node.Scalar();
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      r.Fail(name_node, key + "." + name, "duplicate name");
    }
    names.push_back(name);
    f(name, value, key + "." + name);
  }
}

void ParseDocument(const Reader& r, const YAML::Node& root, Scene* scene) {
  const std::string folder = Folder(r.path());
  r.CheckMap(root, "",
             {"name", "chip", "viewport", "precision", "camera", "meshes",
              "materials", "lights", "objects"});
  if (root["name"]) scene->name = r.Text(root["name"], "name");
  if (const YAML::Node chip = root["chip"]) {
    const std::string value = r.Text(chip, "chip");
    if (value.empty()) r.Fail(chip, "chip", "empty");
    const bool is_path =
        value.find('/') != std::string::npos || value.ends_with(".cfg");
    scene->chip = is_path ? Resolve(folder, value) : value;
  }
  if (const YAML::Node v = root["viewport"]) {
    r.CheckMap(v, "viewport", {"width", "height"});
    if (v["width"]) {
      scene->width =
          int(r.Integer(v["width"], "viewport.width", 1, VP_MAX_VIEWPORT_DIM));
    }
    if (v["height"]) {
      scene->height = int(
          r.Integer(v["height"], "viewport.height", 1, VP_MAX_VIEWPORT_DIM));
    }
  }
  if (const YAML::Node p = root["precision"]) {
    r.CheckMap(p, "precision", {"mode", "tolerance_px", "bits"});
    if (p["mode"]) {
      scene->mode = r.Text(p["mode"], "precision.mode");
      if (scene->mode != "uniform" && scene->mode != "view-dependent" &&
          scene->mode != "float32") {
        r.Fail(p["mode"], "precision.mode",
               "expected uniform, view-dependent or float32, got '" +
                   scene->mode + "'");
      }
    }
    if (p["tolerance_px"]) {
      scene->tolerance_px = r.Number(
          p["tolerance_px"], "precision.tolerance_px", 1.0 / 65536, 1e6);
    }
    if (p["bits"]) {
      scene->bits = int(r.Integer(p["bits"], "precision.bits", 0, 32));
      if (scene->bits == 1) {
        r.Fail(p["bits"], "precision.bits", "expected 0 (planned) or 2..32");
      }
    }
  }
  if (const YAML::Node m = root["meshes"]) {
    ForEachNamed(
        r, m, "meshes",
        [&](const std::string& name, const YAML::Node& node,
            const std::string& key) {
          scene->meshes.push_back(ParseMesh(r, name, node, key, folder));
        });
  }
  if (const YAML::Node m = root["materials"]) {
    ForEachNamed(
        r, m, "materials",
        [&](const std::string& name, const YAML::Node& node,
            const std::string& key) {
          scene->materials.push_back(ParseMaterial(r, name, node, key));
        });
  }
  if (const YAML::Node l = root["lights"]) {
    if (!l.IsSequence()) r.Fail(l, "lights", "expected a list");
    if (l.size() > size_t(kMaxSceneLights)) {
      r.Fail(l, "lights",
             std::to_string(l.size()) + " lights, at most " +
                 std::to_string(kMaxSceneLights) + " (VP_LIGHT0..7)");
    }
    for (size_t i = 0; i < l.size(); ++i) {
      scene->lights.push_back(
          ParseLight(r, l[i], "lights[" + std::to_string(i) + "]"));
    }
  }
  if (!root["camera"]) r.Fail(root, "camera", "required", 1);
  ParseCamera(r, root["camera"], &scene->camera);
  const YAML::Node objects = root["objects"];
  if (!objects || !objects.IsSequence() || objects.size() == 0) {
    r.Fail(objects ? objects : root, "objects", "expected a list of objects",
           1);
  }
  uint64_t draws = 0, procedural_triangles = 0;
  for (size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node o = objects[i];
    const std::string key = "objects[" + std::to_string(i) + "]";
    r.CheckMap(o, key, {"mesh", "material", "fit", "transform", "instances"});
    SceneObject object;
    object.line = Reader::Line(o);
    if (!o["mesh"]) r.Fail(o, key + ".mesh", "required");
    const std::string mesh = r.Text(o["mesh"], key + ".mesh");
    const auto found =
        std::find_if(scene->meshes.begin(), scene->meshes.end(),
                     [&](const SceneMesh& m) { return m.name == mesh; });
    if (found == scene->meshes.end()) {
      r.Fail(o["mesh"], key + ".mesh",
             "no mesh named '" + mesh + "' in meshes");
    }
    object.mesh = size_t(found - scene->meshes.begin());
    if (o["material"]) {
      const std::string material = r.Text(o["material"], key + ".material");
      const auto m = std::find_if(
          scene->materials.begin(), scene->materials.end(),
          [&](const SceneMaterial& x) { return x.name == material; });
      if (m == scene->materials.end()) {
        r.Fail(o["material"], key + ".material",
               "no material named '" + material + "' in materials");
      }
      object.material = int(m - scene->materials.begin());
    }
    if (o["fit"])
      object.fit_radius = r.Number(o["fit"], key + ".fit", 0, kBig, true);
    const Matrix4 transform =
        o["transform"] ? ParseTransform(r, o["transform"], key + ".transform")
                       : IdentityMatrix();
    if (const YAML::Node inst = o["instances"]) {
      if (!inst.IsSequence() || inst.size() == 0) {
        r.Fail(inst, key + ".instances", "expected a list of transforms");
      }
      if (inst.size() > kMaxSceneInstances) {
        r.Fail(
            inst, key + ".instances",
            "more than " + std::to_string(kMaxSceneInstances) + " instances");
      }
      for (size_t k = 0; k < inst.size(); ++k) {
        object.models.push_back(Multiply(
            transform,
            ParseTransform(r, inst[k],
                           key + ".instances[" + std::to_string(k) + "]")));
      }
    } else {
      object.models.push_back(transform);
    }
    // Sizes before any generation: draws and procedural triangles per frame.
    uint64_t instances = 0, triangles = 0;
    ProceduralSize(*found, &instances, &triangles);
    draws += instances * object.models.size();
    procedural_triangles += triangles * object.models.size();
    if (draws > kMaxSceneInstances) {
      r.Fail(o, key,
             std::to_string(draws) +
                 " draws per frame so far, above "
                 "the limit of " +
                 std::to_string(kMaxSceneInstances));
    }
    if (procedural_triangles > kMaxSceneTriangles) {
      r.Fail(o, key,
             std::to_string(procedural_triangles) +
                 " procedural triangles per frame so far, above the "
                 "limit of " +
                 std::to_string(kMaxSceneTriangles));
    }
    scene->objects.push_back(std::move(object));
  }
}

// Grows [lo, hi] by the box's 8 corners under model.
void ExtendBounds(const BoundingBox& box, const Matrix4& model, bool* any,
                  double lo[3], double hi[3]) {
  for (int corner = 0; corner < 8; ++corner) {
    const double p[3] = {corner & 1 ? box.max[0] : box.min[0],
                         corner & 2 ? box.max[1] : box.min[1],
                         corner & 4 ? box.max[2] : box.min[2]};
    for (int row = 0; row < 3; ++row) {
      const double w = model[row] * p[0] + model[4 + row] * p[1] +
                       model[8 + row] * p[2] + model[12 + row];
      lo[row] = *any ? std::min(lo[row], w) : w;
      hi[row] = *any ? std::max(hi[row], w) : w;
    }
    *any = true;
  }
}

// Bounds of a scene mesh's instances (meshes from `first` on).
void Bounds(const std::vector<Mesh>& meshes,
            const std::vector<ProceduralInstance>& instances, uint32_t first,
            const Matrix4& model, double lo[3], double hi[3]) {
  bool any = false;
  for (int axis = 0; axis < 3; ++axis) lo[axis] = hi[axis] = 0;
  for (const ProceduralInstance& inst : instances) {
    ExtendBounds(ComputeBoundingBox(meshes[first + inst.mesh]),
                 Multiply(model, inst.model), &any, lo, hi);
  }
}

}  // namespace

Status ParseScene(const std::string& text, const std::string& path,
                  Scene* scene) {
  Scene parsed;
  parsed.path = path;
  const Reader reader(path);
  const Status status = ParseYaml(
      text, path, "empty scene (needs camera and objects)",
      [&](const YAML::Node& root) { ParseDocument(reader, root, &parsed); });
  if (!status.ok()) return status;
  *scene = std::move(parsed);
  return Status::Ok();
}

Status ReadScene(const std::string& path, Scene* scene) {
  std::string text;
  if (Status s = ReadTextFile(path, "scene", kMaxSceneFileBytes, &text);
      !s.ok()) {
    return s;
  }
  return ParseScene(text, path, scene);
}

Status BuildSceneGeometry(const Scene& scene, SceneGeometry* geometry) {
  SceneGeometry g;
  // File meshes first: their sizes are known only once loaded, and the
  // per-frame limit must hold before the procedural ones are generated.
  std::vector<Mesh> loaded(scene.meshes.size());
  std::vector<uint64_t> triangles(scene.meshes.size(), 0);
  std::vector<bool> absent(scene.meshes.size(), false);
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const SceneMesh& m = scene.meshes[i];
    uint64_t instances = 0;
    ProceduralSize(m, &instances, &triangles[i]);
    if (m.kind != SceneMesh::Kind::kFile) continue;
    struct stat st;
    if (m.optional && stat(m.file.c_str(), &st) != 0 && errno == ENOENT) {
      absent[i] = true;
      continue;
    }
    if (Status s = LoadMesh(m.file, &loaded[i]); !s.ok()) {
      return Status::Error(scene.path + ":" + std::to_string(m.line) +
                           ": meshes." + m.name + ": " + s.message());
    }
    triangles[i] = loaded[i].triangle_count();
  }
  uint64_t total = 0;
  for (const SceneObject& o : scene.objects) {
    total += triangles[o.mesh] * o.models.size();
  }
  if (total > kMaxSceneTriangles) {
    return Status::Error(scene.path + ": objects: " + std::to_string(total) +
                         " triangles per frame, above the limit of " +
                         std::to_string(kMaxSceneTriangles));
  }
  // Each scene mesh becomes one or more geometry meshes; first[i] is where
  // scene mesh i's start.
  std::vector<uint32_t> first(scene.meshes.size());
  std::vector<std::vector<ProceduralInstance>> own(scene.meshes.size());
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const SceneMesh& m = scene.meshes[i];
    first[i] = uint32_t(g.meshes.size());
    ProceduralScene generated;
    if (absent[i]) {
      size_t objects = 0;
      for (const SceneObject& o : scene.objects) objects += o.mesh == i;
      g.skipped.push_back("meshes." + m.name + ": " + m.file +
                          ": absent, skipped with its " +
                          std::to_string(objects) + " object(s)");
      continue;
    }
    switch (m.kind) {
      case SceneMesh::Kind::kFile:
        g.meshes.push_back(std::move(loaded[i]));
        own[i].push_back({0, IdentityMatrix()});
        continue;
      case SceneMesh::Kind::kTerrain:
        generated = GenerateTerrain(m.terrain);
        break;
      case SceneMesh::Kind::kAssembly:
        generated = GenerateAssembly(m.assembly);
        break;
      case SceneMesh::Kind::kMolecule:
        generated = GenerateMolecule(m.molecule);
        break;
    }
    for (Mesh& mesh : generated.meshes) g.meshes.push_back(std::move(mesh));
    own[i] = std::move(generated.instances);
  }
  bool any = false;
  for (const SceneObject& o : scene.objects) {
    if (absent[o.mesh]) continue;
    Matrix4 fit = IdentityMatrix();
    if (o.fit_radius > 0) {
      double lo[3], hi[3];
      Bounds(g.meshes, own[o.mesh], first[o.mesh], IdentityMatrix(), lo, hi);
      double squared = 0;
      for (int axis = 0; axis < 3; ++axis) {
        squared += 0.25 * (hi[axis] - lo[axis]) * (hi[axis] - lo[axis]);
      }
      const double scale =
          squared > 0 ? o.fit_radius / std::sqrt(squared) : 1.0;
      fit[0] = fit[5] = fit[10] = scale;
      for (int axis = 0; axis < 3; ++axis) {
        fit[12 + axis] = -scale * 0.5 * (lo[axis] + hi[axis]);
      }
    }
    for (const Matrix4& model : o.models) {
      for (const ProceduralInstance& inst : own[o.mesh]) {
        SceneDraw d;
        d.mesh = first[o.mesh] + inst.mesh;
        d.material = o.material;
        d.model = Multiply(model, Multiply(fit, inst.model));
        const Mesh& mesh = g.meshes[d.mesh];
        g.drawn_triangles += mesh.triangle_count();
        g.drawn_vertices += mesh.vertex_count();
        ExtendBounds(ComputeBoundingBox(mesh), d.model, &any, g.min, g.max);
        g.draws.push_back(d);
      }
    }
  }
  if (g.draws.empty()) {
    return Status::Error(scene.path +
                         ": nothing to draw: every object's mesh "
                         "is absent (" +
                         g.skipped.front() + ")");
  }
  *geometry = std::move(g);
  return Status::Ok();
}

namespace {

double BoundsRadius(const SceneGeometry& g, double center[3]) {
  double squared = 0;
  for (int axis = 0; axis < 3; ++axis) {
    center[axis] = 0.5 * (g.min[axis] + g.max[axis]);
    const double half = 0.5 * (g.max[axis] - g.min[axis]);
    squared += half * half;
  }
  return std::sqrt(squared);
}

double OrbitDistance(const Scene& scene, const SceneGeometry& g,
                     double center[3], double* bounds_radius) {
  const SceneCamera& c = scene.camera;
  *bounds_radius = BoundsRadius(g, center);
  if (c.has_center) {
    for (int axis = 0; axis < 3; ++axis) center[axis] = c.center[axis];
  }
  if (c.radius > 0) return c.radius;
  const double half_fov = c.fov_degrees * std::numbers::pi / 360.0;
  // A scene of one point still needs an orbit: radius 1 in its units.
  const double r = *bounds_radius > 0 ? *bounds_radius : 1.0;
  return c.distance_scale * r / std::sin(half_fov);
}

}  // namespace

CameraPose ScenePose(const Scene& scene, const SceneGeometry& geometry,
                     int frame) {
  const SceneCamera& c = scene.camera;
  if (c.path == SceneCamera::PathType::kFlyThrough) {
    return FlyThroughPose(c.keys, c.interpolation, frame);
  }
  double center[3], bounds_radius;
  const double distance =
      OrbitDistance(scene, geometry, center, &bounds_radius);
  return OrbitPose(center, distance,
                   c.elevation_degrees * std::numbers::pi / 180.0, frame,
                   c.frames);
}

void SceneClipPlanes(const Scene& scene, const SceneGeometry& geometry,
                     double* near, double* far) {
  const SceneCamera& c = scene.camera;
  if (c.near > 0) {
    *near = c.near;
    *far = c.far > 0 ? c.far : c.near * c.far_over_near;
    return;
  }
  VPSIM_CHECK(c.path == SceneCamera::PathType::kOrbit);
  double center[3], bounds_radius;
  const double distance =
      OrbitDistance(scene, geometry, center, &bounds_radius);
  *near = std::max(distance - bounds_radius, distance * 1e-3) * 0.5;
  *far = *near * c.far_over_near;
}

}  // namespace vpsim
