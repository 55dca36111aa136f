#include "loaders/models/mesh_check.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"

namespace posebench {
namespace {

// A decimal number as assimp's fast_atof reads it in full: [-]digits[.digits][e[+-]digits]
// (digits on at least one side of the point). "inf", "nan", hex and '+' are refused.
bool IsDecimal(std::string_view t) {
  size_t i = 0;
  if (i < t.size() && t[i] == '-') ++i;
  size_t digits = 0;
  while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i, ++digits;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
    size_t exponent = 0;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i, ++exponent;
    if (exponent == 0) return false;
  }
  return i == t.size();
}

// An integer without '+' or leading zeros ("0" itself is fine), in int range: the OBJ importer
// counts a face index's digits to skip it, so "01" would put it out of step with the line.
std::optional<long long> StrictInt(std::string_view t) {
  const size_t start = !t.empty() && t[0] == '-' ? 1 : 0;
  if (t.size() == start || t.size() - start > 10) return std::nullopt;
  if (t[start] == '0' && t.size() > start + 1) return std::nullopt;
  for (size_t i = start; i < t.size(); ++i) {
    if (t[i] < '0' || t[i] > '9') return std::nullopt;
  }
  const std::optional<long long> v = ParseInt(t);
  if (!v || *v < INT32_MIN || *v > INT32_MAX) return std::nullopt;
  return v;
}

// Text lines split on '\n' (a '\r' before it is dropped). Control bytes other than tab, a NUL
// (assimp stops reading there) and a lone '\r' (a line end for assimp) are refused, and so is
// '\\' (assimp's OBJ reader joins a line ending in it with the next).
class Lines {
 public:
  Lines(std::string_view text, const std::string& source, int first_line)
      : text_(text), source_(source), line_(first_line - 1) {}
  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) {
      if (!at_end_) ++line_;  // errors at the end name the line after the last one
      at_end_ = true;
      return false;
    }
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    std::string_view l = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    for (const char c : l) {
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\t') || u == 0x7f || c == '\\') {
        Fail(fmt::format("expected text without control bytes or '\\', got byte 0x{:02x}", u));
      }
    }
    *line = l;
    return true;
  }
  [[noreturn]] void Fail(const std::string& expected) const {
    throw InputError(source_, fmt::format("line {}", line_), expected);
  }
  size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  const std::string& source_;
  int line_;
  size_t pos_ = 0;
  bool at_end_ = false;
};

std::vector<std::string_view> Tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

// ---- PLY ----

struct PlyType {
  const char* name;
  int bytes;
  bool integer;
};
constexpr std::array<PlyType, 16> kPlyTypes = {{{"char", 1, true},
                                                {"int8", 1, true},
                                                {"uchar", 1, true},
                                                {"uint8", 1, true},
                                                {"short", 2, true},
                                                {"int16", 2, true},
                                                {"ushort", 2, true},
                                                {"uint16", 2, true},
                                                {"int", 4, true},
                                                {"int32", 4, true},
                                                {"uint", 4, true},
                                                {"uint32", 4, true},
                                                {"float", 4, false},
                                                {"float32", 4, false},
                                                {"double", 8, false},
                                                {"float64", 8, false}}};

const PlyType* FindPlyType(std::string_view name) {
  for (const PlyType& t : kPlyTypes) {
    if (name == t.name) return &t;
  }
  return nullptr;
}
bool IsSigned(const PlyType& t) { return t.name[0] != 'u'; }

struct PlyProperty {
  std::string name;
  const PlyType* type = nullptr;        // the value's type (the items' type for a list)
  const PlyType* count_type = nullptr;  // a list's count type; null for a scalar
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
  int indices = -1;   // face: the vertex_indices (or vertex_index) list
  int texcoord = -1;  // face: the optional texcoord list (u v per corner, bop_toolkit)
};

// Assimp 5.2.5's PLY importer reads a face's texcoord values as pairs per corner, indexing the
// face's vertex indices without checking their count: the list must hold 2 values per corner.
std::string TexcoordExpected(long long corners, long long texcoords) {
  return fmt::format("expected a texcoord list of 2 values per corner ({}), got {}", 2 * corners,
                     texcoords);
}

// The longest header and the most properties accepted: BOP's headers are under 1 kB.
constexpr size_t kMaxPlyHeaderBytes = 65536;
constexpr size_t kMaxPlyProperties = 64;

constexpr const char* kPlyFaceExpected =
    "a face of 3 to 64 vertex indices, each below the vertex count";

