#include "formats/msh_file.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "formats/errors.hpp"

namespace slidewave::formats {

namespace {

// Walks the file line by line and token by token, keeping the line number so that every
// error names the place. The whole file is read at once: a 700k-node mesh is ~200 MB of text
// and a single read is much faster than stream extraction.
class MshScanner {
 public:
  MshScanner(std::filesystem::path path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

  [[noreturn]] void fail(const std::string& message) const { fail_at(line_, message); }
  [[noreturn]] void fail_at(int line, const std::string& message) const {
    throw InputError(Diagnostic{path_, line, "", message});
  }

  // Next non-empty line, trimmed; false at end of file.
  bool next_line(std::string_view& out) {
    while (pos_ < text_.size()) {
      const std::size_t end = text_.find('\n', pos_);
      const std::size_t stop = end == std::string::npos ? text_.size() : end;
      std::string_view line(text_.data() + pos_, stop - pos_);
      pos_ = stop + 1;
      ++line_;
      line = trim(line);
      if (!line.empty()) {
        out = line;
        tokens_ = line;
        return true;
      }
    }
    return false;
  }

  // Next line inside the section `section`; a missing line means the section is truncated.
  std::string_view require_line(std::string_view section) {
    std::string_view line;
    if (!next_line(line)) fail("truncated section " + std::string(section) + ": end of file before $End" + std::string(section.substr(1)));
    if (line.starts_with("$")) fail("truncated section " + std::string(section) + ": found " + std::string(line) + " where data was expected");
    return line;
  }

  template <typename T>
  T token(std::string_view what) {
    tokens_ = trim_left(tokens_);
    if (tokens_.empty()) fail("expected " + std::string(what) + ", found end of line");
    std::size_t end = tokens_.find_first_of(" \t\r");
    if (end == std::string_view::npos) end = tokens_.size();
    const std::string_view word = tokens_.substr(0, end);
    tokens_ = tokens_.substr(end);
    T value{};
    const auto result = std::from_chars(word.data(), word.data() + word.size(), value);
    if (result.ec != std::errc() || result.ptr != word.data() + word.size())
      fail("expected " + std::string(what) + ", found '" + std::string(word) + "'");
    return value;
  }

  // The rest of the current line (for quoted names).
  std::string_view rest() { return trim(tokens_); }
  int line() const { return line_; }
  const std::filesystem::path& path() const { return path_; }

  static std::string_view trim_left(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
    return s;
  }
  static std::string_view trim(std::string_view s) {
    s = trim_left(s);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
  }

 private:
  std::filesystem::path path_;
  std::string text_;
  std::size_t pos_ = 0;
  int line_ = 0;
  std::string_view tokens_;
};

std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(Diagnostic{path, 0, "", "cannot open the mesh file (does it exist? run `slidewave prep` first)"});
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return std::move(buffer).str();
}

void expect_end(MshScanner& scanner, std::string_view section) {
  std::string_view line;
  const std::string end = "$End" + std::string(section.substr(1));
  if (!scanner.next_line(line)) scanner.fail("truncated section " + std::string(section) + ": end of file before " + end);
  if (line != end) scanner.fail("expected " + end + ", found '" + std::string(line) + "' (wrong count in " + std::string(section) + "?)");
}

void read_mesh_format(MshScanner& scanner) {
  scanner.require_line("$MeshFormat");
  const std::string_view version_text = scanner.rest();
  const double version = scanner.token<double>("format version");
  const int file_type = scanner.token<int>("file type");
  if (version < 4.1 - 1e-9 || version > 4.1 + 1e-9)
    scanner.fail("MSH version " + std::string(version_text.substr(0, version_text.find(' '))) +
                 " is not supported: slidewave reads MSH 4.1 (gmsh -format msh41)");
  if (file_type != 0) scanner.fail("binary MSH file: slidewave reads ASCII MSH 4.1 (gmsh option Mesh.Binary = 0)");
  expect_end(scanner, "$MeshFormat");
}

void read_physical_names(MshScanner& scanner, MshFile& mesh) {
  scanner.require_line("$PhysicalNames");
  const int count = scanner.token<int>("number of physical names");
  for (int i = 0; i < count; ++i) {
    scanner.require_line("$PhysicalNames");
    MshPhysicalGroup group;
    group.dim = scanner.token<int>("physical group dimension");
    group.tag = scanner.token<int>("physical group tag");
    std::string_view name = scanner.rest();
    if (name.size() < 2 || name.front() != '"' || name.back() != '"') scanner.fail("expected a quoted physical group name");
    group.name = std::string(name.substr(1, name.size() - 2));
    mesh.physical_groups.push_back(std::move(group));
  }
  expect_end(scanner, "$PhysicalNames");
}

void read_entities(MshScanner& scanner, MshFile& mesh) {
  scanner.require_line("$Entities");
  std::array<std::size_t, 4> counts{};
  for (auto& c : counts) c = scanner.token<std::size_t>("number of entities");
  for (int dim = 0; dim < 4; ++dim) {
    for (std::size_t i = 0; i < counts[static_cast<std::size_t>(dim)]; ++i) {
      scanner.require_line("$Entities");
      const int tag = scanner.token<int>("entity tag");
      const int coordinates = dim == 0 ? 3 : 6;  // a point, else a bounding box
      for (int c = 0; c < coordinates; ++c) scanner.token<double>("entity coordinate");
      const std::size_t physical_count = scanner.token<std::size_t>("number of physical tags");
      std::vector<int> physical(physical_count);
      for (auto& p : physical) p = scanner.token<int>("physical tag");
      // Tags of physical groups may be signed (orientation); the group is the absolute value.
      for (auto& p : physical) p = p < 0 ? -p : p;
      if (!physical.empty()) mesh.entity_physical_tags[{dim, tag}] = std::move(physical);
      // Bounding entities follow; they do not matter here.
    }
  }
  expect_end(scanner, "$Entities");
}

// Node tags -> 0-based index. Dense tags (the gmsh default) use a vector.
class NodeIndex {
 public:
  void reserve(std::int64_t max_tag, std::size_t count) {
    dense_ = max_tag >= 0 && static_cast<std::uint64_t>(max_tag) <= 4 * static_cast<std::uint64_t>(count) + 1024;
    if (dense_) by_tag_.assign(static_cast<std::size_t>(max_tag) + 1, -1);
  }
  bool insert(std::int64_t tag, std::int32_t index) {
    if (dense_) {
      if (tag < 0 || static_cast<std::size_t>(tag) >= by_tag_.size() || by_tag_[static_cast<std::size_t>(tag)] >= 0) return false;
      by_tag_[static_cast<std::size_t>(tag)] = index;
      return true;
    }
    return sparse_.emplace(tag, index).second;
  }
  std::int32_t find(std::int64_t tag) const {
    if (dense_) return tag >= 0 && static_cast<std::size_t>(tag) < by_tag_.size() ? by_tag_[static_cast<std::size_t>(tag)] : -1;
    const auto it = sparse_.find(tag);
    return it == sparse_.end() ? -1 : it->second;
  }
  bool empty() const { return by_tag_.empty() && sparse_.empty(); }

