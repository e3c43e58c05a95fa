// engine::load_gltf: small glTF files written by the tests, each checking one feature or one
// kind of broken input, plus a mutation loop over a complete GLB.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "engine/scene.h"
#include "gltf_test_util.h"

namespace {

using engine::Mesh;
using engine::Scene;
using engine::SceneError;
using gltf_test::BufferStorage;
using gltf_test::GltfBuilder;
using gltf_test::Json;
namespace fs = std::filesystem;

constexpr float kPi = 3.14159265358979f;

// Each test gets its own directory, removed afterwards.
class GltfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    dir_ = fs::temp_directory_path() / ("bokeh_gltf_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path Path(const std::string& file) const { return dir_ / file; }

  fs::path dir_;
};

Scene Load(const fs::path& path) {
  return engine::load_gltf(path.string());
}

// Asserts that loading fails with a SceneError whose message contains every needle.
void ExpectSceneError(const fs::path& path, const std::vector<std::string>& needles) {
  try {
    engine::load_gltf(path.string());
    ADD_FAILURE() << "expected a SceneError loading " << path;
  } catch (const SceneError& e) {
    const std::string message = e.what();
    for (const std::string& needle : needles) {
      EXPECT_NE(message.find(needle), std::string::npos)
          << "message \"" << message << "\" lacks \"" << needle << "\"";
    }
  }
}

void ExpectVec3Near(const glm::vec3& actual, const glm::vec3& expected, float tolerance = 1e-5f) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

// The geometric normal of triangle t as the emitted winding orders it (front = CCW).
glm::vec3 FaceNormal(const Mesh& mesh, std::size_t t) {
  const glm::vec3 a = mesh.positions[mesh.indices[3 * t]];
  const glm::vec3 b = mesh.positions[mesh.indices[3 * t + 1]];
  const glm::vec3 c = mesh.positions[mesh.indices[3 * t + 2]];
  return glm::normalize(glm::cross(b - a, c - a));
}

bool HasWarning(const Scene& scene, const std::string& needle) {
  return std::any_of(scene.warnings.begin(), scene.warnings.end(),
                     [&](const std::string& w) { return w.find(needle) != std::string::npos; });
}

Json Quaternion(float angle, const glm::vec3& axis) {
  const glm::quat q = glm::angleAxis(angle, glm::normalize(axis));
  return Json::Array({q.x, q.y, q.z, q.w});  // glTF order
}

Json Vec3Json(const glm::vec3& v) {
  return Json::Array({v.x, v.y, v.z});
}

// A 1x1 RGBA PNG as a data-URI image.
Json TinyPngImage() {
  return Json::Object({{"uri", "data:image/png;base64," + gltf_test::Base64(gltf_test::EncodePng(
                                                              1, 1, 6, 8, {1, 2, 3, 4}))}});
}

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// A valid one-triangle scene: mesh 0 under node 0 in scene 0.
GltfBuilder TriangleScene() {
  GltfBuilder b;
  b.AddTriangleMesh(kTriangle);
  b.AddNode(Json::Object({{"mesh", 0}}));
  b.AddScene({0});
  return b;
}

// --------------------------------------------------------------------------------------------
// Containers and buffers.

TEST_F(GltfTest, LoadsTriangleWithExternalBuffer) {
  GltfBuilder b = TriangleScene();
  const Scene scene = Load(b.WriteGltf(Path("triangle.gltf")));
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0];
  ASSERT_EQ(mesh.positions.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) ExpectVec3Near(mesh.positions[i], kTriangle[i]);
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
  ASSERT_EQ(mesh.normals.size(), 3u);
  for (const glm::vec3& n : mesh.normals) ExpectVec3Near(n, {0, 0, 1});
  EXPECT_TRUE(mesh.uvs.empty());
  EXPECT_EQ(mesh.material, -1);
  EXPECT_EQ(scene.triangle_count(), 1u);
  EXPECT_FALSE(scene.camera.has_value());
  EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();
}

TEST_F(GltfTest, DataUriAndGlbGiveTheSameMeshAsExternalBuffer) {
  GltfBuilder b = TriangleScene();
  const Scene external = Load(b.WriteGltf(Path("a.gltf")));
  const Scene data_uri = Load(b.WriteGltf(Path("b.gltf"), BufferStorage::kDataUri));
  const Scene glb = Load(b.WriteGlb(Path("c.glb")));
  // The GLB magic decides, whatever the extension says.
  const Scene glb_named_gltf = Load(b.WriteGlb(Path("d.gltf")));
  for (const Scene* scene : {&data_uri, &glb, &glb_named_gltf}) {
    ASSERT_EQ(scene->meshes.size(), 1u);
    EXPECT_EQ(scene->meshes[0].positions, external.meshes[0].positions);
    EXPECT_EQ(scene->meshes[0].indices, external.meshes[0].indices);
  }
}

// --------------------------------------------------------------------------------------------
// Node hierarchy and transforms.

TEST_F(GltfTest, HierarchyTransformsCompose) {
  GltfBuilder b;
  b.AddTriangleMesh(kTriangle);
  // Parent: translate (10,0,0) after rotating 90 degrees about +Z. Child: scale 2, then
  // translate (0,1,0). Vertex v lands at T_p R_p (T_c S_c v).
  b.AddNode(Json::Object({{"translation", Vec3Json({10, 0, 0})},
                          {"rotation", Quaternion(kPi / 2, {0, 0, 1})},
                          {"children", Json::Array({1})}}));
  b.AddNode(Json::Object(
      {{"mesh", 0}, {"translation", Vec3Json({0, 1, 0})}, {"scale", Vec3Json({2, 2, 2})}}));
  b.AddScene({0});
  const Scene scene = Load(b.WriteGltf(Path("hierarchy.gltf")));
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0];
  // (0,0,0) -> (0,1,0) -> (-1,0,0) -> (9,0,0); (1,0,0) -> (2,1,0) -> (-1,2,0) -> (9,2,0);
  // (0,1,0) -> (0,3,0) -> (-3,0,0) -> (7,0,0).
  ExpectVec3Near(mesh.positions[0], {9, 0, 0});
  ExpectVec3Near(mesh.positions[1], {9, 2, 0});
  ExpectVec3Near(mesh.positions[2], {7, 0, 0});
  for (const glm::vec3& n : mesh.normals) ExpectVec3Near(n, {0, 0, 1});
}

TEST_F(GltfTest, MatrixAndTrsGiveTheSamePlacement) {
  const glm::vec3 t(1.5f, -2.0f, 3.0f);
  const glm::quat r = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 2, 3)));
  const glm::vec3 s(2.0f, 0.5f, 3.0f);
  const glm::mat4 m =
      glm::translate(glm::mat4(1), t) * glm::mat4_cast(r) * glm::scale(glm::mat4(1), s);
  std::vector<float> matrix(glm::value_ptr(m), glm::value_ptr(m) + 16);  // column-major

  GltfBuilder b;
  b.AddTriangleMesh(kTriangle);
  b.AddNode(Json::Object({{"mesh", 0}, {"matrix", Json::ArrayOf(matrix)}}));
  b.AddNode(Json::Object({{"mesh", 0},
                          {"translation", Vec3Json(t)},
                          {"rotation", Json::Array({r.x, r.y, r.z, r.w})},
                          {"scale", Vec3Json(s)}}));
  b.AddScene({0, 1});
  const Scene scene = Load(b.WriteGltf(Path("matrix.gltf")));
  ASSERT_EQ(scene.meshes.size(), 2u);  // one mesh per node instance
  for (std::size_t i = 0; i < 3; ++i) {
    const glm::vec3 expected = glm::vec3(m * glm::vec4(kTriangle[i], 1.0f));
    ExpectVec3Near(scene.meshes[0].positions[i], expected, 1e-4f);
    ExpectVec3Near(scene.meshes[1].positions[i], expected, 1e-4f);
  }
}

TEST_F(GltfTest, DeepNodeChainIsWalkedWithoutRecursion) {
  constexpr int kDepth = 20000;
  GltfBuilder b;
  b.AddTriangleMesh(kTriangle);
  for (int i = 0; i < kDepth; ++i) {
    Json node = Json::Object({{"translation", Vec3Json({0.5f, 0, 0})}});
    if (i + 1 < kDepth) {
      node["children"] = Json::Array({i + 1});
    } else {
      node["mesh"] = 0;
    }
    b.AddNode(node);
  }
  b.AddScene({0});
  const Scene scene = Load(b.WriteGltf(Path("chain.gltf")));
  ASSERT_EQ(scene.meshes.size(), 1u);
  ExpectVec3Near(scene.meshes[0].positions[1], {1 + 0.5f * kDepth, 0, 0}, 1e-3f);
}

