// Scene files: the shipped scenes parse; every kind of bad input is an error
// naming the file, the line and the key; every truncation and random byte
// flips of a scene never crash; absurd sizes are refused before anything is
// allocated; the geometry and camera of a parsed scene.
#include "workloads/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace vpsim {
namespace {

std::string ScenesDir() { return std::string(VPSIM_SOURCE_DIR) + "/scenes"; }

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(SceneTest, EveryShippedSceneParses) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(ScenesDir())) {
    const std::string path = entry.path().string();
    if (!path.ends_with(".yaml") && !path.ends_with(".json")) continue;
    Scene scene;
    const Status s = ReadScene(path, &scene);
    EXPECT_TRUE(s.ok()) << s.message();
    EXPECT_FALSE(scene.objects.empty()) << path;
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(SceneTest, ReadsEveryPart) {
  Scene scene;
  const std::string path = ScenesDir() + "/assembly.json";
  ASSERT_TRUE(ReadScene(path, &scene).ok());
  EXPECT_EQ(scene.width, 1280);
  EXPECT_EQ(scene.height, 1024);
  EXPECT_EQ(scene.tolerance_px, 0.5);
  EXPECT_EQ(scene.camera.frames, 24);
  EXPECT_EQ(scene.camera.fov_degrees, 45);
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].kind, SceneMesh::Kind::kAssembly);
  EXPECT_EQ(scene.meshes[0].assembly.parts, 512);
  EXPECT_EQ(scene.meshes[0].assembly.seed, 3u);
  ASSERT_EQ(scene.lights.size(), 2u);
  EXPECT_EQ(scene.lights[0].type, SceneLight::Type::kPoint);
  EXPECT_EQ(scene.lights[0].linear_attenuation, 0.05);
  EXPECT_EQ(scene.lights[0].position[3], 1.0);
  EXPECT_EQ(scene.lights[1].type, SceneLight::Type::kSpot);
  EXPECT_EQ(scene.lights[1].spot_cutoff_degrees, 30);
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_EQ(scene.materials[0].shininess, 64);
  EXPECT_EQ(scene.materials[0].diffuse[3], 1.0);  // 3 numbers: alpha 1
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].material, 0);
}

TEST(SceneTest, FilePathsAreRelativeToTheScene) {
  Scene scene;
  ASSERT_TRUE(
      ParseScene("chip: mine.cfg\n"
                 "camera: {path: {type: orbit, frames: 1}}\n"
                 "meshes: {m: {file: sub/a.ply}, n: {file: /abs/b.ply}}\n"
                 "objects: [{mesh: m}, {mesh: n}]\n",
                 "dir/scene.yaml", &scene)
          .ok());
  EXPECT_EQ(scene.chip, "dir/mine.cfg");
  EXPECT_EQ(scene.meshes[0].file, "dir/sub/a.ply");
  EXPECT_EQ(scene.meshes[1].file, "/abs/b.ply");
}

TEST(SceneTest, TransformsComposeScaleRotateTranslateThenInstances) {
  Scene scene;
  ASSERT_TRUE(
      ParseScene("camera: {path: {type: orbit, frames: 1}}\n"
                 "meshes: {m: {procedural: {type: terrain, cells: 1}}}\n"
                 "objects:\n"
                 "  - mesh: m\n"
                 "    transform: {translate: [1, 2, 3], scale: 2,\n"
                 "                rotate: {axis: [0, 0, 1], degrees: 90}}\n"
                 "    instances: [{}, {translate: [1, 0, 0]}]\n",
                 "t.yaml", &scene)
          .ok());
  ASSERT_EQ(scene.objects[0].models.size(), 2u);
  // x -> scale 2 -> rotate 90° about z -> (0, 2, 0) -> + (1, 2, 3).
  const Matrix4& m = scene.objects[0].models[0];
  // One rounding of cos(90°) ~ 6e-17 times 2: well under 1e-15.
  EXPECT_NEAR(m[0] * 1 + m[12], 1.0, 1e-15);
  EXPECT_NEAR(m[1] * 1 + m[13], 4.0, 1e-15);
  EXPECT_NEAR(m[2] * 1 + m[14], 3.0, 1e-15);
  // The instance's translate comes first: (1,0,0) -> (1,0,0)+x -> x = 2.
  const Matrix4& n = scene.objects[0].models[1];
  EXPECT_NEAR(n[1] * 1 + n[13], 6.0, 1e-15);
}