 private:
  bool dense_ = true;
  std::vector<std::int32_t> by_tag_;
  std::unordered_map<std::int64_t, std::int32_t> sparse_;
};

void read_nodes(MshScanner& scanner, MshFile& mesh, NodeIndex& index) {
  scanner.require_line("$Nodes");
  const std::size_t blocks = scanner.token<std::size_t>("number of node blocks");
  const std::size_t count = scanner.token<std::size_t>("number of nodes");
  scanner.token<std::int64_t>("minimum node tag");
  const std::int64_t max_tag = scanner.token<std::int64_t>("maximum node tag");
  index.reserve(max_tag, count);
  mesh.nodes.reserve(count);
  mesh.node_tags.reserve(count);
  for (std::size_t b = 0; b < blocks; ++b) {
    scanner.require_line("$Nodes");
    scanner.token<int>("entity dimension");
    scanner.token<int>("entity tag");
    const int parametric = scanner.token<int>("parametric flag");
    const std::size_t in_block = scanner.token<std::size_t>("number of nodes in block");
    const std::size_t first = mesh.nodes.size();
    for (std::size_t i = 0; i < in_block; ++i) {
      scanner.require_line("$Nodes");
      const auto tag = scanner.token<std::int64_t>("node tag");
      if (!index.insert(tag, static_cast<std::int32_t>(mesh.nodes.size())))
        scanner.fail("node tag " + std::to_string(tag) + " repeated or above the maximum tag " + std::to_string(max_tag));
      mesh.node_tags.push_back(tag);
      mesh.nodes.push_back({0.0, 0.0, 0.0});
    }
    for (std::size_t i = 0; i < in_block; ++i) {
      scanner.require_line("$Nodes");
      auto& x = mesh.nodes[first + i];
      for (auto& c : x) c = scanner.token<double>("node coordinate");
      (void)parametric;  // parametric coordinates, if any, follow on the line and are not needed
    }
  }
  if (mesh.nodes.size() != count)
    scanner.fail("$Nodes announces " + std::to_string(count) + " nodes but its blocks hold " + std::to_string(mesh.nodes.size()));
  expect_end(scanner, "$Nodes");
}

MshElements* elements_for_type(MshFile& mesh, int type) {
  switch (type) {
    case 1: return &mesh.lines;
    case 2: return &mesh.triangles;
    case 4: return &mesh.tetrahedra;
    default: return nullptr;
  }
}

void read_elements(MshScanner& scanner, MshFile& mesh, const NodeIndex& index) {
  if (index.empty() && mesh.nodes.empty()) scanner.fail("$Elements before $Nodes: elements refer to nodes that are not defined yet");
  scanner.require_line("$Elements");
  const std::size_t blocks = scanner.token<std::size_t>("number of element blocks");
  const std::size_t count = scanner.token<std::size_t>("number of elements");
  scanner.token<std::int64_t>("minimum element tag");
  scanner.token<std::int64_t>("maximum element tag");
  std::size_t seen = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    scanner.require_line("$Elements");
    scanner.token<int>("entity dimension");
    const int entity = scanner.token<int>("entity tag");
    const int type = scanner.token<int>("element type");
    const std::size_t in_block = scanner.token<std::size_t>("number of elements in block");
    MshElements* target = elements_for_type(mesh, type);
    if (target == nullptr && type != 15)
      scanner.fail("element type " + std::to_string(type) +
                   " is not supported: slidewave needs linear simplices (2-node lines, 3-node triangles, 4-node tetrahedra; "
                   "set Mesh.ElementOrder = 1 and do not recombine)");
    for (std::size_t i = 0; i < in_block; ++i) {
      scanner.require_line("$Elements");
      scanner.token<std::int64_t>("element tag");
      if (target == nullptr) continue;  // a point element
      for (int k = 0; k < target->nodes_per_element; ++k) {
        const auto tag = scanner.token<std::int64_t>("element node tag");
        const std::int32_t node = index.find(tag);
        if (node < 0) scanner.fail("element refers to node " + std::to_string(tag) + ", which is not in $Nodes");
        target->nodes.push_back(node);
      }
      target->entity_tag.push_back(entity);
    }
    seen += in_block;
  }
  if (seen != count)
    scanner.fail("$Elements announces " + std::to_string(count) + " elements but its blocks hold " + std::to_string(seen));
  expect_end(scanner, "$Elements");
}

// Sections slidewave does not need ($Periodic, $NodeData, $PartitionedEntities, comments...).
void skip_section(MshScanner& scanner, std::string_view header) {
  const std::string end = "$End" + std::string(header.substr(1));
  std::string_view line;
  const int start = scanner.line();
  while (scanner.next_line(line))
    if (line == end) return;
  scanner.fail_at(start, "truncated section " + std::string(header) + ": no " + end);
}

}  // namespace