// Binary little-endian value of type `t` at `p` (t.bytes available), as a double or an integer.
long long ReadLeInt(const unsigned char* p, const PlyType& t) {
  uint64_t u = 0;
  for (int b = t.bytes - 1; b >= 0; --b) u = (u << 8) | p[b];
  if (IsSigned(t) && t.bytes < 8 && (u >> (8 * t.bytes - 1)) != 0) {
    return static_cast<long long>(u) - (1LL << (8 * t.bytes));
  }
  return static_cast<long long>(u);
}

void CheckPlyBinary(std::string_view body, const std::vector<PlyElement>& elements,
                    const std::string& source) {
  const auto* data = reinterpret_cast<const unsigned char*>(body.data());
  size_t pos = 0;
  const long long vertices = elements[0].count;
  for (const PlyElement& e : elements) {
    for (long long i = 0; i < e.count; ++i) {
      // Formatted only for an error: a BOP model has a million elements.
      const auto where = [&] { return fmt::format("element {} {}", e.name, i); };
      long long corners = 0;
      long long texcoords = 0;
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        long long n = 1;
        if (prop.count_type != nullptr) {
          if (body.size() - pos < static_cast<size_t>(prop.count_type->bytes)) {
            throw InputError(source, where(), "expected the data the header declares, got the end");
          }
          n = ReadLeInt(data + pos, *prop.count_type);
          pos += static_cast<size_t>(prop.count_type->bytes);
          if (static_cast<int>(p) == e.indices) corners = n;
          if (static_cast<int>(p) == e.texcoord) texcoords = n;
          const bool is_indices = static_cast<int>(p) == e.indices;
          if (n < 0 || (is_indices && (n < 3 || n > kMaxMeshPolygonCorners))) {
            throw InputError(source, where(),
                             is_indices
                                 ? fmt::format("expected {}, got {} indices", kPlyFaceExpected, n)
                                 : fmt::format("expected a list length >= 0, got {}", n));
          }
        }
        const size_t bytes = static_cast<size_t>(n) * static_cast<size_t>(prop.type->bytes);
        if (body.size() - pos < bytes) {
          throw InputError(source, where(), "expected the data the header declares, got the end");
        }
        if (static_cast<int>(p) == e.indices) {
          for (long long k = 0; k < n; ++k) {
            const long long v =
                ReadLeInt(data + pos + static_cast<size_t>(k * prop.type->bytes), *prop.type);
            if (v < 0 || v >= vertices) {
              throw InputError(source, where(),
                               fmt::format("expected {}, got index {}", kPlyFaceExpected, v));
            }
          }
        }
        pos += bytes;
      }
      if (e.texcoord >= 0 && texcoords != 2 * corners) {
        throw InputError(source, where(), TexcoordExpected(corners, texcoords));
      }
    }
  }
}

void CheckPlyAscii(Lines& lines, const std::vector<PlyElement>& elements) {
  const long long vertices = elements[0].count;
  std::string_view line;
  for (const PlyElement& e : elements) {
    for (long long i = 0; i < e.count; ++i) {
      if (!lines.Next(&line)) {
        lines.Fail(fmt::format("expected element {} {} of {}, got the end of the file", e.name, i,
                               e.count));
      }
      const std::vector<std::string_view> tokens = Tokens(line);
      size_t t = 0;
      long long corners = 0;
      long long texcoords = 0;
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        long long n = 1;
        if (prop.count_type != nullptr) {
          const std::optional<long long> count =
              t < tokens.size() ? StrictInt(tokens[t]) : std::nullopt;
          const bool is_indices = static_cast<int>(p) == e.indices;
          if (!count || *count < 0 ||
              (is_indices && (*count < 3 || *count > kMaxMeshPolygonCorners))) {
            lines.Fail(fmt::format("element {} {}: expected {}", e.name, i,
                                   is_indices ? kPlyFaceExpected : "a list length >= 0"));
          }
          n = *count;
          ++t;
          if (static_cast<int>(p) == e.indices) corners = n;
          if (static_cast<int>(p) == e.texcoord) texcoords = n;
        }
        for (long long k = 0; k < n; ++k, ++t) {
          const bool ok =
              t < tokens.size() &&
              (prop.type->integer ? StrictInt(tokens[t]).has_value() : IsDecimal(tokens[t]));
          if (!ok) {
            lines.Fail(fmt::format("element {} {}: expected {} values, {} '{}' is not {}", e.name,
                                   i, e.properties.size(), prop.type->name, prop.name,
                                   prop.type->integer ? "an integer" : "a number"));
          }
          if (static_cast<int>(p) == e.indices) {
            const long long v = *StrictInt(tokens[t]);
            if (v < 0 || v >= vertices) {
              lines.Fail(fmt::format("element {} {}: expected {}, got index {}", e.name, i,
                                     kPlyFaceExpected, v));
            }
          }
        }
      }
      if (e.texcoord >= 0 && texcoords != 2 * corners) {
        lines.Fail(fmt::format("element face {}: {}", i, TexcoordExpected(corners, texcoords)));
      }
      if (t != tokens.size()) {
        lines.Fail(fmt::format("element {} {}: expected {} values, got {} more", e.name, i, t,
                               tokens.size() - t));
      }
    }
  }
  while (lines.Next(&line)) {
    if (!Tokens(line).empty()) lines.Fail("expected the end of the file after the last element");
  }
}

}  // namespace