TEST_F(GltfTest, DefaultSceneIsChosen) {
  GltfBuilder b;
  b.AddTriangleMesh(kTriangle);
  b.AddNode(Json::Object({{"mesh", 0}}));
  b.AddNode(Json::Object(
      {{"mesh", 0}, {"translation", Vec3Json({10, 0, 0})}, {"children", Json::Array({2})}}));
  b.AddNode(Json::Object({{"mesh", 0}, {"translation", Vec3Json({1, 0, 0})}}));
  b.AddScene({0});
  b.AddScene({1});

  b.doc["scene"] = 1;
  Scene scene = Load(b.WriteGltf(Path("scene1.gltf")));
  ASSERT_EQ(scene.meshes.size(), 2u);
  ExpectVec3Near(scene.meshes[0].positions[0], {10, 0, 0});
  ExpectVec3Near(scene.meshes[1].positions[0], {11, 0, 0});

  b.doc.erase("scene");  // no default: scene 0
  scene = Load(b.WriteGltf(Path("scene0.gltf")));
  ASSERT_EQ(scene.meshes.size(), 1u);
  ExpectVec3Near(scene.meshes[0].positions[0], {0, 0, 0});

  b.doc.erase("scenes");  // no scenes: every root node, each child once
  scene = Load(b.WriteGltf(Path("noscene.gltf")));
  ASSERT_EQ(scene.meshes.size(), 3u);
  ExpectVec3Near(scene.meshes[0].positions[0], {0, 0, 0});
  ExpectVec3Near(scene.meshes[1].positions[0], {10, 0, 0});
  ExpectVec3Near(scene.meshes[2].positions[0], {11, 0, 0});
}

TEST_F(GltfTest, NegativeDeterminantReversesWinding) {
  for (const bool with_normals : {true, false}) {
    SCOPED_TRACE(with_normals ? "file normals" : "generated normals");
    GltfBuilder b;
    Json attributes = Json::Object({{"POSITION", b.AddVec3(kTriangle)}});
    if (with_normals) attributes["NORMAL"] = b.AddVec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
    b.AddMesh(Json::Object({{"attributes", attributes}}));
    b.AddNode(Json::Object({{"mesh", 0}, {"scale", Vec3Json({-1, 1, 1})}}));
    b.AddNode(Json::Object({{"mesh", 0}, {"translation", Vec3Json({5, 0, 0})}}));
    b.AddScene({0, 1});
    const Scene scene = Load(b.WriteGltf(Path("mirror.gltf")));
    ASSERT_EQ(scene.meshes.size(), 2u);
    const Mesh& mirrored = scene.meshes[0];
    ExpectVec3Near(mirrored.positions[1], {-1, 0, 0});
    EXPECT_EQ(mirrored.indices, (std::vector<std::uint32_t>{0, 2, 1}));
    // The front face still faces the +Z side, and the normals agree with it.
    ExpectVec3Near(FaceNormal(mirrored, 0), {0, 0, 1});
    for (const glm::vec3& n : mirrored.normals) ExpectVec3Near(n, {0, 0, 1});
    EXPECT_EQ(scene.meshes[1].indices, (std::vector<std::uint32_t>{0, 1, 2}));
  }
}

TEST_F(GltfTest, NormalsUseTheInverseTransposeAndAreRenormalised) {
  GltfBuilder b;
  const glm::vec3 normal = glm::normalize(glm::vec3(1, 1, 0));
  const int positions = b.AddVec3(kTriangle);
  // The third normal is not unit length in the file.
  const int normals = b.AddVec3({normal, normal, glm::vec3(0, 0, 5)});
  b.AddMesh(
      Json::Object({{"attributes", Json::Object({{"POSITION", positions}, {"NORMAL", normals}})}}));
  b.AddNode(Json::Object({{"mesh", 0}, {"scale", Vec3Json({1, 2, 1})}}));
  b.AddScene({0});
  const Scene scene = Load(b.WriteGltf(Path("normals.gltf")));
  const Mesh& mesh = scene.meshes.at(0);
  // Stretching y by 2 tilts a 45-degree normal towards x: inverse transpose diag(1, 1/2, 1).
  ExpectVec3Near(mesh.normals[0], glm::normalize(glm::vec3(1, 0.5f, 0)));
  ExpectVec3Near(mesh.normals[1], glm::normalize(glm::vec3(1, 0.5f, 0)));
  ExpectVec3Near(mesh.normals[2], {0, 0, 1});
}

// --------------------------------------------------------------------------------------------
// Topology and accessor encodings.

TEST_F(GltfTest, EveryIndexComponentType) {
  const std::vector<glm::vec3> quad = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const std::vector<std::uint32_t> expected = {0, 1, 2, 2, 1, 3};
  for (const int type :
       {gltf_test::kUnsignedByte, gltf_test::kUnsignedShort, gltf_test::kUnsignedInt}) {
    SCOPED_TRACE(type);
    GltfBuilder b;
    int indices = -1;
    if (type == gltf_test::kUnsignedByte) {
      indices = b.AddScalars(std::vector<std::uint8_t>(expected.begin(), expected.end()), type);
    } else if (type == gltf_test::kUnsignedShort) {
      indices = b.AddScalars(std::vector<std::uint16_t>(expected.begin(), expected.end()), type);
    } else {
      indices = b.AddScalars(expected, type);
    }
    b.AddTriangleMesh(quad, indices);
    b.AddNode(Json::Object({{"mesh", 0}}));
    b.AddScene({0});
    const Scene scene = Load(b.WriteGltf(Path("indices.gltf")));
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.meshes[0].indices, expected);
    EXPECT_EQ(scene.meshes[0].positions.size(), 4u);
  }
}

