// docs/case-file.md and the reader must not drift apart: for each section, the keys the doc's
// table lists are exactly the keys the reader knows. The reader's keys are read from its own
// behaviour: an unknown key far from every real one gets "unknown key (known here: ...)".
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "formats/case_file.hpp"
#include "formats/errors.hpp"
#include "test_folder.hpp"

namespace slidewave::formats {
namespace {

using testing::TestFolder;
using KeySets = std::map<std::string, std::set<std::string>>;

// "## `[materials.NAME]` ..." -> "materials.NAME"; rows "| `x`, `y` | ..." -> {x, y}.
KeySets documented_keys() {
  std::ifstream in(SLIDEWAVE_SOURCE_DIR "/docs/case-file.md");
  EXPECT_TRUE(in) << "docs/case-file.md not found";
  KeySets keys;
  std::string section, line;
  const std::regex heading(R"(^##+ `\[\[?([a-z_.A-Z]+)\]?\]`)");
  const std::regex backticked("`([a-z_]+)`");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, heading)) {
      section = m[1];
      continue;
    }
    if (line.rfind("## ", 0) == 0) section.clear();
    if (section.empty() || line.rfind("| `", 0) != 0) continue;
    const std::string first_cell = line.substr(1, line.find('|', 1) - 1);
    for (auto it = std::sregex_iterator(first_cell.begin(), first_cell.end(), backticked); it != std::sregex_iterator(); ++it)
      keys[section].insert((*it)[1]);
  }
  return keys;
}

constexpr std::string_view base_case = R"([case]
name = "doc"
[terrain]
dem = "f.tif"
failure_surface = "f.tif"
aoi = [0, 0, 1, 1]
[reservoir]
level = 1
seed = [0.5, 0.5]
[dam]
footprint = "f.tif"
crest = 2
[mesh]
size = 1
[materials.water]
model = "newtonian"
density = 1000
viscosity = 0.001
[parts.water]
material = "water"
[solver]
end_time = 1
[output]
[[probes]]
name = "p"
x = 0
y = 0
[[sections]]
name = "s"
line = [[0, 0], [1, 1]]
)";

// The keys the reader knows in `header`'s table, from its unknown-key message.
std::set<std::string> reader_keys(std::string text, const std::string& header) {
  TestFolder folder;
  folder.write("f.tif", "x");
  folder.write("f.geo", "x");
  const std::string probe = "zzzzzzzzzzzzzzzz";
  const auto at = text.find(header + "\n");
  EXPECT_NE(at, std::string::npos) << header;
  text.insert(at + header.size() + 1, probe + " = 0\n");
  try {
    load_case(folder.write("case.toml", text));
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics()) {
      if (d.key.size() < probe.size() || d.key.compare(d.key.size() - probe.size(), probe.size(), probe) != 0) continue;
      const auto open = d.message.find("(known here: ");
      EXPECT_NE(open, std::string::npos) << d.to_string();
      std::istringstream list(d.message.substr(open + 13, d.message.rfind(')') - open - 13));
      std::set<std::string> keys;
      for (std::string key; std::getline(list, key, ',');) keys.insert(key.substr(key.find_first_not_of(' ')));
      return keys;
    }
    ADD_FAILURE() << "no unknown-key report in " << header << ":\n" << e.what();
  }
  return {};
}

TEST(CaseFileDoc, EverySectionDocumentsExactlyTheKeysTheReaderKnows) {
  const KeySets doc = documented_keys();
  std::string lab(base_case);
  lab.replace(lab.find("[terrain]"), lab.find("[mesh]") - lab.find("[terrain]"), "[geometry]\ngeo = \"f.geo\"\n");
  const std::vector<std::pair<std::string, std::string>> sections{
      {"case", "[case]"}, {"terrain", "[terrain]"}, {"reservoir", "[reservoir]"}, {"dam", "[dam]"},
      {"mesh", "[mesh]"}, {"materials.NAME", "[materials.water]"}, {"parts.GROUP", "[parts.water]"},
      {"solver", "[solver]"}, {"output", "[output]"}, {"probes", "[[probes]]"}, {"sections", "[[sections]]"}};
  for (const auto& [doc_section, header] : sections) {
    ASSERT_TRUE(doc.count(doc_section)) << "docs/case-file.md has no table for " << doc_section;
    std::set<std::string> expected = doc.at(doc_section);
    if (doc_section == "mesh") expected.insert("part_size");  // documented as its own subsection
    EXPECT_EQ(reader_keys(std::string(base_case), header), expected) << doc_section;
  }
  EXPECT_EQ(reader_keys(lab, "[geometry]"), doc.at("geometry"));

  // The top level: the sections themselves.
  std::set<std::string> top;
  for (const auto& [section, keys] : doc) top.insert(section.substr(0, section.find('.')));
  std::string with_top_probe = "zzzzzzzzzzzzzzzz = 0\n" + std::string(base_case);
  TestFolder folder;
  folder.write("f.tif", "x");
  try {
    load_case(folder.write("case.toml", with_top_probe));
    ADD_FAILURE() << "an unknown top-level key was accepted";
  } catch (const InputError& e) {
    const std::string& message = e.diagnostics().at(0).message;
    for (const auto& section : top) EXPECT_NE(message.find(section), std::string::npos) << section << " in " << message;
  }
}

}  // namespace
}  // namespace slidewave::formats