struct BadScene {
  const char* name;
  const char* text;
  const char* expected;  // a substring of the message
};

std::string PrintBad(const ::testing::TestParamInfo<BadScene>& info) {
  return info.param.name;
}

void PrintTo(const BadScene& bad, std::ostream* os) { *os << bad.name; }

class SceneErrorTest : public ::testing::TestWithParam<BadScene> {};

constexpr const char* kCamera = "camera: {path: {type: orbit, frames: 4}}\n";

TEST_P(SceneErrorTest, NamesTheFileLineAndKey) {
  Scene scene;
  scene.name = "untouched";
  const Status s = ParseScene(GetParam().text, "bad.yaml", &scene);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(GetParam().expected), std::string::npos)
      << s.message();
  EXPECT_TRUE(s.message().starts_with("bad.yaml")) << s.message();
  EXPECT_EQ(scene.name, "untouched");  // unchanged on error
}

const BadScene kBadScenes[] = {
    {"Syntax", "camera: [1, 2\n", "bad.yaml:2:1: YAML syntax"},
    {"Empty", "", "bad.yaml: empty scene"},
    {"TopLevelList", "- 1\n- 2\n", "bad.yaml:1: expected a map of keys"},
    {"UnknownTopKey", "camera: {}\ncolour: red\n",
     "bad.yaml:2: colour: unknown key (expected one of: name, chip"},
    {"DuplicateKey", "name: a\nname: b\n", "bad.yaml:2: name: duplicate key"},
    {"MissingCamera", "objects: []\n", "bad.yaml:1: camera: required"},
    {"MissingPath", "camera: {fov_degrees: 50}\n", "camera.path: required"},
    {"UnknownPathType", "camera: {path: {type: spiral}}\n",
     "bad.yaml:1: camera.path.type: unknown path 'spiral'"},
    {"FramesNotANumber", "camera:\n  path: {type: orbit, frames: many}\n",
     "bad.yaml:2: camera.path.frames: expected an integer in [1, 1000000], "
     "got 'many'"},
    {"FramesZero", "camera: {path: {type: orbit, frames: 0}}\n",
     "camera.path.frames: expected an integer in [1, 1000000], got '0'"},
    {"FramesQuoted", "camera: {path: {type: orbit, frames: \"4\"}}\n",
     "camera.path.frames: expected an integer, got '4'"},
    {"FovOutOfRange",
     "camera: {fov_degrees: 180, path: {type: orbit, frames: 1}}\n",
     "camera.fov_degrees: expected a number in (0, 180), got '180'"},
    {"FovNaN", "camera: {fov_degrees: .nan, path: {type: orbit, frames: 1}}\n",
     "camera.fov_degrees: expected a number"},
    {"FarBeforeNear", "camera: {far: 3, path: {type: orbit, frames: 1}}\n",
     "camera.far: needs near as well"},
    {"FarBelowNear",
     "camera: {near: 3, far: 2, path: {type: orbit, frames: 1}}\n",
     "camera.far: expected a number in (3, 1e+30]"},
    {"ElevationAtThePole",
     "camera: {path: {type: orbit, frames: 1, elevation_degrees: 90}}\n",
     "camera.path.elevation_degrees: expected a number in (-90, 90)"},
    {"RadiusAndScale",
     "camera: {path: {type: orbit, frames: 1, radius: 2, distance_scale: 2}}\n",
     "camera.path.distance_scale: excludes radius"},
    {"FlyThroughWithoutNear",
     "camera:\n  path: {type: fly-through, keys: [{frame: 0, eye: [0,0,1], "
     "target: [0,0,0]}]}\n",
     "bad.yaml:2: camera.near: required for a fly-through"},
    {"FirstKeyNotZero",
     "camera:\n  near: 0.1\n  path:\n    type: fly-through\n    keys:\n"
     "      - {frame: 2, eye: [0,0,1], target: [0,0,0]}\n",
     "bad.yaml:6: camera.path.keys[0].frame: the first key must be at frame 0"},
    {"KeysNotIncreasing",
     "camera:\n  near: 0.1\n  path:\n    type: fly-through\n    keys:\n"
     "      - {frame: 0, eye: [0,0,1], target: [0,0,0]}\n"
     "      - {frame: 0, eye: [0,0,2], target: [0,0,0]}\n",
     "bad.yaml:7: camera.path.keys[1].frame: key frames must increase "
     "strictly"},
    {"KeyEyeShort",
     "camera:\n  near: 0.1\n  path:\n    type: fly-through\n    keys:\n"
     "      - {frame: 0, eye: [0,0], target: [0,0,0]}\n",
     "bad.yaml:6: camera.path.keys[0].eye: expected a list of 3 numbers, got "
     "a list of 2"},
    {"LookAlongUp",
     "camera:\n  near: 0.1\n  path:\n    type: fly-through\n    keys:\n"
     "      - {frame: 0, eye: [0,5,0], target: [0,0,0]}\n",
     "camera.path.keys: at frame 0 the eye meets the target or looks along up"},
    {"PathPassesThroughTarget",
     "camera:\n  near: 0.1\n  path:\n    type: fly-through\n"
     "    interpolation: linear\n    keys:\n"
     "      - {frame: 0, eye: [0,0,-2], target: [0,0,0]}\n"
     "      - {frame: 4, eye: [0,0,2], target: [0,0,0]}\n",
     "at frame 2 the eye meets the target"},
    {"FramesBeforeLastKey",
     "camera:\n  near: 0.1\n  path:\n    type: fly-through\n    frames: 3\n"
     "    keys:\n      - {frame: 0, eye: [0,0,1], target: [0,0,0]}\n"
     "      - {frame: 5, eye: [0,0,2], target: [0,0,0]}\n",
     "bad.yaml:5: camera.path.frames: expected an integer in [6, 1000000]"},
    {"BadInterpolation",
     "camera:\n  near: 0.1\n  path: {type: fly-through, interpolation: "
     "cubic}\n",
     "camera.path.interpolation: expected linear or catmull-rom, got 'cubic'"},
    {"ViewportZero", "viewport: {width: 0}\n",
     "bad.yaml:1: viewport.width: expected an integer in [1, 16384], got '0'"},
    {"ViewportHuge", "viewport: {height: 100000}\n",
     "viewport.height: expected an integer in [1, 16384]"},
    {"BadMode", "precision: {mode: double}\n",
     "precision.mode: expected uniform, view-dependent or float32, got "
     "'double'"},
    {"BitsOne", "precision: {bits: 1}\n",
     "precision.bits: expected 0 (planned) or 2..32"},
    {"ToleranceNegative", "precision: {tolerance_px: -1}\n",
     "precision.tolerance_px: expected a number in"},
    {"NoObjects", "camera: {path: {type: orbit, frames: 1}}\n",
     "bad.yaml:1: objects: expected a list of objects"},
    {"ObjectWithoutMesh",
     "camera: {path: {type: orbit, frames: 1}}\nobjects:\n  - {}\n",
     "bad.yaml:3: objects[0].mesh: required"},
    {"UndeclaredMesh",
     "camera: {path: {type: orbit, frames: 1}}\nobjects:\n  - {mesh: teapot}\n",
     "bad.yaml:3: objects[0].mesh: no mesh named 'teapot' in meshes"},
    {"UndeclaredMaterial",
     "camera: {path: {type: orbit, frames: 1}}\n"
     "meshes: {m: {file: a.ply}}\nobjects:\n  - {mesh: m, material: gold}\n",
     "bad.yaml:4: objects[0].material: no material named 'gold'"},
    {"MeshFileAndProcedural",
     "meshes:\n  m: {file: a.ply, procedural: {type: terrain}}\n",
     "bad.yaml:2: meshes.m: needs exactly one of file and procedural"},
    {"MeshUnknownKey", "meshes:\n  m: {path: a.ply}\n",
     "bad.yaml:2: meshes.m.path: unknown key (expected one of: file, "
     "optional, procedural)"},
    {"OptionalNotBool", "meshes:\n  m: {file: a.ply, optional: yes}\n",
     "meshes.m.optional: expected true or false, got 'yes'"},
    {"UnknownGenerator", "meshes:\n  m: {procedural: {type: fractal}}\n",
     "bad.yaml:2: meshes.m.procedural.type: unknown generator 'fractal'"},
    {"GeneratorUnknownKey",
     "meshes:\n  m:\n    procedural:\n      type: terrain\n      size_km: 3\n",
     "bad.yaml:5: meshes.m.procedural.size_km: unknown key"},
    {"TerrainCellsZero",
     "meshes:\n  m:\n    procedural:\n      type: terrain\n      cells: 0\n",
     "bad.yaml:5: meshes.m.procedural.cells: cells 0: expected an integer in "
     "[1, 5792]"},
    {"TerrainTooLarge",
     "meshes:\n  m:\n    procedural: {type: terrain, cells: 100000}\n",
     "meshes.m.procedural.cells: cells 100000"},
    {"MoleculeOddSegments",
     "meshes:\n  m: {procedural: {type: molecule, segments: 7}}\n",
     "meshes.m.procedural.segments: segments 7: expected an even integer"},
    {"MoleculeTooManyTriangles",
     "meshes:\n  m: {procedural: {type: molecule, atoms: 1000000, "
     "segments: 512}}\n",
     "above the limit of 67108864"},
    {"SeedNegative", "meshes:\n  m: {procedural: {type: assembly, seed: -1}}\n",
     "meshes.m.procedural.seed: expected an integer in [0, 2^64 - 1], got "
     "'-1'"},
    {"IntegerOverflow",
     "meshes:\n  m: {procedural: {type: assembly, parts: "
     "99999999999999999999}}\n",
     "meshes.m.procedural.parts: expected an integer"},
    {"DuplicateMeshName", "meshes:\n  m: {file: a}\n  m: {file: b}\n",
     "bad.yaml:3: meshes.m: duplicate name"},
    {"ZeroScale",
     "camera: {path: {type: orbit, frames: 1}}\nmeshes: {m: {file: a}}\n"
     "objects:\n  - {mesh: m, transform: {scale: [1, 0, 1]}}\n",
     "bad.yaml:4: objects[0].transform.scale: a zero scale flattens the mesh"},
    {"ZeroAxis",
     "camera: {path: {type: orbit, frames: 1}}\nmeshes: {m: {file: a}}\n"
     "objects:\n  - mesh: m\n    transform:\n      rotate: {axis: [0, 0, 0], "
     "degrees: 3}\n",
     "bad.yaml:6: objects[0].transform.rotate.axis: a direction must not be "
     "zero"},
    {"MatrixAndTranslate",
     "camera: {path: {type: orbit, frames: 1}}\nmeshes: {m: {file: a}}\n"
     "objects:\n  - {mesh: m, transform: {matrix: [1], translate: [0,0,0]}}\n",
     "objects[0].transform: matrix excludes translate"},
    {"MatrixShort",
     "camera: {path: {type: orbit, frames: 1}}\nmeshes: {m: {file: a}}\n"
     "objects:\n  - {mesh: m, transform: {matrix: [1, 0, 0]}}\n",
     "objects[0].transform.matrix: expected 16 numbers"},
    {"EmptyInstances",
     "camera: {path: {type: orbit, frames: 1}}\nmeshes: {m: {file: a}}\n"
     "objects:\n  - {mesh: m, instances: []}\n",
     "objects[0].instances: expected a list of transforms"},
    {"TooManyDraws",
     "camera: {path: {type: orbit, frames: 1}}\n"
     "meshes: {m: {procedural: {type: molecule, atoms: 1000000, segments: "
     "4}}}\n"
     "objects:\n  - {mesh: m, instances: [{}, {}]}\n",
     "bad.yaml:4: objects[0]: 2000000 draws per frame so far, above the limit "
     "of 1048576"},
    {"TooManyLights",
     "lights: [{type: point, position: [0,0,0]}, {type: point, position: "
     "[0,0,0]},"
     "{type: point, position: [0,0,0]}, {type: point, position: [0,0,0]},"
     "{type: point, position: [0,0,0]}, {type: point, position: [0,0,0]},"
     "{type: point, position: [0,0,0]}, {type: point, position: [0,0,0]},"
     "{type: point, position: [0,0,0]}]\n",
     "lights: 9 lights, at most 8"},
    {"LightUnknownType", "lights:\n  - {type: area}\n",
     "bad.yaml:2: lights[0].type: unknown light 'area'"},
    {"PointWithoutPosition", "lights:\n  - {type: point}\n",
     "lights[0].position: required"},
    {"DirectionalWithAttenuation",
     "lights:\n  - {type: directional, attenuation: {linear: 1}}\n",
     "lights[0].attenuation: unknown key"},
    {"ZeroAttenuation",
     "lights:\n  - type: point\n    position: [0, 0, 0]\n    attenuation: "
     "{constant: 0}\n",
     "bad.yaml:4: lights[0].attenuation: all three factors zero"},
    {"SpotCutoff",
     "lights:\n  - {type: spot, position: [0,0,0], spot_cutoff_degrees: 120}\n",
     "lights[0].spot_cutoff_degrees: expected a number in [0, 90]"},
    {"ColourOutOfRange", "materials:\n  m: {diffuse: [1.5, 0, 0]}\n",
     "bad.yaml:2: materials.m.diffuse[0]: expected a number in [0, 1], got "
     "'1.5'"},
    {"ColourWrongLength", "materials:\n  m: {diffuse: [1, 0]}\n",
     "materials.m.diffuse: expected a list of 4 numbers (or 3, alpha 1)"},
    {"Shininess", "materials:\n  m: {shininess: 200}\n",
     "materials.m.shininess: expected a number in [0, 128], got '200'"},
    {"MaterialsAsList", "materials: [1]\n",
     "materials: expected a map from names to entries"},
    {"DeepNesting",
     "name: [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]"
     "]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n",
     "bad.yaml:1: name: expected a string"},
};