MshFile read_msh(const std::filesystem::path& path) {
  std::string text = read_whole_file(path);
  // A binary file is caught by the file-type flag of $MeshFormat, the first line that is read.
  MshScanner scanner(path, std::move(text));
  MshFile mesh;
  mesh.path = path;
  NodeIndex index;
  bool has_format = false, has_nodes = false, has_elements = false;
  std::string_view line;
  while (scanner.next_line(line)) {
    const std::string header(line);
    if (!has_format && header != "$MeshFormat") scanner.fail("not a gmsh MSH file: expected $MeshFormat first, found '" + header.substr(0, 40) + "'");
    if (header == "$MeshFormat") {
      read_mesh_format(scanner);
      has_format = true;
    } else if (header == "$PhysicalNames") {
      read_physical_names(scanner, mesh);
    } else if (header == "$Entities") {
      read_entities(scanner, mesh);
    } else if (header == "$Nodes") {
      read_nodes(scanner, mesh, index);
      has_nodes = true;
    } else if (header == "$Elements") {
      if (!has_nodes) scanner.fail("$Elements before $Nodes: elements refer to nodes that are not defined yet");
      read_elements(scanner, mesh, index);
      has_elements = true;
    } else if (header.starts_with("$")) {
      skip_section(scanner, header);
    } else {
      scanner.fail("unexpected line outside any section: '" + header.substr(0, 40) + "'");
    }
  }
  if (!has_format) throw InputError(Diagnostic{path, 0, "", "empty file: not a gmsh MSH file"});
  if (!has_nodes) throw InputError(Diagnostic{path, scanner.line(), "", "no $Nodes section"});
  if (!has_elements) throw InputError(Diagnostic{path, scanner.line(), "", "no $Elements section"});
  // Physical groups that have no $PhysicalNames entry are named by their tag.
  for (const auto& [entity, tags] : mesh.entity_physical_tags) {
    for (const int tag : tags) {
      bool known = false;
      for (const auto& g : mesh.physical_groups) known = known || (g.dim == entity.first && g.tag == tag);
      if (!known) mesh.physical_groups.push_back({entity.first, tag, std::to_string(tag)});
    }
  }
  return mesh;
}