TEST_F(GltfTest, StripsAndFansBecomeListsWithConsistentWinding) {
  // A strip and a fan laid out counter-clockwise in the XY plane: every triangle must face +Z.
  const std::vector<glm::vec3> strip = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}};
  const std::vector<glm::vec3> fan = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 1, 0}};
  GltfBuilder b;
  b.AddMesh(
      Json::Object({{"attributes", Json::Object({{"POSITION", b.AddVec3(strip)}})}, {"mode", 5}}));
  b.AddMesh(
      Json::Object({{"attributes", Json::Object({{"POSITION", b.AddVec3(fan)}})}, {"mode", 6}}));
  // An indexed strip: same as mesh 0 through indices.
  const int strip_indices =
      b.AddScalars(std::vector<std::uint16_t>{0, 1, 2, 3, 4}, gltf_test::kUnsignedShort);
  b.AddMesh(Json::Object({{"attributes", Json::Object({{"POSITION", b.AddVec3(strip)}})},
                          {"indices", strip_indices},
                          {"mode", 5}}));
  b.AddNode(Json::Object({{"mesh", 0}}));
  b.AddNode(Json::Object({{"mesh", 1}}));
  b.AddNode(Json::Object({{"mesh", 2}}));
  b.AddScene({0, 1, 2});
  const Scene scene = Load(b.WriteGltf(Path("strips.gltf")));
  ASSERT_EQ(scene.meshes.size(), 3u);
  EXPECT_EQ(scene.meshes[0].indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
  EXPECT_EQ(scene.meshes[1].indices, (std::vector<std::uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
  EXPECT_EQ(scene.meshes[2].indices, scene.meshes[0].indices);
  for (const Mesh& mesh : scene.meshes) {
    for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
      ExpectVec3Near(FaceNormal(mesh, t), {0, 0, 1});
    }
  }
}

TEST_F(GltfTest, InterleavedAttributesHonourByteStrideAndOffsets) {
  struct Vertex {
    float position[3];
    float normal[3];
    float uv[2];
    float padding;  // stride 36, not the 32 bytes the attributes need
  };
  const std::vector<Vertex> vertices = {{{0, 0, 0}, {0, 0, 1}, {0.25f, 0.5f}, 0},
                                        {{2, 0, 0}, {0, 0, 1}, {0.75f, 0.5f}, 0},
                                        {{0, 2, 0}, {0, 1, 0}, {0.25f, 1.0f}, 0}};
  GltfBuilder b;
  b.AddView(std::vector<std::uint8_t>(8, 0xEE));  // pushes the real view off offset 0
  const int view = b.AddView(vertices, sizeof(Vertex));
  const int position = b.AddAccessor(view, gltf_test::kFloat, "VEC3", 3, 0);
  const int normal = b.AddAccessor(view, gltf_test::kFloat, "VEC3", 3, 12);
  const int uv = b.AddAccessor(view, gltf_test::kFloat, "VEC2", 3, 24);
  b.AddMesh(Json::Object(
      {{"attributes",
        Json::Object({{"POSITION", position}, {"NORMAL", normal}, {"TEXCOORD_0", uv}})}}));
  b.AddNode(Json::Object({{"mesh", 0}}));
  b.AddScene({0});
  const Scene scene = Load(b.WriteGltf(Path("interleaved.gltf")));
  const Mesh& mesh = scene.meshes.at(0);
  ASSERT_EQ(mesh.uvs.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ExpectVec3Near(mesh.positions[i], glm::make_vec3(vertices[i].position));
    ExpectVec3Near(mesh.normals[i], glm::make_vec3(vertices[i].normal));
    EXPECT_FLOAT_EQ(mesh.uvs[i].x, vertices[i].uv[0]);
    EXPECT_FLOAT_EQ(mesh.uvs[i].y, vertices[i].uv[1]);
  }
}

TEST_F(GltfTest, NormalizedIntegerTexcoords) {
  GltfBuilder b;
  const int positions = b.AddVec3(kTriangle);
  const int uv8 = b.AddAccessor(b.AddView(std::vector<std::uint8_t>{255, 0, 0, 255, 51, 102}),
                                gltf_test::kUnsignedByte, "VEC2", 3, 0, true);
  const int uv16 =
      b.AddAccessor(b.AddView(std::vector<std::uint16_t>{65535, 0, 0, 65535, 13107, 26214}),
                    gltf_test::kUnsignedShort, "VEC2", 3, 0, true);
  b.AddMesh(
      Json::Object({{"attributes", Json::Object({{"POSITION", positions}, {"TEXCOORD_0", uv8}})}}));
  b.AddMesh(Json::Object(
      {{"attributes", Json::Object({{"POSITION", positions}, {"TEXCOORD_0", uv16}})}}));
  b.AddNode(Json::Object({{"mesh", 0}}));
  b.AddNode(Json::Object({{"mesh", 1}}));
  b.AddScene({0, 1});
  const Scene scene = Load(b.WriteGltf(Path("uv.gltf")));
  ASSERT_EQ(scene.meshes.size(), 2u);
  for (const Mesh& mesh : scene.meshes) {
    ASSERT_EQ(mesh.uvs.size(), 3u);
    EXPECT_FLOAT_EQ(mesh.uvs[0].x, 1.0f);
    EXPECT_FLOAT_EQ(mesh.uvs[0].y, 0.0f);
    EXPECT_FLOAT_EQ(mesh.uvs[1].x, 0.0f);
    EXPECT_FLOAT_EQ(mesh.uvs[1].y, 1.0f);
    EXPECT_NEAR(mesh.uvs[2].x, 0.2f, 1e-6f);
    EXPECT_NEAR(mesh.uvs[2].y, 0.4f, 1e-6f);
  }
}

TEST_F(GltfTest, GeneratedNormalsAreAreaWeightedAndNeverNan) {
  // Triangle A faces +Z with area 0.5; triangle B faces +Y with area 1; they share the edge
  // v0-v1. A plain average would give (0,1,1)/sqrt2 there; area weighting gives (0,2,1)/sqrt5.
  const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -2}};
  GltfBuilder b;
  b.AddTriangleMesh(positions, b.AddScalars(std::vector<std::uint8_t>{0, 1, 2, 0, 1, 3},
                                            gltf_test::kUnsignedByte));
  // A degenerate (collinear) triangle.
  b.AddTriangleMesh({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});
  b.AddNode(Json::Object({{"mesh", 0}}));
  b.AddNode(Json::Object({{"mesh", 1}}));
  b.AddScene({0, 1});
  const Scene scene = Load(b.WriteGltf(Path("generated.gltf")));
  ASSERT_EQ(scene.meshes.size(), 2u);
  const Mesh& mesh = scene.meshes[0];
  const glm::vec3 shared = glm::normalize(glm::vec3(0, 2, 1));
  ExpectVec3Near(mesh.normals[0], shared);
  ExpectVec3Near(mesh.normals[1], shared);
  ExpectVec3Near(mesh.normals[2], {0, 0, 1});
  ExpectVec3Near(mesh.normals[3], {0, 1, 0});
  for (const glm::vec3& n : scene.meshes[1].normals) {
    EXPECT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
    EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  }
}

TEST_F(GltfTest, SparseAccessorsOverrideTheirBase) {
  GltfBuilder b;
  const int base = b.AddVec3(kTriangle);
  const int sparse_indices = b.AddView(std::vector<std::uint16_t>{2, 0});
  const int sparse_values = b.AddView(std::vector<glm::vec3>{{0, 5, 0}});
  b.doc["accessors"][base]["sparse"] =
      Json::Object({{"count", 1},
                    {"indices", Json::Object({{"bufferView", sparse_indices},
                                              {"componentType", gltf_test::kUnsignedShort}})},
                    {"values", Json::Object({{"bufferView", sparse_values}})}});
  // A zero-based accessor (no bufferView) with two entries set.
  const int zero_based = b.AddAccessor(-1, gltf_test::kFloat, "VEC3", 3);
  const int values = b.AddView(std::vector<glm::vec3>{{3, 0, 0}, {0, 3, 0}});
  const int indices = b.AddView(std::vector<std::uint8_t>{1, 2, 0, 0});
  b.doc["accessors"][zero_based]["sparse"] = Json::Object(
      {{"count", 2},
       {"indices",
        Json::Object({{"bufferView", indices}, {"componentType", gltf_test::kUnsignedByte}})},
       {"values", Json::Object({{"bufferView", values}})}});
  b.AddMesh(Json::Object({{"attributes", Json::Object({{"POSITION", base}})}}));
  b.AddMesh(Json::Object({{"attributes", Json::Object({{"POSITION", zero_based}})}}));
  b.AddNode(Json::Object({{"mesh", 0}}));
  b.AddNode(Json::Object({{"mesh", 1}}));
  b.AddScene({0, 1});
  const Scene scene = Load(b.WriteGltf(Path("sparse.gltf")));
  ASSERT_EQ(scene.meshes.size(), 2u);
  ExpectVec3Near(scene.meshes[0].positions[0], {0, 0, 0});
  ExpectVec3Near(scene.meshes[0].positions[1], {1, 0, 0});
  ExpectVec3Near(scene.meshes[0].positions[2], {0, 5, 0});
  ExpectVec3Near(scene.meshes[1].positions[0], {0, 0, 0});
  ExpectVec3Near(scene.meshes[1].positions[1], {3, 0, 0});
  ExpectVec3Near(scene.meshes[1].positions[2], {0, 3, 0});
}

TEST_F(GltfTest, TrianglesWithNonFinitePositionsAreDropped) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  GltfBuilder b;
  b.AddTriangleMesh({{0, 0, 0},
                     {1, 0, 0},
                     {0, 1, 0},  // kept
                     {5, 5, 5},
                     {nan, 0, 0},
                     {6, 5, 5},  // dropped
                     {0, 0, 1},
                     {1, 0, 1},
                     {0, inf, 1}});  // dropped
  b.AddNode(Json::Object({{"mesh", 0}}));
  b.AddScene({0});
  const Scene scene = Load(b.WriteGltf(Path("nan.gltf")));
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0];
  EXPECT_EQ(mesh.indices.size(), 3u);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (const glm::vec3& p : mesh.positions) EXPECT_TRUE(std::isfinite(p.x + p.y + p.z));
  for (std::uint32_t i : mesh.indices) EXPECT_LT(i, mesh.positions.size());
  ExpectVec3Near(mesh.positions[mesh.indices[1]], {1, 0, 0});
  EXPECT_TRUE(HasWarning(scene, "NaN"));
}

// --------------------------------------------------------------------------------------------
// Materials, textures, images.

