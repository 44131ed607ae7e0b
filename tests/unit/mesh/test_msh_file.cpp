#include "formats/msh_file.hpp"

#include <unistd.h>

#include "formats/errors.hpp"
#include "msh_samples.hpp"

namespace slidewave {
namespace {

using formats::InputError;
using formats::read_msh;

TEST(MshFile, ReadsNodesElementsAndGroupNames) {
  const auto msh = read_msh(test::write_sample("two_squares.msh", test::two_squares_2d));
  ASSERT_EQ(msh.nodes.size(), 6u);
  EXPECT_EQ(msh.nodes[4], (std::array<double, 3>{1, 1, 0}));
  EXPECT_EQ(msh.dimension(), 2);
  EXPECT_EQ(msh.lines.size(), 4u);
  EXPECT_EQ(msh.triangles.size(), 4u);
  EXPECT_EQ(msh.tetrahedra.size(), 0u);  // and the point element is skipped
  // Triangle 6 = nodes 1 5 4 -> 0-based 0 4 3.
  EXPECT_EQ(msh.triangles.node(1, 0), 0);
  EXPECT_EQ(msh.triangles.node(1, 1), 4);
  EXPECT_EQ(msh.triangles.node(1, 2), 3);
  EXPECT_EQ(msh.group_names(2, 2), std::vector<std::string>{"landslide"});
  EXPECT_EQ(msh.group_names(1, 3), std::vector<std::string>{"slip"});
  EXPECT_EQ(msh.elements_in_group(2, "water"), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(msh.elements_in_group(1, "terrain"), (std::vector<std::size_t>{0, 1}));
  EXPECT_TRUE(msh.has_group(1, "wall"));
  EXPECT_FALSE(msh.has_group(2, "wall"));
}

TEST(MshFile, ReadsTetrahedraFromSeveralNodeBlocks) {
  const auto msh = read_msh(test::write_sample("one_tet.msh", test::one_tet_3d));
  EXPECT_EQ(msh.dimension(), 3);
  ASSERT_EQ(msh.tetrahedra.size(), 1u);
  EXPECT_EQ(msh.nodes[3], (std::array<double, 3>{0, 0, 1}));
  EXPECT_EQ(msh.tetrahedra.node(0, 3), 3);
  EXPECT_EQ(msh.elements_in_group(3, "water").size(), 1u);
}

TEST(MshFile, SparseNodeTagsAreMapped) {
  // Tags 1..4 renamed to 100, 200, 300, 400000: the sparse map must resolve them.
  std::string text = test::one_tet_3d;
  text = test::replaced(text, "2 4 1 4\n2 1 0 3\n1\n2\n3\n", "2 4 100 400000\n2 1 0 3\n100\n200\n300\n");
  text = test::replaced(text, "3 1 0 1\n4\n", "3 1 0 1\n400000\n");
  text = test::replaced(text, "1 1 2 3\n", "1 100 200 300\n");
  text = test::replaced(text, "2 1 2 3 4\n", "2 100 200 300 400000\n");
  const auto msh = read_msh(test::write_sample("sparse.msh", text));
  EXPECT_EQ(msh.tetrahedra.node(0, 3), 3);
  EXPECT_EQ(msh.node_tags[3], 400000);
}

// The error must be an InputError whose message names the file and the right line.
void expect_input_error(const std::string& name, const std::string& text, int line, const std::string& words) {
  const auto path = test::write_sample(name, text);
  try {
    read_msh(path);
    FAIL() << "no error for " << name;
  } catch (const InputError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_EQ(e.diagnostics()[0].file, path);
    EXPECT_EQ(e.diagnostics()[0].line, line) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(MshFile, RejectsOtherVersions) {
  expect_input_error("v22.msh", test::replaced(test::two_squares_2d, "4.1 0 8", "2.2 0 8"), 2, "MSH version 2.2 is not supported");
}

TEST(MshFile, RejectsBinaryFiles) {
  expect_input_error("binary.msh", test::replaced(test::two_squares_2d, "4.1 0 8", "4.1 1 8"), 2, "binary");
}

TEST(MshFile, RejectsTruncatedSections) {
  const std::string text = test::two_squares_2d;
  expect_input_error("truncated.msh", text.substr(0, text.find("1 0 0\n2 0 0")), 30, "truncated section $Nodes");
  // A count larger than the data: the next section header shows up where data was expected.
  expect_input_error("short_block.msh", test::replaced(text, "2 1 0 6\n", "2 1 0 7\n"), 36, "truncated section $Nodes");
}

TEST(MshFile, RejectsElementsOnMissingNodes) {
  expect_input_error("missing_node.msh", test::replaced(test::two_squares_2d, "8 2 6 5", "8 2 6 99"), 53, "node 99");
}

TEST(MshFile, RejectsUnsupportedElementTypes) {
  expect_input_error("quads.msh", test::replaced(test::two_squares_2d, "2 2 2 2\n7 2 3 6\n8 2 6 5", "2 2 3 1\n7 2 3 6 5"), 51,
                     "element type 3");
}

TEST(MshFile, RejectsMissingFileAndNonMshText) {
  expect_input_error("not_msh.msh", "solid cube\nfacet normal 0 0 1\n", 1, "not a gmsh MSH file");
  try {
    read_msh("/nonexistent/mesh.msh");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mesh.msh"), std::string::npos);
  }
}

}  // namespace
}  // namespace slidewave
