// Small hand-written MSH 4.1 files for the reader and mesh-builder tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace slidewave::test {

// Two unit squares side by side in 2D: `water` on x in [0,1], `landslide` on x in [1,2];
// `terrain` along the bottom, `wall` on the left side, `slip` on the right side.
//   4 --- 5 --- 6
//   |  \  |  \  |
//   1 --- 2 --- 3
inline const std::string two_squares_2d = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
5
1 1 "terrain"
1 2 "wall"
1 3 "slip"
2 10 "water"
2 11 "landslide"
$EndPhysicalNames
$Entities
1 3 2 0
1 0 0 0 0
1 0 0 0 2 0 0 1 1 0
2 0 0 0 0 1 0 1 2 0
3 2 0 0 2 1 0 1 3 0
1 0 0 0 1 1 0 1 10 0
2 1 0 0 2 1 0 1 11 0
$EndEntities
$Nodes
1 6 1 6
2 1 0 6
1
2
3
4
5
6
0 0 0
1 0 0
2 0 0
0 1 0
1 1 0
2 1 0
$EndNodes
$Elements
6 9 1 9
0 1 15 1
9 1
1 1 1 2
1 1 2
2 2 3
1 2 1 1
3 4 1
1 3 1 1
4 3 6
2 1 2 2
5 1 2 5
6 1 5 4
2 2 2 2
7 2 3 6
8 2 6 5
$EndElements
)";

// One tetrahedron of `water` on a `terrain` triangle (nodes 1, 2, 3 on z = 0).
inline const std::string one_tet_3d = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
2
2 1 "terrain"
3 2 "water"
$EndPhysicalNames
$Entities
0 0 1 1
1 0 0 0 1 1 0 1 1 0
1 0 0 0 1 1 1 1 2 0
$EndEntities
$Nodes
2 4 1 4
2 1 0 3
1
2
3
0 0 0
1 0 0
0 1 0
3 1 0 1
4
0 0 1
$EndNodes
$Elements
2 2 1 2
2 1 2 1
1 1 2 3
3 1 4 1
2 1 2 3 4
$EndElements
)";

inline std::filesystem::path write_sample(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("slidewave_test_mesh_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

}  // namespace slidewave::test