TEST_F(GltfTest, MaterialFields) {
  GltfBuilder b = TriangleScene();
  b.doc["extensionsUsed"] = Json::Array({"KHR_materials_emissive_strength"});
  b.doc["materials"] = Json::Array(
      {Json::Object({{"name", "lamp"},
                     {"pbrMetallicRoughness",
                      Json::Object({{"baseColorFactor", Json::Array({0.5, 0.25, 1.0, 0.75})}})},
                     {"emissiveFactor", Json::Array({1.0, 0.5, 0.25})},
                     {"extensions", Json::Object({{"KHR_materials_emissive_strength",
                                                   Json::Object({{"emissiveStrength", 4.0}})}})},
                     {"alphaMode", "MASK"},
                     {"alphaCutoff", 0.3},
                     {"doubleSided", true}}),
       Json::Object({{"alphaMode", "BLEND"}}), Json::Object()});
  b.doc["meshes"][0]["primitives"][0]["material"] = 0;
  const Scene scene = Load(b.WriteGltf(Path("materials.gltf")));
  ASSERT_EQ(scene.materials.size(), 3u);
  const engine::Material& lamp = scene.materials[0];
  EXPECT_EQ(lamp.name, "lamp");
  EXPECT_EQ(lamp.base_color, glm::vec4(0.5f, 0.25f, 1.0f, 0.75f));
  EXPECT_EQ(lamp.emissive, glm::vec3(4.0f, 2.0f, 1.0f));
  EXPECT_EQ(lamp.alpha_mode, engine::AlphaMode::Mask);
  EXPECT_FLOAT_EQ(lamp.alpha_cutoff, 0.3f);
  EXPECT_TRUE(lamp.double_sided);
  EXPECT_EQ(lamp.base_color_texture.texture, -1);
  EXPECT_EQ(scene.materials[1].alpha_mode, engine::AlphaMode::Blend);
  const engine::Material& plain = scene.materials[2];
  EXPECT_EQ(plain.base_color, glm::vec4(1.0f));
  EXPECT_EQ(plain.emissive, glm::vec3(0.0f));
  EXPECT_EQ(plain.alpha_mode, engine::AlphaMode::Opaque);
  EXPECT_FLOAT_EQ(plain.alpha_cutoff, 0.5f);
  EXPECT_FALSE(plain.double_sided);
  EXPECT_EQ(scene.meshes.at(0).material, 0);
  EXPECT_TRUE(HasWarning(scene, "BLEND"));
  EXPECT_EQ(scene.warnings.size(), 1u) << "emissive strength is supported, no warning for it";
}

TEST_F(GltfTest, SamplersMapToEngineSamplers) {
  GltfBuilder b = TriangleScene();
  b.doc["images"] = Json::Array({TinyPngImage()});
  b.doc["samplers"] = Json::Array({
      Json::Object({{"wrapS", 33071}, {"wrapT", 33648}, {"magFilter", 9728}, {"minFilter", 9984}}),
      Json::Object({{"magFilter", 9729}, {"minFilter", 9729}}), Json::Object({{"minFilter", 9728}}),
      Json::Object({{"minFilter", 9985}, {"wrapS", 10497}}), Json::Object({{"minFilter", 9986}}),
      Json::Object({{"minFilter", 9987}}), Json::Object(),
      Json::Object({{"wrapS", 1234}, {"minFilter", 42}}),  // not glTF values: defaults, warned
  });
  Json textures = Json::Array();
  for (int i = 0; i < 8; ++i) textures.push_back(Json::Object({{"source", 0}, {"sampler", i}}));
  textures.push_back(Json::Object({{"source", 0}}));  // no sampler: defaults
  b.doc["textures"] = textures;
  const Scene scene = Load(b.WriteGltf(Path("samplers.gltf")));
  ASSERT_EQ(scene.textures.size(), 9u);
  struct Expected {
    engine::Wrap s, t;
    bool mag_linear, min_linear, mipmaps;
  };
  using engine::Wrap;
  const Expected expected[] = {
      {Wrap::ClampToEdge, Wrap::MirroredRepeat, false, false, true},
      {Wrap::Repeat, Wrap::Repeat, true, true, false},
      {Wrap::Repeat, Wrap::Repeat, true, false, false},
      {Wrap::Repeat, Wrap::Repeat, true, true, true},
      {Wrap::Repeat, Wrap::Repeat, true, false, true},
      {Wrap::Repeat, Wrap::Repeat, true, true, true},
      {Wrap::Repeat, Wrap::Repeat, true, true, true},
      {Wrap::Repeat, Wrap::Repeat, true, true, true},
      {Wrap::Repeat, Wrap::Repeat, true, true, true},
  };
  for (std::size_t i = 0; i < 9; ++i) {
    SCOPED_TRACE(i);
    const engine::Texture& texture = scene.textures[i];
    EXPECT_EQ(texture.image, 0);
    EXPECT_EQ(texture.sampler.wrap_s, expected[i].s);
    EXPECT_EQ(texture.sampler.wrap_t, expected[i].t);
    EXPECT_EQ(texture.sampler.mag_linear, expected[i].mag_linear);
    EXPECT_EQ(texture.sampler.min_linear, expected[i].min_linear);
    EXPECT_EQ(texture.sampler.mipmaps, expected[i].mipmaps);
  }
  EXPECT_TRUE(HasWarning(scene, "invalid wrap mode"));
  EXPECT_TRUE(HasWarning(scene, "invalid minFilter"));
}

TEST_F(GltfTest, MaterialTextureSlots) {
  GltfBuilder b = TriangleScene();
  b.doc["images"] = Json::Array({TinyPngImage()});
  // Texture 1 has no source (only an extension could supply one): it is dropped, so Scene
  // texture 1 is glTF texture 2.
  b.doc["textures"] =
      Json::Array({Json::Object({{"source", 0}}), Json::Object(), Json::Object({{"source", 0}})});
  b.doc["materials"] = Json::Array({
      Json::Object({{"pbrMetallicRoughness",
                     Json::Object({{"baseColorTexture", Json::Object({{"index", 2}})},
                                   {"metallicRoughnessTexture", Json::Object({{"index", 0}})}})},
                    {"emissiveTexture", Json::Object({{"index", 0}, {"texCoord", 1}})},
                    {"normalTexture", Json::Object({{"index", 0}})}}),
      Json::Object({{"emissiveTexture", Json::Object({{"index", 1}})}}),
  });
  const Scene scene = Load(b.WriteGltf(Path("slots.gltf")));
  ASSERT_EQ(scene.materials.size(), 2u);
  ASSERT_EQ(scene.textures.size(), 2u);
  EXPECT_EQ(scene.materials[0].base_color_texture.texture, 1);
  EXPECT_EQ(scene.materials[0].emissive_texture.texture, 0);
  EXPECT_EQ(scene.materials[1].emissive_texture.texture, -1);
  EXPECT_TRUE(HasWarning(scene, "without an image source"));
  EXPECT_TRUE(HasWarning(scene, "texCoord"));
  EXPECT_TRUE(HasWarning(scene, "metallicRoughnessTexture"));
  EXPECT_TRUE(HasWarning(scene, "normalTexture"));
}

TEST_F(GltfTest, ImagesDecodeToRgba8) {
  GltfBuilder b = TriangleScene();
  // Image 0: RGBA8 PNG stored in a buffer view (the GLB way).
  const std::vector<std::uint8_t> rgba_png = gltf_test::EncodePng(
      2, 2, 6, 8, {255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 10, 20, 30, 40});
  const int view = b.AddView(rgba_png);
  // Image 1: RGB8 PNG in a data URI (alpha becomes 255).
  const std::vector<std::uint8_t> rgb_png = gltf_test::EncodePng(1, 2, 2, 8, {1, 2, 3, 4, 5, 6});
  // Image 2: 16-bit grey + alpha PNG in an external file (multiples of 257 map exactly).
  gltf_test::WriteFile(Path("grey16.png"),
                       gltf_test::EncodePng(2, 1, 4, 16, {257 * 10, 65535, 0, 257 * 200}));
  // Image 3: 8-bit grey.
  gltf_test::WriteFile(Path("grey8.png"), gltf_test::EncodePng(1, 1, 0, 8, {77}));
  b.doc["images"] = Json::Array({
      Json::Object({{"bufferView", view}, {"mimeType", "image/png"}, {"name", "rgba"}}),
      Json::Object({{"uri", "data:image/png;base64," + gltf_test::Base64(rgb_png)}}),
      Json::Object({{"uri", "grey16.png"}}),
      Json::Object({{"uri", "grey8.png"}}),
  });
  for (const bool glb : {false, true}) {
    SCOPED_TRACE(glb ? "glb" : "gltf");
    const Scene scene =
        Load(glb ? b.WriteGlb(Path("images.glb")) : b.WriteGltf(Path("images.gltf")));
    ASSERT_EQ(scene.images.size(), 4u);
    const engine::Image& rgba = scene.images[0];
    EXPECT_EQ(rgba.width, 2);
    EXPECT_EQ(rgba.height, 2);
    EXPECT_EQ(rgba.name, "rgba");
    EXPECT_EQ(rgba.rgba, (std::vector<std::uint8_t>{255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0,
                                                    10, 20, 30, 40}));
    EXPECT_EQ(scene.images[1].width, 1);
    EXPECT_EQ(scene.images[1].height, 2);
    EXPECT_EQ(scene.images[1].rgba, (std::vector<std::uint8_t>{1, 2, 3, 255, 4, 5, 6, 255}));
    EXPECT_EQ(scene.images[2].rgba, (std::vector<std::uint8_t>{10, 10, 10, 255, 0, 0, 0, 200}));
    EXPECT_EQ(scene.images[2].name, "grey16.png");
    EXPECT_EQ(scene.images[3].rgba, (std::vector<std::uint8_t>{77, 77, 77, 255}));
  }
}