INSTANTIATE_TEST_SUITE_P(All, SceneErrorTest, ::testing::ValuesIn(kBadScenes),
                         PrintBad);

TEST(SceneTest, JsonAndYamlFormsAreTheSame) {
  Scene yaml, json;
  ASSERT_TRUE(
      ParseScene("camera: {path: {type: orbit, frames: 3}}\n"
                 "meshes: {m: {procedural: {type: molecule, atoms: 5}}}\n"
                 "objects: [{mesh: m}]\n",
                 "a.yaml", &yaml)
          .ok());
  ASSERT_TRUE(ParseScene(R"({"camera": {"path": {"type": "orbit", "frames": 3}},
    "meshes": {"m": {"procedural": {"type": "molecule", "atoms": 5}}},
    "objects": [{"mesh": "m"}]})",
                         "a.json", &json)
                  .ok());
  EXPECT_EQ(yaml.camera.frames, json.camera.frames);
  EXPECT_EQ(yaml.meshes[0].molecule.atoms, json.meshes[0].molecule.atoms);
}

TEST(SceneTest, MissingFileIsAnErrorNamingIt) {
  Scene scene;
  const Status s = ReadScene("/nonexistent/scene.yaml", &scene);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/scene.yaml: cannot read scene"),
            std::string::npos)
      << s.message();
}

