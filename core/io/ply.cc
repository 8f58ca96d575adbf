#include "core/io/ply.h"

#include <bit>
#include <cstring>
#include <optional>
#include <sstream>

#include "core/io/file_util.h"

namespace trisense::core {

namespace {

static_assert(std::endian::native == std::endian::little,
              "binary PLY files are read as the machine stores numbers");

struct Property {
  std::string name;
  std::string type;        // scalar type, or the item type of a list
  std::string count_type;  // empty unless a list
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> properties;
};

// Bytes of a scalar type; 0 for a name that is not one.
int TypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

template <typename T>
double Load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

double LoadScalar(const std::string& t, const char* p) {
  if (t == "char" || t == "int8") return Load<std::int8_t>(p);
  if (t == "uchar" || t == "uint8") return Load<std::uint8_t>(p);
  if (t == "short" || t == "int16") return Load<std::int16_t>(p);
  if (t == "ushort" || t == "uint16") return Load<std::uint16_t>(p);
  if (t == "int" || t == "int32") return Load<std::int32_t>(p);
  if (t == "uint" || t == "uint32") return Load<std::uint32_t>(p);
  if (t == "float" || t == "float32") return Load<float>(p);
  return Load<double>(p);
}

// Reads values one at a time from the body, ASCII or binary.
class BodyReader {
 public:
  BodyReader(const std::string& bytes, size_t offset, bool binary)
      : bytes_(bytes), pos_(offset), binary_(binary) {
    if (!binary_) text_.str(bytes_.substr(offset));
  }
  std::optional<double> Next(const std::string& type) {
    if (!binary_) {
      double v;
      if (!(text_ >> v)) return std::nullopt;
      return v;
    }
    const size_t n = TypeSize(type);
    if (pos_ + n > bytes_.size()) return std::nullopt;
    const double v = LoadScalar(type, bytes_.data() + pos_);
    pos_ += n;
    return v;
  }
  size_t remaining() const { return binary_ ? bytes_.size() - pos_ : bytes_.size(); }

