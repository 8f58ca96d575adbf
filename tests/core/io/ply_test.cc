// The PLY reader on hand-made files: ASCII and binary, and the faults a
// copied or hand-edited file has.
#include "core/io/ply.h"

#include <gtest/gtest.h>

#include <cstring>

namespace trisense::core {
namespace {

const std::string kAsciiHeader =
    "ply\nformat ascii 1.0\ncomment two points and an edge\nelement vertex 2\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";

template <typename T>
void Put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

std::string BinaryTriangle(int vertices_declared, int index) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                  std::to_string(vertices_declared) +
                  "\nproperty double x\nproperty double y\nproperty double z\n"
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 3; ++i) {
    Put(s, 1.0 * i);
    Put(s, 2.0 * i);
    Put(s, -0.5);
  }
  Put(s, static_cast<std::uint8_t>(3));
  for (int i : {0, 1, index}) Put(s, static_cast<std::int32_t>(i));
  return s;
}

TEST(PlyTest, ReadsAsciiVerticesColoursAndEdges) {
  Expected<PlyMesh> m =
      ParsePly(kAsciiHeader + "1 2 3 10 20 30\n-1.5 0 0.25 200 0 0\n0 1\n", "a.ply");
  ASSERT_TRUE(m.ok()) << m.status().message();
  ASSERT_EQ(m->vertices.size(), 2u);
  EXPECT_EQ(m->vertices[1], Eigen::Vector3d(-1.5, 0, 0.25));
  EXPECT_EQ(m->colours[0][2], 30);
  ASSERT_EQ(m->edges.size(), 1u);
  EXPECT_EQ(m->edges[0][1], 1);
}

TEST(PlyTest, ReadsBinaryFaces) {
  Expected<PlyMesh> m = ParsePly(BinaryTriangle(3, 2), "b.ply");
  ASSERT_TRUE(m.ok()) << m.status().message();
  ASSERT_EQ(m->vertices.size(), 3u);
  EXPECT_EQ(m->vertices[2], Eigen::Vector3d(2, 4, -0.5));
  EXPECT_TRUE(m->colours.empty());
  ASSERT_EQ(m->faces.size(), 1u);
  EXPECT_EQ(m->faces[0], (std::vector<int>{0, 1, 2}));
}

TEST(PlyTest, FaultsAreOneLineErrorsNamingTheFile) {
  const std::string binary = BinaryTriangle(3, 2);
  for (const auto& [bytes, fault] : std::vector<std::pair<std::string, std::string>>{
           {"", "not a PLY file"},
           {"ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header"},
           {binary.substr(0, binary.size() - 6), "cut short"},
           {BinaryTriangle(1000000000, 2), "more than the file holds"},
           {BinaryTriangle(3, 7), "a face names a missing vertex"},
           {kAsciiHeader + "1 2 3 10 20 30\n", "cut short"},
           {"ply\nformat binary_big_endian 1.0\nend_header\n", "is not read"},
           {"ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion q\nend_header\n",
            "bad property line"}}) {
    Expected<PlyMesh> m = ParsePly(bytes, "bad.ply");
    ASSERT_FALSE(m.ok()) << fault;
    EXPECT_EQ(m.status().message().rfind("bad.ply: ", 0), 0u) << m.status().message();
    EXPECT_NE(m.status().message().find(fault), std::string::npos) << m.status().message();
    EXPECT_EQ(m.status().message().find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace trisense::core