// --------------------------------------------------------------------------------------------
// Cameras and lights.

TEST_F(GltfTest, CameraIsPlacedInWorldSpace) {
  GltfBuilder b = TriangleScene();
  b.doc["cameras"] = Json::Array({
      Json::Object({{"type", "orthographic"},
                    {"orthographic",
                     Json::Object({{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}})}}),
      Json::Object(
          {{"type", "perspective"},
           {"name", "eye"},
           {"perspective",
            Json::Object({{"yfov", 0.7}, {"znear", 0.1}, {"aspectRatio", 1.5}, {"zfar", 100}})}}),
      Json::Object({{"type", "perspective"},
                    {"perspective", Json::Object({{"yfov", 0.5}, {"znear", 0.2}})}}),
  });
  // Parent: translate (1,2,3), scale 2. Child: translate (0,0,5), turn 90 degrees about +Y.
  const int ortho = b.AddNode(Json::Object({{"camera", 0}}));
  const int eye = b.AddNode(Json::Object({{"camera", 1},
                                          {"translation", Vec3Json({0, 0, 5})},
                                          {"rotation", Quaternion(kPi / 2, {0, 1, 0})}}));
  const int parent = b.AddNode(Json::Object({{"translation", Vec3Json({1, 2, 3})},
                                             {"scale", Vec3Json({2, 2, 2})},
                                             {"children", Json::Array({eye})}}));
  const int other = b.AddNode(Json::Object({{"camera", 2}}));
  b.doc["scenes"][0]["nodes"] = Json::Array({0, ortho, parent, other});
  Scene scene = Load(b.WriteGltf(Path("camera.gltf")));
  ASSERT_TRUE(scene.camera.has_value());
  const engine::Camera& camera = *scene.camera;
  EXPECT_EQ(camera.name, "eye");
  ExpectVec3Near(camera.position, {1, 2, 13});
  ExpectVec3Near(camera.forward, {-1, 0, 0});
  ExpectVec3Near(camera.up, {0, 1, 0});
  EXPECT_FLOAT_EQ(camera.yfov, 0.7f);
  EXPECT_FLOAT_EQ(camera.znear, 0.1f);
  EXPECT_FLOAT_EQ(camera.aspect, 1.5f);
  EXPECT_FLOAT_EQ(camera.zfar, 100.0f);
  EXPECT_TRUE(HasWarning(scene, "orthographic"));

  // Without the first perspective camera, the next one is found; its optional fields default.
  b.doc["scenes"][0]["nodes"] = Json::Array({0, other});
  scene = Load(b.WriteGltf(Path("camera2.gltf")));
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_FLOAT_EQ(scene.camera->aspect, 0.0f);
  EXPECT_TRUE(std::isinf(scene.camera->zfar));
  ExpectVec3Near(scene.camera->forward, {0, 0, -1});
}

TEST_F(GltfTest, CameraAxesAreOrthonormalisedUnderShear) {
  GltfBuilder b = TriangleScene();
  b.doc["cameras"] = Json::Array({Json::Object(
      {{"type", "perspective"}, {"perspective", Json::Object({{"yfov", 0.7}, {"znear", 0.1}})}})});
  // A non-uniform parent scale of a rotated child shears the child's axes.
  const int child =
      b.AddNode(Json::Object({{"camera", 0}, {"rotation", Quaternion(0.5f, {1, 0, 0})}}));
  const int parent =
      b.AddNode(Json::Object({{"scale", Vec3Json({1, 3, 1})}, {"children", Json::Array({child})}}));
  b.doc["scenes"][0]["nodes"] = Json::Array({parent});
  const Scene scene = Load(b.WriteGltf(Path("shear.gltf")));
  ASSERT_TRUE(scene.camera.has_value());
  const glm::mat3 world = glm::mat3(glm::scale(glm::mat4(1), {1, 3, 1})) *
                          glm::mat3_cast(glm::angleAxis(0.5f, glm::vec3(1, 0, 0)));
  ExpectVec3Near(scene.camera->forward, glm::normalize(-world[2]));
  EXPECT_NEAR(glm::length(scene.camera->up), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(scene.camera->up, scene.camera->forward), 0.0f, 1e-5f);
  EXPECT_GT(glm::dot(scene.camera->up, world[1]), 0.0f);
}

TEST_F(GltfTest, PunctualLightsArePlacedInWorldSpace) {
  GltfBuilder b = TriangleScene();
  b.doc["extensionsUsed"] = Json::Array({"KHR_lights_punctual"});
  b.doc["extensions"] = Json::Object(
      {{"KHR_lights_punctual",
        Json::Object(
            {{"lights", Json::Array({
                            Json::Object({{"type", "directional"},
                                          {"name", "sun"},
                                          {"color", Json::Array({1.0, 0.5, 0.25})},
                                          {"intensity", 3.0}}),
                            Json::Object({{"type", "point"}, {"intensity", 20.0}, {"range", 10.0}}),
                            Json::Object({{"type", "spot"},
                                          {"spot", Json::Object({{"innerConeAngle", 0.2},
                                                                 {"outerConeAngle", 0.6}})}}),
                        })}})}});
  const auto light_ext = [](int light) {
    return Json::Object({{"KHR_lights_punctual", Json::Object({{"light", light}})}});
  };
  const Json down = Quaternion(-kPi / 2, {1, 0, 0});  // -Z turns to -Y
  const int sun = b.AddNode(Json::Object({{"extensions", light_ext(0)}, {"rotation", down}}));
  const int bulb = b.AddNode(Json::Object(
      {{"name", "bulb"}, {"extensions", light_ext(1)}, {"translation", Vec3Json({1, 2, 3})}}));
  const int holder = b.AddNode(
      Json::Object({{"translation", Vec3Json({10, 0, 0})}, {"children", Json::Array({bulb})}}));
  const int spot = b.AddNode(Json::Object(
      {{"extensions", light_ext(2)}, {"translation", Vec3Json({0, 5, 0})}, {"rotation", down}}));
  b.doc["scenes"][0]["nodes"] = Json::Array({0, sun, holder, spot});
  const Scene scene = Load(b.WriteGltf(Path("lights.gltf")));
  ASSERT_EQ(scene.lights.size(), 3u);
  const engine::Light& l0 = scene.lights[0];
  EXPECT_EQ(l0.type, engine::LightType::Directional);
  EXPECT_EQ(l0.name, "sun");
  EXPECT_EQ(l0.color, glm::vec3(1.0f, 0.5f, 0.25f));
  EXPECT_FLOAT_EQ(l0.intensity, 3.0f);
  ExpectVec3Near(l0.direction, {0, -1, 0});
  const engine::Light& l1 = scene.lights[1];
  EXPECT_EQ(l1.type, engine::LightType::Point);
  EXPECT_EQ(l1.name, "bulb");  // the light has no name: the node's
  EXPECT_EQ(l1.color, glm::vec3(1.0f));
  EXPECT_FLOAT_EQ(l1.intensity, 20.0f);
  EXPECT_FLOAT_EQ(l1.range, 10.0f);
  ExpectVec3Near(l1.position, {11, 2, 3});
  const engine::Light& l2 = scene.lights[2];
  EXPECT_EQ(l2.type, engine::LightType::Spot);
  EXPECT_FLOAT_EQ(l2.inner_cone, 0.2f);
  EXPECT_FLOAT_EQ(l2.outer_cone, 0.6f);
  EXPECT_FLOAT_EQ(l2.range, 0.0f);
  ExpectVec3Near(l2.position, {0, 5, 0});
  ExpectVec3Near(l2.direction, {0, -1, 0});
  EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();
}

// --------------------------------------------------------------------------------------------
// What is not modelled: one warning per feature, never an error.