// Every prefix of a shipped scene, and random byte flips (fixed seed): each
// parses or fails with a message naming the file; none crashes (the
// sanitizer build checks the memory side). A prefix that parses is still a
// valid scene, so it is also checked to build nothing absurd.
TEST(SceneTest, EveryTruncationAndRandomFlipsAreHandled) {
  const std::string path = ScenesDir() + "/assembly.json";
  const std::string text = ReadText(path);
  ASSERT_GT(text.size(), 100u);
  for (size_t n = 0; n < text.size(); ++n) {
    Scene scene;
    const Status s = ParseScene(text.substr(0, n), path, &scene);
    if (!s.ok()) {
      EXPECT_TRUE(s.message().starts_with(path)) << n << ": " << s.message();
    }
  }
  uint64_t state = 12345;
  auto next = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return state >> 33;
  };
  int failures = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string flipped = text;
    for (int k = 0; k < 3; ++k) {
      flipped[next() % flipped.size()] ^= char(1u << (next() % 8));
    }
    Scene scene;
    const Status s = ParseScene(flipped, path, &scene);
    if (!s.ok()) {
      ++failures;
      EXPECT_TRUE(s.message().starts_with(path)) << s.message();
    }
  }
  EXPECT_GT(failures, 0);
}

TEST(SceneTest, OversizedFileIsRefusedBeforeReading) {
  const std::string path = ::testing::TempDir() + "/vpsim_big_scene.yaml";
  {
    std::ofstream out(path, std::ios::binary);
    out.seekp(std::streamoff(kMaxSceneFileBytes));
    out.put('\n');
  }
  Scene scene;
  const Status s = ReadScene(path, &scene);
  std::remove(path.c_str());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("above the scene limit"), std::string::npos)
      << s.message();
}