 private:
  const std::string& bytes_;
  size_t pos_;
  bool binary_;
  std::istringstream text_;
};

}  // namespace

namespace {

// The header's format and elements (its lines up to end_header).
struct PlyHeader {
  std::string format;
  std::vector<Element> elements;
};
Expected<PlyHeader> ParseHeader(const std::string& text, const std::string& name) {
  const auto error = [&](const std::string& what) { return Status::Error(name + ": " + what); };
  std::istringstream header(text);
  PlyHeader h;
  for (std::string line; std::getline(header, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      words >> h.format;
    } else if (key == "element") {
      Element e;
      long long count = -1;
      words >> e.name >> count;
      if (e.name.empty() || count < 0) return error("bad element line '" + line + "'");
      e.count = static_cast<size_t>(count);
      h.elements.push_back(e);
    } else if (key == "property") {
      if (h.elements.empty()) return error("a property before any element");
      Property p;
      words >> p.type;
      if (p.type == "list") words >> p.count_type >> p.type;
      words >> p.name;
      if (p.name.empty() || TypeSize(p.type) == 0 ||
          (!p.count_type.empty() && TypeSize(p.count_type) == 0))
        return error("bad property line '" + line + "'");
      h.elements.back().properties.push_back(p);
    } else {
      return error("unknown header line '" + line + "'");
    }
  }
  return h;
}

// One element's rows into the mesh: vertices (x, y, z and, when all three
// are there, red, green, blue), edges and faces; other elements are read
// past.
Status ReadElement(const Element& e, BodyReader& body, const std::string& name, PlyMesh* mesh) {
  const auto error = [&](const std::string& what) { return Status::Error(name + ": " + what); };
  // Every row takes at least one byte: a count beyond the body is a lie.
  if (e.count > body.remaining())
    return error("element " + e.name + " declares " + std::to_string(e.count) +
                 " rows, more than the file holds");
  const bool vertex = e.name == "vertex";
  std::array<int, 6> slot{{-1, -1, -1, -1, -1, -1}};  // x y z red green blue
  const char* const kNames[] = {"x", "y", "z", "red", "green", "blue"};
  for (size_t i = 0; i < e.properties.size(); ++i) {
    for (int k = 0; k < 6; ++k) {
      if (e.properties[i].name == kNames[k] && e.properties[i].count_type.empty())
        slot[k] = static_cast<int>(i);
    }
  }
  if (vertex && (slot[0] < 0 || slot[1] < 0 || slot[2] < 0))
    return error("the vertex element has no x, y and z");
  const bool coloured = vertex && slot[3] >= 0 && slot[4] >= 0 && slot[5] >= 0;
  std::vector<double> values(e.properties.size());
  for (size_t row = 0; row < e.count; ++row) {
    std::vector<int> list;
    for (size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (p.count_type.empty()) {
        const std::optional<double> v = body.Next(p.type);
        if (!v) return error("cut short in element " + e.name + " row " + std::to_string(row));
        values[i] = *v;
        continue;
      }
      const std::optional<double> n = body.Next(p.count_type);
      if (!n || *n < 0 || *n > static_cast<double>(body.remaining()))
        return error("bad list length in element " + e.name + " row " + std::to_string(row));
      for (int k = 0; k < static_cast<int>(*n); ++k) {
        const std::optional<double> v = body.Next(p.type);
        if (!v) return error("cut short in element " + e.name + " row " + std::to_string(row));
        list.push_back(static_cast<int>(*v));
      }
    }
    if (vertex) {
      mesh->vertices.emplace_back(values[slot[0]], values[slot[1]], values[slot[2]]);
      if (coloured)
        mesh->colours.push_back({static_cast<std::uint8_t>(values[slot[3]]),
                                 static_cast<std::uint8_t>(values[slot[4]]),
                                 static_cast<std::uint8_t>(values[slot[5]])});
    } else if (e.name == "edge" && e.properties.size() >= 2) {
      mesh->edges.push_back({static_cast<int>(values[0]), static_cast<int>(values[1])});
    } else if (e.name == "face") {
      mesh->faces.push_back(std::move(list));
    }
  }
  return Status::Ok();
}

}  // namespace

Expected<PlyMesh> ParsePly(const std::string& bytes, const std::string& name) {
  const auto error = [&](const std::string& what) { return Status::Error(name + ": " + what); };
  if (bytes.rfind("ply\n", 0) != 0) return error("not a PLY file (no 'ply' line)");
  const size_t end = bytes.find("end_header\n");
  if (end == std::string::npos) return error("no end_header line");
  Expected<PlyHeader> header = ParseHeader(bytes.substr(4, end - 4), name);
  if (!header.ok()) return header.status();
  if (header->format != "ascii" && header->format != "binary_little_endian")
    return error("format '" + header->format + "' is not read (ascii or binary_little_endian)");
  BodyReader body(bytes, end + std::strlen("end_header\n"), header->format != "ascii");
  PlyMesh mesh;
  for (const Element& e : header->elements) TS_RETURN_IF_ERROR(ReadElement(e, body, name, &mesh));
  const int n = static_cast<int>(mesh.vertices.size());
  const auto in_range = [n](int i) { return i >= 0 && i < n; };
  for (const auto& e : mesh.edges) {
    if (!in_range(e[0]) || !in_range(e[1])) return error("an edge names a missing vertex");
  }
  for (const auto& f : mesh.faces) {
    for (int i : f) {
      if (!in_range(i)) return error("a face names a missing vertex");
    }
  }
  return mesh;
}

Expected<PlyMesh> ReadPly(const std::filesystem::path& path) {
  Expected<std::string> bytes = ReadTextFile(path);
  if (!bytes.ok()) return bytes.status();
  return ParsePly(*bytes, path.string());
}

}  // namespace trisense::core