TEST_F(GltfTest, UnmodelledFeaturesWarnOncePerFeature) {
  GltfBuilder b = TriangleScene();
  const int colours = b.AddVec3({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  b.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = colours;
  b.doc["meshes"][0]["primitives"][0]["targets"] =
      Json::Array({Json::Object({{"POSITION", colours}})});
  const int points =
      b.AddMesh(Json::Object({{"attributes", Json::Object({{"POSITION", 0}})}, {"mode", 0}}));
  const int lines =
      b.AddMesh(Json::Object({{"attributes", Json::Object({{"POSITION", 0}})}, {"mode", 1}}));
  b.AddNode(Json::Object({{"mesh", points}}));
  b.AddNode(Json::Object({{"mesh", lines}, {"skin", 0}}));
  b.AddNode(Json::Object({{"mesh", 0}, {"skin", 0}}));
  b.doc["scenes"][0]["nodes"] = Json::Array({0, 1, 2, 3});
  b.doc["skins"] = Json::Array({Json::Object({{"joints", Json::Array({0})}})});
  b.doc["animations"] = Json::Array({Json::Object(
      {{"channels",
        Json::Array({Json::Object(
            {{"sampler", 0}, {"target", Json::Object({{"node", 0}, {"path", "translation"}})}})})},
       {"samplers", Json::Array({Json::Object({{"input", 0}, {"output", 0}})})}})});
  b.doc["extensionsUsed"] = Json::Array({"KHR_texture_transform", "KHR_materials_clearcoat"});
  const Scene scene = Load(b.WriteGltf(Path("unmodelled.gltf")));
  EXPECT_EQ(scene.meshes.size(), 2u);  // the two triangle instances; points and lines skipped
  for (const char* feature : {"skin", "animation", "KHR_texture_transform",
                              "KHR_materials_clearcoat", "point and line", "COLOR_", "morph"}) {
    const auto count =
        std::count_if(scene.warnings.begin(), scene.warnings.end(),
                      [&](const std::string& w) { return w.find(feature) != std::string::npos; });
    EXPECT_EQ(count, 1) << feature;
  }
  const std::set<std::string> distinct(scene.warnings.begin(), scene.warnings.end());
  EXPECT_EQ(distinct.size(), scene.warnings.size());
}

TEST_F(GltfTest, RequiredExtensions) {
  GltfBuilder b = TriangleScene();
  b.doc["extensionsUsed"] = Json::Array({"KHR_materials_clearcoat", "KHR_lights_punctual"});
  b.doc["extensionsRequired"] = Json::Array({"KHR_materials_clearcoat", "KHR_lights_punctual"});
  const Scene scene = Load(b.WriteGltf(Path("shading.gltf")));
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("KHR_materials_clearcoat"), std::string::npos);

  // Geometry compression cannot be ignored.
  b.doc["extensionsUsed"] = Json::Array({"KHR_draco_mesh_compression"});
  b.doc["extensionsRequired"] = Json::Array({"KHR_draco_mesh_compression"});
  ExpectSceneError(b.WriteGltf(Path("draco.gltf")),
                   {"extensionsRequired", "KHR_draco_mesh_compression"});
}

// --------------------------------------------------------------------------------------------
// Broken files: a SceneError naming the problem.

TEST_F(GltfTest, MissingOrEmptyFile) {
  ExpectSceneError(Path("nothing.gltf"), {"nothing.gltf", "not found"});
  gltf_test::WriteFile(Path("empty.gltf"), std::string());
  ExpectSceneError(Path("empty.gltf"), {"empty"});
  gltf_test::WriteFile(Path("text.glb"), std::string("{\"asset\":{\"version\":\"2.0\"}}"));
  ExpectSceneError(Path("text.glb"), {"magic"});
}

TEST_F(GltfTest, BadJson) {
  GltfBuilder b = TriangleScene();
  const std::string text = b.doc.Dump();
  gltf_test::WriteFile(Path("truncated.gltf"), text.substr(0, text.size() / 2));
  ExpectSceneError(Path("truncated.gltf"), {"truncated JSON"});
  gltf_test::WriteFile(Path("garbage.gltf"), std::string("{\"asset\":{\"version\":\"2.0\"}]}"));
  ExpectSceneError(Path("garbage.gltf"), {"parse error"});
  gltf_test::WriteFile(Path("noasset.gltf"), std::string("{\"nodes\":[]}"));
  ExpectSceneError(Path("noasset.gltf"), {"asset"});
  // A deeply nested extras value would otherwise recurse inside tinygltf.
  std::string deep = "{\"asset\":{\"version\":\"2.0\"},\"extras\":";
  deep += std::string(100000, '[') + std::string(100000, ']') + "}";
  gltf_test::WriteFile(Path("deep.gltf"), deep);
  ExpectSceneError(Path("deep.gltf"), {"nests deeper"});
}

TEST_F(GltfTest, TruncatedOrMalformedGlb) {
  const std::vector<std::uint8_t> glb = TriangleScene().Glb();
  for (const std::size_t length :
       {std::size_t{3}, std::size_t{11}, std::size_t{19}, glb.size() / 2, glb.size() - 1}) {
    SCOPED_TRACE(length);
    gltf_test::WriteFile(Path("cut.glb"), glb.data(), length);
    ExpectSceneError(Path("cut.glb"), {"truncated GLB"});
  }
  std::vector<std::uint8_t> bad = glb;
  bad[4] = 1;  // version 1
  gltf_test::WriteFile(Path("v1.glb"), bad);
  ExpectSceneError(Path("v1.glb"), {"version 1"});
  // A BIN chunk that claims 8 more bytes than the file holds (tinygltf's own check misses it).
  bad = glb;
  const std::size_t json_length = bad[12] | bad[13] << 8;
  const std::size_t bin_header = 20 + json_length;
  bad[bin_header] = static_cast<std::uint8_t>(bad[bin_header] + 8);
  gltf_test::WriteFile(Path("bin.glb"), bad);
  ExpectSceneError(Path("bin.glb"), {"BIN chunk"});
}

TEST_F(GltfTest, MissingOrShortBufferFile) {
  GltfBuilder b = TriangleScene();
  b.WriteGltf(Path("nobin.gltf"));
  fs::remove(Path("nobin.bin"));
  ExpectSceneError(Path("nobin.gltf"), {"nobin.bin", "not found"});
  b.WriteGltf(Path("short.gltf"));
  fs::resize_file(Path("short.bin"), 20);
  ExpectSceneError(Path("short.gltf"), {"short.bin", "mismatch"});
}

TEST_F(GltfTest, MissingOrCorruptImage) {
  GltfBuilder b = TriangleScene();
  b.doc["images"] = Json::Array({Json::Object({{"uri", "absent.png"}})});
  ExpectSceneError(b.WriteGltf(Path("noimage.gltf")), {"image 0", "absent.png", "not found"});
  gltf_test::WriteFile(Path("corrupt.png"), std::string("\x89PNG\r\n\x1a\n not really a png"));
  b.doc["images"] = Json::Array({Json::Object({{"uri", "corrupt.png"}})});
  ExpectSceneError(b.WriteGltf(Path("badimage.gltf")), {"image 0", "decode"});
}

TEST_F(GltfTest, IndexOutOfVertexRange) {
  GltfBuilder b;
  b.AddTriangleMesh(kTriangle,
                    b.AddScalars(std::vector<std::uint16_t>{0, 1, 7}, gltf_test::kUnsignedShort));
  b.doc["meshes"][0]["name"] = "wall";
  b.AddNode(Json::Object({{"mesh", 0}}));
  b.AddScene({0});
  ExpectSceneError(b.WriteGltf(Path("index.gltf")),
                   {"accessor 0", "indices of mesh 0 ('wall') primitive 0", "index 7",
                    "out of range of the 3 vertices"});
}

TEST_F(GltfTest, AccessorAndBufferViewRanges) {
  {
    GltfBuilder b = TriangleScene();
    b.doc["accessors"][0]["count"] = 4;
    ExpectSceneError(
        b.WriteGltf(Path("count.gltf")),
        {"accessor 0 (POSITION of mesh 0 primitive 0)", "= 48 exceeds buffer view 0 length 36"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["accessors"][0]["byteOffset"] = 4;
    ExpectSceneError(b.WriteGltf(Path("offset.gltf")), {"accessor 0", "exceeds buffer view 0"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["bufferViews"][0]["byteLength"] = 40;
    b.doc["buffers"] = Json::Array({Json::Object(
        {{"byteLength", 36},
         {"uri", "data:application/octet-stream;base64," + gltf_test::Base64(b.bin)}})});
    ExpectSceneError(b.WriteGltf(Path("view.gltf")),
                     {"buffer view 0", "exceeds buffer 0 length 36"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["bufferViews"][0]["byteStride"] = 8;
    ExpectSceneError(b.WriteGltf(Path("stride.gltf")), {"byteStride 8", "smaller"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["accessors"][0]["bufferView"] = 5;
    ExpectSceneError(b.WriteGltf(Path("noview.gltf")), {"buffer view 5", "out of range"});
  }
}

TEST_F(GltfTest, AbsurdCounts) {
  for (const char* count : {"2147483648", "18446744073709551615"}) {
    SCOPED_TRACE(count);
    GltfBuilder b = TriangleScene();
    b.doc["accessors"][0]["count"] = Json::Raw(count);
    ExpectSceneError(b.WriteGltf(Path("huge.gltf")), {"accessor 0", "absurd"});
  }
  // Just under the cap, but the view cannot hold it.
  GltfBuilder b = TriangleScene();
  b.doc["accessors"][0]["count"] = 1 << 26;
  ExpectSceneError(b.WriteGltf(Path("big.gltf")), {"accessor 0", "exceeds buffer view"});
}

TEST_F(GltfTest, WrongAccessorTypes) {
  {
    GltfBuilder b = TriangleScene();
    b.doc["accessors"][0]["type"] = "VEC2";
    ExpectSceneError(b.WriteGltf(Path("type.gltf")), {"POSITION", "type VEC2, expected VEC3"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["accessors"][0]["componentType"] = gltf_test::kUnsignedShort;
    ExpectSceneError(b.WriteGltf(Path("component.gltf")),
                     {"POSITION", "component type unsigned short"});
  }
  {
    GltfBuilder b;
    b.AddTriangleMesh(kTriangle, b.AddAccessor(b.AddView(std::vector<float>{0, 1, 2}),
                                               gltf_test::kFloat, "SCALAR", 3));
    b.AddNode(Json::Object({{"mesh", 0}}));
    b.AddScene({0});
    ExpectSceneError(b.WriteGltf(Path("floatindex.gltf")), {"indices", "component type float"});
  }
  {
    GltfBuilder b = TriangleScene();
    const int uv = b.AddAccessor(b.AddView(std::vector<std::uint8_t>{0, 0, 1, 0, 0, 1}),
                                 gltf_test::kUnsignedByte, "VEC2", 3);
    b.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = uv;
    ExpectSceneError(b.WriteGltf(Path("uvbyte.gltf")), {"TEXCOORD_0", "normalized"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = b.AddVec3({{0, 0, 1}, {0, 0, 1}});
    ExpectSceneError(b.WriteGltf(Path("normalcount.gltf")),
                     {"NORMAL", "count 2 differs from the POSITION count 3"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["meshes"][0]["primitives"][0]["mode"] = 9;
    ExpectSceneError(b.WriteGltf(Path("mode.gltf")), {"mode 9"});
  }
}

TEST_F(GltfTest, BadNodeGraphs) {
  {
    // A loop of two nodes, not even reachable from the scene.
    GltfBuilder b = TriangleScene();
    b.AddNode(Json::Object({{"children", Json::Array({2})}}));
    b.AddNode(Json::Object({{"children", Json::Array({1})}}));
    ExpectSceneError(b.WriteGltf(Path("cycle.gltf")), {"cycle"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["nodes"][0]["children"] = Json::Array({0});
    ExpectSceneError(b.WriteGltf(Path("self.gltf")), {"node 0", "cycle"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["nodes"][0]["children"] = Json::Array({1, 1});
    b.AddNode(Json::Object());
    ExpectSceneError(b.WriteGltf(Path("twice.gltf")), {"node 1", "more than one parent"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["nodes"][0]["children"] = Json::Array({42});
    ExpectSceneError(b.WriteGltf(Path("child.gltf")), {"child node 42", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["scenes"][0]["nodes"] = Json::Array({3});
    ExpectSceneError(b.WriteGltf(Path("root.gltf")), {"scene 0", "node 3", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["scene"] = 2;
    ExpectSceneError(b.WriteGltf(Path("scene.gltf")), {"default scene 2", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["nodes"][0]["mesh"] = 9;
    ExpectSceneError(b.WriteGltf(Path("mesh.gltf")), {"node 0", "mesh 9", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["nodes"][0]["camera"] = 0;
    ExpectSceneError(b.WriteGltf(Path("camera.gltf")), {"camera 0", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["nodes"][0]["extensions"] =
        Json::Object({{"KHR_lights_punctual", Json::Object({{"light", 3}})}});
    ExpectSceneError(b.WriteGltf(Path("light.gltf")), {"light 3", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["nodes"][0]["matrix"] = Json::ArrayOf(std::vector<int>(15, 1));
    ExpectSceneError(b.WriteGltf(Path("matrix.gltf")), {"node 0", "matrix has 15 numbers"});
  }
}

TEST_F(GltfTest, BadMaterialReferences) {
  const Json image = TinyPngImage();
  {
    GltfBuilder b = TriangleScene();
    b.doc["meshes"][0]["primitives"][0]["material"] = 3;
    ExpectSceneError(b.WriteGltf(Path("material.gltf")),
                     {"primitive 0", "material 3", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["materials"] = Json::Array(
        {Json::Object({{"name", "brick"},
                       {"pbrMetallicRoughness",
                        Json::Object({{"baseColorTexture", Json::Object({{"index", 5}})}})}})});
    ExpectSceneError(b.WriteGltf(Path("texture.gltf")),
                     {"material 0 ('brick')", "baseColorTexture index 5", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["materials"] =
        Json::Array({Json::Object({{"normalTexture", Json::Object({{"index", 2}})}})});
    ExpectSceneError(b.WriteGltf(Path("normaltex.gltf")),
                     {"normalTexture index 2", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["images"] = Json::Array({image});
    b.doc["textures"] = Json::Array({Json::Object({{"source", 4}})});
    ExpectSceneError(b.WriteGltf(Path("image.gltf")), {"texture 0", "image 4", "out of range"});
  }
  {
    GltfBuilder b = TriangleScene();
    b.doc["images"] = Json::Array({image});
    b.doc["textures"] = Json::Array({Json::Object({{"source", 0}, {"sampler", 1}})});
    ExpectSceneError(b.WriteGltf(Path("sampler.gltf")), {"texture 0", "sampler 1", "out of range"});
  }
}

// --------------------------------------------------------------------------------------------
// Mutations of a complete GLB: every load either succeeds with a consistent scene or throws
// SceneError; anything else (another exception, a crash, a sanitizer report) fails.

void ExpectConsistent(const Scene& scene) {
  for (const Mesh& mesh : scene.meshes) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    ASSERT_TRUE(mesh.uvs.empty() || mesh.uvs.size() == mesh.positions.size());
    ASSERT_EQ(mesh.indices.size() % 3, 0u);
    for (std::uint32_t i : mesh.indices) ASSERT_LT(i, mesh.positions.size());
    for (const glm::vec3& p : mesh.positions) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
    for (const glm::vec3& n : mesh.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-3f);
    ASSERT_TRUE(mesh.material >= -1 && mesh.material < static_cast<int>(scene.materials.size()));
  }
  for (const engine::Material& m : scene.materials) {
    for (int t : {m.base_color_texture.texture, m.emissive_texture.texture}) {
      ASSERT_TRUE(t >= -1 && t < static_cast<int>(scene.textures.size()));
    }
  }
  for (const engine::Texture& t : scene.textures) {
    ASSERT_TRUE(t.image >= 0 && t.image < static_cast<int>(scene.images.size()));
  }
  for (const engine::Image& image : scene.images) {
    ASSERT_EQ(image.rgba.size(),
              static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4);
  }
}

GltfBuilder CompleteScene() {
  GltfBuilder b;
  const int positions = b.AddVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
  const int normals = b.AddVec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
  const int uvs =
      b.AddAccessor(b.AddView(std::vector<std::uint16_t>{0, 0, 65535, 0, 0, 65535, 65535, 65535}),
                    gltf_test::kUnsignedShort, "VEC2", 4, 0, true);
  const int indices =
      b.AddScalars(std::vector<std::uint8_t>{0, 1, 2, 2, 1, 3}, gltf_test::kUnsignedByte);
  const int strip = b.AddScalars(std::vector<std::uint16_t>{0, 1, 2, 3}, gltf_test::kUnsignedShort);
  const int image = b.AddView(gltf_test::EncodePng(
      2, 2, 6, 8, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 9, 9, 9, 9}));
  b.AddMesh(
      Json::Object(
          {{"attributes",
            Json::Object({{"POSITION", positions}, {"NORMAL", normals}, {"TEXCOORD_0", uvs}})},
           {"indices", indices},
           {"material", 0}}),
      "quad");
  b.AddMesh(Json::Object(
      {{"attributes", Json::Object({{"POSITION", positions}})}, {"indices", strip}, {"mode", 5}}));
  b.AddNode(Json::Object(
      {{"mesh", 0}, {"children", Json::Array({1, 2, 3})}, {"translation", Vec3Json({0, 0, -3})}}));
  b.AddNode(Json::Object({{"mesh", 1}, {"scale", Vec3Json({-1, 1, 1})}}));
  b.AddNode(Json::Object({{"camera", 0}, {"translation", Vec3Json({0, 0, 5})}}));
  b.AddNode(Json::Object(
      {{"extensions", Json::Object({{"KHR_lights_punctual", Json::Object({{"light", 0}})}})}}));
  b.AddScene({0});
  b.doc["scene"] = 0;
  b.doc["cameras"] = Json::Array({Json::Object(
      {{"type", "perspective"},
       {"perspective", Json::Object({{"yfov", 0.8}, {"znear", 0.1}, {"zfar", 50}})}})});
  b.doc["extensionsUsed"] = Json::Array({"KHR_lights_punctual"});
  b.doc["extensions"] = Json::Object(
      {{"KHR_lights_punctual",
        Json::Object({{"lights", Json::Array({Json::Object(
                                     {{"type", "spot"},
                                      {"spot", Json::Object({{"outerConeAngle", 0.5}})}})})}})}});
  b.doc["images"] = Json::Array({Json::Object({{"bufferView", image}, {"mimeType", "image/png"}})});
  b.doc["samplers"] = Json::Array({Json::Object({{"magFilter", 9728}, {"minFilter", 9987}})});
  b.doc["textures"] = Json::Array({Json::Object({{"source", 0}, {"sampler", 0}})});
  b.doc["materials"] = Json::Array({Json::Object(
      {{"pbrMetallicRoughness", Json::Object({{"baseColorTexture", Json::Object({{"index", 0}})}})},
       {"alphaMode", "MASK"}})});
  return b;
}

TEST_F(GltfTest, CompleteSceneLoads) {
  const Scene scene = Load(CompleteScene().WriteGlb(Path("complete.glb")));
  ExpectConsistent(scene);
  EXPECT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.triangle_count(), 4u);
  EXPECT_TRUE(scene.camera.has_value());
  EXPECT_EQ(scene.lights.size(), 1u);
  EXPECT_EQ(scene.images.size(), 1u);
  EXPECT_EQ(scene.materials.at(0).base_color_texture.texture, 0);
  EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();
}

TEST_F(GltfTest, TruncatedAndCorruptedGlbNeverCrash) {
  const std::vector<std::uint8_t> glb = CompleteScene().Glb();
  const fs::path path = Path("mutant.glb");
  int loaded = 0;
  int rejected = 0;
  // Returns whether the load was rejected.
  const auto attempt = [&](const std::vector<std::uint8_t>& bytes, const std::string& what) {
    SCOPED_TRACE(what);
    gltf_test::WriteFile(path, bytes);
    try {
      ExpectConsistent(engine::load_gltf(path.string()));
      ++loaded;
      return false;
    } catch (const SceneError&) {
      ++rejected;
      return true;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected exception: " << e.what();
      return false;
    }
  };
  std::size_t truncations_rejected = 0;
  for (std::size_t length = 0; length < glb.size(); ++length) {
    truncations_rejected += attempt(
        std::vector<std::uint8_t>(glb.begin(), glb.begin() + static_cast<std::ptrdiff_t>(length)),
        "truncated to " + std::to_string(length));
  }
  EXPECT_EQ(truncations_rejected, glb.size());
  gltf_test::Prng prng(0x5eed);
  for (int i = 0; i < 3000; ++i) {
    std::vector<std::uint8_t> bytes = glb;
    const int flips = 1 + static_cast<int>(prng.Below(3));
    std::string what = "flipped";
    for (int f = 0; f < flips; ++f) {
      const std::size_t at = prng.Below(bytes.size());
      const auto mask = static_cast<std::uint8_t>(1 + prng.Below(255));
      bytes[at] ^= mask;
      // Appended piecewise: GCC 12 -O2 warns falsely (-Wrestrict) on " " + std::to_string().
      what += ' ';
      what += std::to_string(at);
      what += '^';
      what += std::to_string(mask);
    }
    attempt(bytes, what);
  }
  EXPECT_EQ(rejected + loaded, static_cast<int>(glb.size()) + 3000);
  EXPECT_GT(loaded, 0);  // some flips land in harmless places (names, padding, pixels)
  EXPECT_GT(rejected, static_cast<int>(glb.size()));
}

// --------------------------------------------------------------------------------------------
// Path confinement and image limits: what a scene from the internet may make us read and
// allocate.

// A scene in dir/scene/ whose buffer lies at dir/outside.bin, named by `uri`.
fs::path SceneWithBufferUri(const fs::path& dir, const std::string& uri) {
  fs::create_directories(dir / "scene");
  const fs::path gltf = TriangleScene().WriteGltf(dir / "scene" / "s.gltf");
  if (fs::exists(dir / "scene" / "s.bin")) fs::rename(dir / "scene" / "s.bin", dir / "outside.bin");
  std::ifstream in(gltf);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("\"s.bin\"");
  EXPECT_NE(at, std::string::npos);
  text.replace(at, 7, "\"" + uri + "\"");
  gltf_test::WriteFile(gltf, text);
  return gltf;
}

TEST_F(GltfTest, UrisThatLeaveTheSceneFolderAreRefusedUnlessAllowed) {
  const std::string outside = Path("outside.bin").string();
  fs::create_directories(Path("scene"));
  fs::create_symlink("../outside.bin", Path("scene/link.bin"));
  fs::create_directory_symlink("..", Path("scene/up"));
  struct Case {
    std::string uri, why;
  };
  const Case cases[] = {
      {"../outside.bin", "'..'"},          {"sub/../../outside.bin", "'..'"},
      {"%2e%2e/outside.bin", "'..'"},  // percent-encoded: decoded before it is checked
      {outside, "absolute path"},          {"file://" + outside, "file: URI"},
      {"file:" + outside, "file: URI"},    {"link.bin", "symbolic link"},
      {"up/outside.bin", "symbolic link"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.uri);
    const fs::path gltf = SceneWithBufferUri(dir_, c.uri);
    ExpectSceneError(gltf, {"refused URI", c.why, "--allow-outside-paths"});
    engine::LoadOptions allow;
    allow.allow_outside_paths = true;
    EXPECT_EQ(engine::load_gltf(gltf.string(), allow).triangle_count(), 1u);
  }
  // A '..' that stays inside the folder is fine.
  fs::create_directories(Path("scene/sub"));
  fs::rename(Path("outside.bin"), Path("scene/in.bin"));
  EXPECT_EQ(Load(SceneWithBufferUri(dir_, "sub/../in.bin")).triangle_count(), 1u);
}

TEST_F(GltfTest, ImageUrisThatLeaveTheSceneFolderAreRefused) {
  fs::create_directories(Path("scene"));
  gltf_test::WriteFile(Path("secret.png"), gltf_test::EncodePng(1, 1, 0, 8, {77}));
  GltfBuilder b = TriangleScene();
  b.doc["images"] = Json::Array({Json::Object({{"uri", "../secret.png"}})});
  ExpectSceneError(b.WriteGltf(Path("scene/img.gltf")), {"refused URI '../secret.png'", "'..'"});
  fs::create_symlink(Path("secret.png"), Path("scene/s.png"));
  b.doc["images"] = Json::Array({Json::Object({{"uri", "s.png"}})});
  ExpectSceneError(b.WriteGltf(Path("scene/img.gltf")), {"refused URI 's.png'", "symbolic link"});
  engine::LoadOptions allow;
  allow.allow_outside_paths = true;
  EXPECT_EQ(engine::load_gltf(Path("scene/img.gltf").string(), allow).images.size(), 1u);
}

TEST_F(GltfTest, ImageSizesAreCheckedBeforeDecoding) {
  struct Case {
    std::uint32_t w, h;
    const char* needle;
  };
  // 200-byte files claiming 14 GB, a side over the limit, and 2^31 pixels.
  const Case cases[] = {{60000, 60000, "60000x60000"},
                        {engine::kMaxTextureSide + 1, 1, "16385x1"},
                        {1, 0x7FFFFFFFu, "over the limit"}};
  for (const Case& c : cases) {
    for (const bool glb : {false, true}) {
      SCOPED_TRACE(std::string(c.needle) + (glb ? " glb" : " gltf"));
      GltfBuilder b = TriangleScene();
      const std::vector<std::uint8_t> png = gltf_test::PngClaiming(c.w, c.h);
      if (glb) {
        b.doc["images"] = Json::Array(
            {Json::Object({{"bufferView", b.AddView(png)}, {"mimeType", "image/png"}})});
      } else {
        gltf_test::WriteFile(Path("huge.png"), png);
        b.doc["images"] = Json::Array({Json::Object({{"uri", "huge.png"}})});
      }
      ExpectSceneError(glb ? b.WriteGlb(Path("huge.glb")) : b.WriteGltf(Path("huge.gltf")),
                       {"image 0", c.needle});
    }
  }
  // Each image within the limit, together over it: five of 8192x8192 are 2^28 + 2^26 pixels.
  GltfBuilder b = TriangleScene();
  gltf_test::WriteFile(Path("big.png"), gltf_test::PngClaiming(8192, 8192));
  b.doc["images"] = Json::Array();
  for (int i = 0; i < 5; ++i) b.doc["images"].push_back(Json::Object({{"uri", "big.png"}}));
  ExpectSceneError(b.WriteGltf(Path("many.gltf")), {"image 4", "in all"});
}

}  // namespace