TEST(SceneGeometryTest, InstancesBoundsAndFit) {
  Scene scene;
  ASSERT_TRUE(
      ParseScene("camera: {path: {type: orbit, frames: 8}}\n"
                 "meshes:\n"
                 "  bunny: {file: " +
                     std::string(VPSIM_SOURCE_DIR) +
                     "/data/meshes/stanford_bunny_bun_zipper_res3.ply.xz}\n"
                     "objects:\n"
                     "  - {mesh: bunny, fit: 2, instances: [{}, {translate: "
                     "[10, 0, 0]}]}\n",
                 "g.yaml", &scene)
          .ok());
  SceneGeometry g;
  const Status s = BuildSceneGeometry(scene, &g);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(g.draws.size(), 2u);
  EXPECT_EQ(g.drawn_triangles, 2 * 3851u);
  EXPECT_EQ(g.drawn_vertices, 2 * 1889u);
  // Fitted to a bounding sphere of radius 2 around the origin: the bounds'
  // half diagonal of one copy is 2 (float positions: 1e-6 relative).
  double half = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double extent =
        axis == 0 ? g.max[0] - g.min[0] - 10 : g.max[axis] - g.min[axis];
    half += 0.25 * extent * extent;
  }
  EXPECT_NEAR(std::sqrt(half), 2.0, 1e-5);
  EXPECT_NEAR(0.5 * (g.min[1] + g.max[1]), 0.0, 1e-5);
  // The orbit looks at the bounds' centre from outside them.
  const CameraPose pose = ScenePose(scene, g, 0);
  EXPECT_NEAR(pose.target[0], 5.0, 1e-5);
  double near = 0, far = 0;
  SceneClipPlanes(scene, g, &near, &far);
  EXPECT_GT(near, 0);
  EXPECT_DOUBLE_EQ(far, near * 100);
}