MeshFormat DetectMeshFormat(std::string_view bytes, const std::string& extension,
                            const std::string& source) {
  const bool ply_magic = bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n";
  if (extension == "ply") {
    if (!ply_magic) throw InputError(source, "line 1", "expected the PLY magic line 'ply'");
    return MeshFormat::kPly;
  }
  if (extension == "obj") {
    if (ply_magic) throw InputError(source, "line 1", "expected a Wavefront OBJ, got a PLY file");
    return MeshFormat::kObj;
  }
  throw InputError(
      source, "",
      fmt::format("expected a mesh file named .ply or .obj, got extension '{}'", extension));
}

size_t CheckPly(std::string_view bytes, const std::string& source) {
  const size_t end = bytes.find("end_header");
  if (end == std::string_view::npos || end > kMaxPlyHeaderBytes) {
    throw InputError(source, "", "expected a PLY header ending in 'end_header' in its first 64 kB");
  }
  Lines lines(bytes, source, 1);
  std::string_view line;
  lines.Next(&line);  // "ply", checked by DetectMeshFormat
  std::vector<PlyElement> elements;
  bool binary = false;
  bool have_format = false;
  while (true) {
    if (!lines.Next(&line)) lines.Fail("expected 'end_header'");
    const std::vector<std::string_view> t = Tokens(line);
    if (t.empty() || line[0] == ' ' || line[0] == '\t') {
      lines.Fail("expected a PLY header line, starting with its keyword");
    }
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") {
      if (t.size() != 1) lines.Fail("expected 'end_header' alone on its line");
      break;
    }
    if (t[0] == "format") {
      if (have_format || t.size() != 3 || t[2] != "1.0" ||
          (t[1] != "ascii" && t[1] != "binary_little_endian")) {
        lines.Fail("expected one 'format ascii 1.0' or 'format binary_little_endian 1.0'");
      }
      have_format = true;
      binary = t[1] == "binary_little_endian";
    } else if (t[0] == "element") {
      const std::optional<long long> count = t.size() == 3 ? StrictInt(t[2]) : std::nullopt;
      const size_t index = elements.size();
      if (!count || *count < 0 || (index == 0 && t[1] != "vertex") ||
          (index == 1 && t[1] != "face") || index > 1) {
        lines.Fail("expected 'element vertex N', then optionally 'element face N' (N >= 0)");
      }
      elements.push_back(PlyElement{std::string(t[1]), *count, {}, -1, -1});
    } else if (t[0] == "property") {
      if (elements.empty()) lines.Fail("expected 'element' before 'property'");
      PlyElement& e = elements.back();
      PlyProperty prop;
      if (t.size() == 3 && FindPlyType(t[1]) != nullptr) {
        prop.type = FindPlyType(t[1]);
        prop.name = std::string(t[2]);
      } else if (t.size() == 5 && t[1] == "list" && FindPlyType(t[2]) != nullptr &&
                 FindPlyType(t[2])->integer && FindPlyType(t[3]) != nullptr) {
        prop.count_type = FindPlyType(t[2]);
        prop.type = FindPlyType(t[3]);
        prop.name = std::string(t[4]);
      } else {
        lines.Fail("expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      for (const PlyProperty& other : e.properties) {
        if (other.name == prop.name)
          lines.Fail(fmt::format("expected each property once, got '{}' twice", prop.name));
      }
      if (e.properties.size() >= kMaxPlyProperties) {
        lines.Fail(fmt::format("expected at most {} properties", kMaxPlyProperties));
      }
      const bool is_indices =
          e.name == "face" && (prop.name == "vertex_indices" || prop.name == "vertex_index");
      if (is_indices) {
        if (e.indices >= 0 || prop.count_type == nullptr || !prop.type->integer) {
          lines.Fail("expected one 'property list COUNT_TYPE INT_TYPE vertex_indices'");
        }
        e.indices = static_cast<int>(e.properties.size());
      } else if (e.name == "face" && prop.name == "texcoord") {
        if (prop.count_type == nullptr)
          lines.Fail("expected 'property list COUNT_TYPE TYPE texcoord'");
        e.texcoord = static_cast<int>(e.properties.size());
      } else if (e.name == "vertex" && prop.count_type != nullptr) {
        lines.Fail("expected scalar vertex properties, got a list");
      }
      e.properties.push_back(std::move(prop));
    } else {
      lines.Fail(
          fmt::format("expected format, element, property, comment or end_header, got '{}'", t[0]));
    }
  }
  if (!have_format || elements.empty()) {
    lines.Fail("expected a 'format' line and 'element vertex N' before 'end_header'");
  }
  for (const char* axis : {"x", "y", "z"}) {
    bool found = false;
    for (const PlyProperty& p : elements[0].properties) found = found || p.name == axis;
    if (!found) lines.Fail(fmt::format("expected a vertex property '{}'", axis));
  }
  if (elements.size() > 1 && elements[1].indices < 0) {
    lines.Fail("expected a face property 'list COUNT_TYPE INT_TYPE vertex_indices'");
  }
  if (binary) {
    const size_t body = std::min(lines.offset(), bytes.size());
    CheckPlyBinary(bytes.substr(body), elements, source);
    return body;
  }
  CheckPlyAscii(lines, elements);
  return std::string_view::npos;
}