int MshFile::dimension() const {
  if (tetrahedra.size() > 0) return 3;
  if (triangles.size() > 0) return 2;
  if (lines.size() > 0) return 1;
  return 0;
}

const MshElements& MshFile::elements_of_dim(int dim) const {
  switch (dim) {
    case 1: return lines;
    case 2: return triangles;
    case 3: return tetrahedra;
    default: throw std::invalid_argument("MshFile::elements_of_dim: no simplices of dimension " + std::to_string(dim));
  }
}

std::vector<std::string> MshFile::group_names(int dim, int entity_tag) const {
  std::vector<std::string> names;
  const auto it = entity_physical_tags.find({dim, entity_tag});
  if (it == entity_physical_tags.end()) return names;
  for (const int tag : it->second)
    for (const auto& g : physical_groups)
      if (g.dim == dim && g.tag == tag) names.push_back(g.name);
  return names;
}

bool MshFile::has_group(int dim, const std::string& name) const {
  for (const auto& g : physical_groups)
    if (g.dim == dim && g.name == name) return true;
  return false;
}

std::vector<std::size_t> MshFile::elements_in_group(int dim, const std::string& name) const {
  // Entities of that dimension in the group, then the elements of those entities.
  std::vector<int> group_tags;
  for (const auto& g : physical_groups)
    if (g.dim == dim && g.name == name) group_tags.push_back(g.tag);
  std::vector<int> entities;
  for (const auto& [entity, tags] : entity_physical_tags) {
    if (entity.first != dim) continue;
    for (const int t : tags)
      for (const int g : group_tags)
        if (t == g) entities.push_back(entity.second);
  }
  std::vector<std::size_t> result;
  const MshElements& elements = elements_of_dim(dim);
  for (std::size_t e = 0; e < elements.size(); ++e)
    for (const int entity : entities)
      if (elements.entity_tag[e] == entity) {
        result.push_back(e);
        break;
      }
  return result;
}

}  // namespace slidewave::formats