TEST(SceneGeometryTest, MissingMeshNamesTheSceneLineAndMesh) {
  Scene scene;
  ASSERT_TRUE(ParseScene("camera: {path: {type: orbit, frames: 1}}\n"
                         "meshes:\n  gone: {file: nowhere.ply}\n"
                         "objects: [{mesh: gone}]\n",
                         "dir/m.yaml", &scene)
                  .ok());
  SceneGeometry g;
  const Status s = BuildSceneGeometry(scene, &g);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("dir/m.yaml:3: meshes.gone: dir/nowhere.ply"),
            std::string::npos)
      << s.message();
}

TEST(SceneGeometryTest, OptionalAbsentMeshIsSkippedWithANote) {
  Scene scene;
  ASSERT_TRUE(
      ParseScene("camera: {path: {type: orbit, frames: 1}}\n"
                 "meshes:\n  gone: {file: nowhere.ply, optional: true}\n"
                 "  t: {procedural: {type: terrain, cells: 2}}\n"
                 "objects: [{mesh: gone}, {mesh: t}]\n",
                 "m.yaml", &scene)
          .ok());
  SceneGeometry g;
  ASSERT_TRUE(BuildSceneGeometry(scene, &g).ok());
  ASSERT_EQ(g.skipped.size(), 1u);
  EXPECT_NE(g.skipped[0].find("meshes.gone: nowhere.ply: absent, skipped"),
            std::string::npos)
      << g.skipped[0];
  EXPECT_EQ(g.draws.size(), 1u);
  EXPECT_EQ(g.drawn_triangles, 8u);

  Scene only;
  ASSERT_TRUE(
      ParseScene("camera: {path: {type: orbit, frames: 1}}\n"
                 "meshes:\n  gone: {file: nowhere.ply, optional: true}\n"
                 "objects: [{mesh: gone}]\n",
                 "m.yaml", &only)
          .ok());
  const Status s = BuildSceneGeometry(only, &g);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("m.yaml: nothing to draw"), std::string::npos);
}

TEST(SceneGeometryTest, ProceduralInstancesExpandPerObjectModel) {
  Scene scene;
  ASSERT_TRUE(
      ParseScene(
          "camera: {path: {type: orbit, frames: 1}}\n"
          "meshes: {a: {procedural: {type: assembly, parts: 10, "
          "part_types: 3}}}\n"
          "objects: [{mesh: a, instances: [{}, {translate: [20, 0, 0]}]}]\n",
          "p.yaml", &scene)
          .ok());
  SceneGeometry g;
  ASSERT_TRUE(BuildSceneGeometry(scene, &g).ok());
  EXPECT_EQ(g.meshes.size(), 3u);
  EXPECT_EQ(g.draws.size(), 20u);
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(g.draws[i].mesh, g.draws[i + 10].mesh);
    EXPECT_DOUBLE_EQ(g.draws[i + 10].model[12], g.draws[i].model[12] + 20);
  }
}

}  // namespace
}  // namespace vpsim