std::string CheckObj(std::string_view bytes, const std::string& source) {
  Lines lines(bytes, source, 1);
  std::string out;
  out.reserve(bytes.size());
  std::string_view line;
  long long counts[3] = {0, 0, 0};  // v, vt, vn defined so far
  int form = -1;  // the corners' form, the same for every face: bit 1 uv, 2 normal
  while (lines.Next(&line)) {
    const std::vector<std::string_view> t = Tokens(line);
    if (t.empty() || t[0][0] == '#') {
      out.append(line).push_back('\n');
      continue;
    }
    // Assimp picks a statement by the line's first byte and skips a line starting with a space.
    if (line[0] == ' ' || line[0] == '\t')
      lines.Fail("expected a statement at the start of the line");
    const std::string_view key = t[0];
    if (key == "v" || key == "vt" || key == "vn") {
      const bool ok_size = key == "v"    ? (t.size() == 4 || t.size() == 7)
                           : key == "vt" ? (t.size() == 3 || t.size() == 4)
                                         : t.size() == 4;
      bool ok = ok_size;
      for (size_t i = 1; ok && i < t.size(); ++i) ok = IsDecimal(t[i]);
      if (!ok) {
        lines.Fail(fmt::format("expected '{}' and {} numbers", key,
                               key == "v"    ? "3 (or 6, with a colour)"
                               : key == "vt" ? "2 or 3"
                                             : "3"));
      }
      ++counts[key == "v" ? 0 : key == "vt" ? 1 : 2];
    } else if (key == "f") {
      if (t.size() < 4 || t.size() > kMaxMeshPolygonCorners + 1) {
        lines.Fail(fmt::format("expected 'f' and 3 to {} corners, got {}", kMaxMeshPolygonCorners,
                               t.size() - 1));
      }
      for (size_t c = 1; c < t.size(); ++c) {
        const std::vector<std::string_view> parts = Split(t[c], '/');
        const int corner_form = parts.size() == 1   ? 0
                                : parts.size() == 2 ? 1
                                : parts.size() == 3 ? (parts[1].empty() ? 2 : 3)
                                                    : -1;
        if (form < 0) form = corner_form;
        if (corner_form < 0 || corner_form != form) {
          lines.Fail(
              fmt::format("expected every face corner as v, v/vt, v//vn or v/vt/vn, the "
                          "same in every face, got '{}'",
                          t[c]));
        }
        for (size_t k = 0; k < parts.size(); ++k) {
          if (k == 1 && corner_form == 2) continue;
          const std::optional<long long> index = StrictInt(parts[k]);
          const long long n = counts[k];
          if (!index || *index == 0 || *index > n || *index < -n) {
            const char* kind = k == 0 ? "vertex" : k == 1 ? "uv" : "normal";
            if (n == 0) lines.Fail(fmt::format("expected a {} defined above '{}'", kind, t[c]));
            lines.Fail(fmt::format("expected {} indices from 1 to {} or -{} to -1, got '{}'", kind,
                                   n, n, parts[k]));
          }
        }
      }
    } else if (key == "mtllib") {
      continue;  // not passed on: assimp would open the file it names
    } else if (key == "g" || key == "o" || key == "s" || key == "usemtl") {
      // names (and smoothing groups): no numbers for assimp to trust
    } else {
      lines.Fail(
          fmt::format("expected an OBJ statement (v, vt, vn, f, g, o, s, usemtl, mtllib) "
                      "or a comment, got '{}'",
                      key.substr(0, 32)));
    }
    out.append(line).push_back('\n');
  }
  return out;
}

}  // namespace posebench
