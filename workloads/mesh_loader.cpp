// LoadMesh: file bytes (decompressed from .xz if needed) -> a check of the
// file's own structure ("census") -> OpenMesh's reader into a polygon-soup
// importer -> a comparison of what OpenMesh delivered with the census ->
// fan triangulation and normals.
//
// Why a census before OpenMesh: its readers skip what they cannot parse
// without saying so (an OBJ "v" line holding "nan", a face with a repeated
// vertex, a degenerate STL facet) and read past a short file with stale
// values. Checking the file first gives an error with a line number instead
// of a quietly different mesh, and bounds every count OpenMesh will loop over
// by the size of the data.
//
// Why a soup importer instead of OpenMesh's TriMesh: OpenMesh's ImporterT
// drops faces with invalid or repeated indices, and gives a face that would
// make the half-edge structure non-manifold its own copies of its vertices.
// The driver wants the file's vertices and faces as they are, so the
// importer records them without building any topology.
#include "workloads/mesh_loader.h"

#include <lzma.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "core/check.h"

namespace vpsim {
namespace {

using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::Vec2f;
using OpenMesh::Vec3d;
using OpenMesh::Vec3f;
using OpenMesh::Vec3uc;
using OpenMesh::Vec4f;
using OpenMesh::Vec4uc;
using OpenMesh::VertexHandle;
using OpenMesh::Attributes::StatusInfo;

enum class Format { kPly, kObj, kOff, kStl };

// ---------------------------------------------------------------------------
// Text helpers.

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' ||
         c == '\f';
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && IsSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsSpace(text.back())) text.remove_suffix(1);
  return text;
}

void SplitTokens(std::string_view line, std::vector<std::string_view>* tokens) {
  tokens->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !IsSpace(line[i])) ++i;
    if (i > start) tokens->push_back(line.substr(start, i - start));
  }
}

std::string Lower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return lower;
}

// A token for an error message: quoted, and cut short so that a binary file
// read as text does not flood the message.
std::string Quote(std::string_view token) {
  constexpr size_t kMaxShown = 40;
  std::string shown;
  for (char c : token.substr(0, kMaxShown)) {
    const bool printable = c >= 0x20 && c < 0x7f;
    shown.push_back(printable ? c : '?');
  }
  if (token.size() > kMaxShown) shown += "...";
  return "'" + shown + "'";
}

// Lines of a text, without their "\n" or "\r\n", numbered from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  bool Next(std::string_view* line) {
    if (offset_ >= text_.size()) return false;
    const size_t end = text_.find('\n', offset_);
    const size_t stop = end == std::string_view::npos ? text_.size() : end;
    *line = text_.substr(offset_, stop - offset_);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    offset_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++line_number_;
    return true;
  }

  // Next line with something other than white space on it.
  bool NextNonBlank(std::string_view* line) {
    while (Next(line)) {
      if (!Trim(*line).empty()) return true;
    }
    return false;
  }

  size_t line_number() const { return line_number_; }
  size_t offset() const { return offset_; }

 private:
  std::string_view text_;
  size_t offset_ = 0;
  size_t line_number_ = 0;
};

enum class NumberStatus { kOk, kNotANumber, kNonFinite };

// Locale-independent, whole-token parse. Accepts what the readers' iostream
// extraction accepts plus "nan"/"inf", which must be recognised to be
// rejected by name. A value too large for T is reported non-finite (it would
// be inf); one too small becomes 0, as strtod makes it.
template <typename T>
NumberStatus ParseReal(std::string_view token, T* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, *value);
  if (error == std::errc::result_out_of_range) {
    const std::string lower = Lower(token);
    if (lower.find("e-") != std::string::npos) {
      *value = 0;
      return NumberStatus::kOk;
    }
    return NumberStatus::kNonFinite;
  }
  if (error != std::errc() || stop != end || token.empty()) {
    return NumberStatus::kNotANumber;
  }
  return std::isfinite(*value) ? NumberStatus::kOk : NumberStatus::kNonFinite;
}

bool ParseInteger(std::string_view token, int64_t* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, *value);
  return error == std::errc() && stop == end && !token.empty();
}

std::string LineTag(size_t line_number) {
  return "line " + std::to_string(line_number) + ": ";
}

// "vertex 3 has a non-finite value 'nan'" and the like, for the numbers of
// a line describing `element` (a vertex, an OBJ normal); empty when all
// `count` numbers from `first` are fine.
std::string CheckNumbers(const std::vector<std::string_view>& tokens,
                         size_t first, size_t count,
                         const std::string& element) {
  if (tokens.size() < first + count) {
    return element + " needs " + std::to_string(count) +
           " numbers, the line has " +
           std::to_string(tokens.size() - std::min(first, tokens.size()));
  }
  for (size_t i = first; i < first + count; ++i) {
    double value = 0.0;
    switch (ParseReal(tokens[i], &value)) {
      case NumberStatus::kOk:
        break;
      case NumberStatus::kNotANumber:
        return element + ": " + Quote(tokens[i]) + " is not a number";
      case NumberStatus::kNonFinite:
        return element + " has a non-finite value " + Quote(tokens[i]);
    }
  }
  return "";
}

std::string Vertex(size_t index) { return "vertex " + std::to_string(index); }

// Checks one polygon's corner list against the vertex count; empty if fine.
std::string CheckCorners(const std::vector<int64_t>& corners,
                         size_t vertex_count, size_t face) {
  const std::string name = "face " + std::to_string(face);
  if (corners.size() < 3) {
    return name + " has " + std::to_string(corners.size()) +
           " corners; a face needs at least 3";
  }
  for (size_t i = 0; i < corners.size(); ++i) {
    if (corners[i] < 0 || static_cast<uint64_t>(corners[i]) >= vertex_count) {
      return name + " references vertex " + std::to_string(corners[i]) +
             ", but the file has " + std::to_string(vertex_count) +
             " vertices (valid: 0.." +
             std::to_string(static_cast<int64_t>(vertex_count) - 1) + ")";
    }
    for (size_t j = 0; j < i; ++j) {
      if (corners[j] == corners[i]) {
        return name + " uses vertex " + std::to_string(corners[i]) + " twice";
      }
    }
  }
  return "";
}

// ---------------------------------------------------------------------------
// Census: what the file itself says it holds.

struct Census {
  size_t vertex_count = 0;
  // False for STL, whose corners OpenMesh merges into vertices.
  bool vertex_count_exact = true;
  size_t face_count = 0;
  // STL only: OpenMesh's stream reader needs to be told which variant.
  bool binary = false;
};

Status CensusObj(std::string_view text, Census* census) {
  // OpenMesh reads every "v" and "vn" before any "f", so a face may name a
  // vertex defined further down; count them first.
  size_t total_vertices = 0;
  size_t total_normals = 0;
  std::vector<std::string_view> tokens;
  {
    LineReader lines(text);
    std::string_view line;
    while (lines.Next(&line)) {
      SplitTokens(line, &tokens);
      if (tokens.empty()) continue;
      if (tokens[0] == "v") ++total_vertices;
      if (tokens[0] == "vn") ++total_normals;
    }
  }
  LineReader lines(text);
  std::string_view line;
  size_t vertices = 0;
  size_t normals = 0;
  size_t faces = 0;
  std::vector<int64_t> corners;
  while (lines.Next(&line)) {
    SplitTokens(line, &tokens);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    if (tokens[0] == "v") {
      const std::string problem = CheckNumbers(tokens, 1, 3, Vertex(vertices));
      if (!problem.empty()) {
        return Status::Error(LineTag(lines.line_number()) + problem);
      }
      ++vertices;
    } else if (tokens[0] == "vn") {
      // OpenMesh skips a "vn" it cannot parse, which would hand every later
      // corner the next normal in the file.
      const std::string problem =
          CheckNumbers(tokens, 1, 3, "normal " + std::to_string(normals));
      if (!problem.empty()) {
        return Status::Error(LineTag(lines.line_number()) + problem);
      }
      ++normals;
    } else if (tokens[0] == "f") {
      corners.clear();
      for (size_t i = 1; i < tokens.size(); ++i) {
        // "v", "v/vt", "v//vn" or "v/vt/vn": the vertex is the first field.
        const std::string_view field = tokens[i].substr(0, tokens[i].find('/'));
        int64_t value = 0;
        if (!ParseInteger(field, &value) || value == 0) {
          return Status::Error(
              LineTag(lines.line_number()) + "face " + std::to_string(faces) +
              ": " + Quote(tokens[i]) +
              " is not a vertex reference (OBJ numbers vertices from 1, or "
              "from -1 backwards)");
        }
        // Negative references count back from the vertices read so far,
        // as OpenMesh resolves them.
        corners.push_back(value > 0 ? value - 1
                                    : static_cast<int64_t>(vertices) + value);
        // OpenMesh skips a normal reference outside the "vn" list with only a
        // message, leaving the vertex without the file's normal.
        const size_t second_slash = tokens[i].find('/', field.size() + 1);
        if (field.size() < tokens[i].size() &&
            second_slash != std::string::npos &&
            second_slash + 1 < tokens[i].size()) {
          int64_t normal = 0;
          int64_t resolved = -1;
          if (ParseInteger(tokens[i].substr(second_slash + 1), &normal) &&
              normal != 0) {
            resolved = normal > 0 ? normal - 1
                                  : static_cast<int64_t>(normals) + normal;
          }
          if (resolved < 0 ||
              static_cast<uint64_t>(resolved) >= total_normals) {
            return Status::Error(
                LineTag(lines.line_number()) + "face " + std::to_string(faces) +
                ": the normal reference in " + Quote(tokens[i]) +
                " is not one of the " + std::to_string(total_normals) +
                " normals of the file");
          }
        }
      }
      const std::string problem = CheckCorners(corners, total_vertices, faces);
      if (!problem.empty()) {
        return Status::Error(
            LineTag(lines.line_number()) + problem +
            " (vertices numbered from 0: OBJ's 1 is vertex 0)");
      }
      ++faces;
    }
  }
  census->vertex_count = vertices;
  census->face_count = faces;
  return Status::Ok();
}

uint32_t ReadLittleEndian32(std::string_view bytes, size_t offset) {
  uint32_t value = 0;
  for (size_t i = 0; i < 4; ++i) {
    value |=
        static_cast<uint32_t>(static_cast<unsigned char>(bytes[offset + i]))
        << (8 * i);
  }
  return value;
}

Status CensusOff(std::string_view text, Census* census) {
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  lines.Next(&line);  // OpenMesh takes the first line as the header, always.
  SplitTokens(line, &tokens);
  // [ST][C][N][4][n]OFF [BINARY], as OpenMesh's OFF reader knows it.
  std::string_view keyword = tokens.empty() ? std::string_view() : tokens[0];
  bool has_normals = false;
  if (keyword.substr(0, 2) == "ST") keyword.remove_prefix(2);
  if (keyword.substr(0, 1) == "C") keyword.remove_prefix(1);
  if (keyword.substr(0, 1) == "N") {
    has_normals = true;
    keyword.remove_prefix(1);
  }
  if (keyword.substr(0, 1) == "4" || keyword.substr(0, 1) == "n") {
    return Status::Error("line 1: " + Quote(tokens[0]) +
                         ": homogeneous (4OFF) and n-dimensional (nOFF) files "
                         "are not supported");
  }
  if (keyword != "OFF") {
    return Status::Error("line 1: not an OFF file: the first line is " +
                         Quote(Trim(line)) + ", expected OFF");
  }
  const bool binary = tokens.size() >= 2 && tokens[1] == "BINARY";
  if (tokens.size() > (binary ? 2u : 1u)) {
    return Status::Error(
        "line 1: " + Quote(Trim(line)) +
        ": the counts must be on the line after the OFF keyword (OpenMesh "
        "reads the first line as the header only)");
  }
  const size_t floats_per_vertex = has_normals ? 6 : 3;
  if (binary) {
    const std::string_view data = text.substr(lines.offset());
    if (data.size() < 12) {
      return Status::Error("binary OFF data ends inside the counts");
    }
    const uint64_t vertex_count = ReadLittleEndian32(data, 0);
    const uint64_t face_count = ReadLittleEndian32(data, 4);
    // The least the declared elements can take (triangles, no colours):
    // bounds OpenMesh's loops by the data actually there.
    const uint64_t least =
        12 + vertex_count * floats_per_vertex * 4 + face_count * 4 * 4;
    if (least > data.size()) {
      return Status::Error(
          "binary OFF data is truncated: " + std::to_string(vertex_count) +
          " vertices and " + std::to_string(face_count) +
          " faces need at least " + std::to_string(least) +
          " bytes after the header, the file has " +
          std::to_string(data.size()));
    }
    census->vertex_count = vertex_count;
    census->face_count = face_count;
    return Status::Ok();
  }
  if (!lines.NextNonBlank(&line)) {
    return Status::Error("the file ends before the vertex and face counts");
  }
  SplitTokens(line, &tokens);
  const size_t counts_line = lines.line_number();
  int64_t counts[3] = {0, 0, 0};
  if (tokens.size() != 3 || !ParseInteger(tokens[0], &counts[0]) ||
      !ParseInteger(tokens[1], &counts[1]) ||
      !ParseInteger(tokens[2], &counts[2]) || counts[0] < 0 || counts[1] < 0 ||
      counts[2] < 0) {
    return Status::Error(LineTag(counts_line) + Quote(Trim(line)) +
                         ": expected three counts, 'vertices faces edges'");
  }
  const size_t vertex_count = static_cast<size_t>(counts[0]);
  const size_t face_count = static_cast<size_t>(counts[1]);
  const std::string declared = "the header (line " +
                               std::to_string(counts_line) + ") declares " +
                               std::to_string(vertex_count) + " vertices and " +
                               std::to_string(face_count) + " faces";
  for (size_t v = 0; v < vertex_count; ++v) {
    if (!lines.NextNonBlank(&line)) {
      return Status::Error(declared + ", but the file ends after " +
                           std::to_string(v) + " vertices");
    }
    SplitTokens(line, &tokens);
    if (tokens[0].front() == '#') {
      return Status::Error(LineTag(lines.line_number()) +
                           "a comment inside the vertex data (OpenMesh's OFF "
                           "reader does not skip comments there)");
    }
    const std::string problem =
        CheckNumbers(tokens, 0, floats_per_vertex, Vertex(v));
    if (!problem.empty()) {
      return Status::Error(LineTag(lines.line_number()) + problem);
    }
  }
  std::vector<int64_t> corners;
  for (size_t f = 0; f < face_count; ++f) {
    if (!lines.NextNonBlank(&line)) {
      return Status::Error(declared + ", but the file ends after " +
                           std::to_string(f) + " faces");
    }
    SplitTokens(line, &tokens);
    int64_t corner_count = 0;
    if (!ParseInteger(tokens[0], &corner_count) || corner_count < 0 ||
        static_cast<uint64_t>(corner_count) > tokens.size() - 1) {
      return Status::Error(LineTag(lines.line_number()) + "face " +
                           std::to_string(f) + ": " + Quote(Trim(line)) +
                           " is not 'n' followed by n vertex indices");
    }
    corners.clear();
    for (size_t i = 1; i <= static_cast<size_t>(corner_count); ++i) {
      int64_t index = 0;
      if (!ParseInteger(tokens[i], &index)) {
        return Status::Error(LineTag(lines.line_number()) + "face " +
                             std::to_string(f) + ": " + Quote(tokens[i]) +
                             " is not a vertex index");
      }
      corners.push_back(index);
    }
    const std::string problem = CheckCorners(corners, vertex_count, f);
    if (!problem.empty()) {
      return Status::Error(LineTag(lines.line_number()) + problem);
    }
  }
  census->vertex_count = vertex_count;
  census->face_count = face_count;
  return Status::Ok();
}

struct PlyProperty {
  bool is_list = false;
  size_t size_bytes = 0;        // scalar, or a list's entries
  size_t count_size_bytes = 0;  // a list's length field
  std::string name;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

size_t PlyTypeSize(std::string_view type) {
  static constexpr std::pair<std::string_view, size_t> kTypes[] = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},
      {"short", 2}, {"ushort", 2},  {"int16", 2},  {"uint16", 2},
      {"int", 4},   {"uint", 4},    {"int32", 4},  {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : kTypes) {
    if (name == type) return size;
  }
  return 0;
}

Status CensusPly(std::string_view text, Census* census) {
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  if (!lines.Next(&line) || Trim(line) != "ply") {
    return Status::Error("line 1: not a PLY file: the first line is " +
                         Quote(Trim(line)) + ", expected 'ply'");
  }
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (!ended && lines.Next(&line)) {
    SplitTokens(line, &tokens);
    const std::string where = LineTag(lines.line_number());
    if (tokens.empty() || tokens[0] == "comment" || tokens[0] == "obj_info") {
      continue;
    }
    if (tokens[0] == "end_header") {
      ended = true;
    } else if (tokens[0] == "format" && tokens.size() == 3) {
      format = std::string(tokens[1]);
      if (format != "ascii" && format != "binary_little_endian" &&
          format != "binary_big_endian") {
        return Status::Error(where + "unknown PLY format " + Quote(format));
      }
      // OpenMesh reads the version with operator>> into a float; a token
      // that does not parse leaves its stream failed and its header loop
      // spinning on the same keyword, writing a warning each time, until
      // memory runs out (fuzz_mesh_loader, session 3). The PLY format
      // defines only version 1.0.
      double version = 0.0;
      if (ParseReal(tokens[2], &version) != NumberStatus::kOk ||
          version != 1.0) {
        return Status::Error(where + "unsupported PLY version " +
                             Quote(tokens[2]) +
                             ": the format defines only 1.0");
      }
    } else if (tokens[0] == "element" && tokens.size() == 3) {
      PlyElement element;
      element.name = std::string(tokens[1]);
      int64_t count = 0;
      if (!ParseInteger(tokens[2], &count) || count < 0) {
        return Status::Error(where + "bad element count " + Quote(tokens[2]));
      }
      // OpenMesh reads the count into an unsigned int; a larger one fails
      // its stream the same way a bad version does.
      if (count > int64_t{std::numeric_limits<uint32_t>::max()}) {
        return Status::Error(where + "element count " + Quote(tokens[2]) +
                             " is over 2^32 - 1, the most a PLY reader "
                             "takes");
      }
      element.count = static_cast<uint64_t>(count);
      elements.push_back(std::move(element));
    } else if (tokens[0] == "property" && !elements.empty() &&
               (tokens.size() == 3 ||
                (tokens.size() == 5 && tokens[1] == "list"))) {
      PlyProperty property;
      property.is_list = tokens.size() == 5;
      property.size_bytes = PlyTypeSize(tokens[property.is_list ? 3 : 1]);
      property.count_size_bytes = property.is_list ? PlyTypeSize(tokens[2]) : 0;
      property.name = std::string(tokens.back());
      if (property.size_bytes == 0 ||
          (property.is_list && property.count_size_bytes == 0)) {
        return Status::Error(where + "unknown property type in " +
                             Quote(Trim(line)));
      }
      elements.back().properties.push_back(std::move(property));
    } else {
      return Status::Error(where + "unexpected PLY header line " +
                           Quote(Trim(line)));
    }
  }
  if (!ended) return Status::Error("the PLY header has no end_header line");
  if (format.empty()) return Status::Error("the PLY header has no format line");
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const PlyElement& element : elements) {
    if (element.name == "vertex" && vertex == nullptr) vertex = &element;
    if (element.name == "face" && face == nullptr) face = &element;
  }
  if (vertex == nullptr) {
    return Status::Error("the PLY header declares no vertex element");
  }
  for (const char* axis : {"x", "y", "z"}) {
    const bool found = std::any_of(
        vertex->properties.begin(), vertex->properties.end(),
        [axis](const PlyProperty& p) { return !p.is_list && p.name == axis; });
    if (!found) {
      return Status::Error(std::string("the PLY vertex element has no '") +
                           axis + "' property");
    }
  }
  census->vertex_count = vertex->count;
  census->face_count = face == nullptr ? 0 : face->count;

  const std::string_view data = text.substr(lines.offset());
  if (format != "ascii") {
    // The least the declared elements can take (lists empty): bounds
    // OpenMesh's loops by the data actually there.
    uint64_t remaining = data.size();
    for (const PlyElement& element : elements) {
      uint64_t least_each = 0;
      for (const PlyProperty& p : element.properties) {
        least_each += p.is_list ? p.count_size_bytes : p.size_bytes;
      }
      if (least_each != 0 && element.count > remaining / least_each) {
        return Status::Error(
            "binary PLY data is truncated: the header declares " +
            std::to_string(element.count) + " " + element.name +
            " elements of at least " + std::to_string(least_each) +
            " bytes each, but only " + std::to_string(remaining) +
            " bytes are left for them");
      }
      remaining -= element.count * least_each;
    }
    return Status::Ok();
  }
  // ASCII: one element per line, as every PLY writer puts them.
  for (const PlyElement& element : elements) {
    const bool is_vertex = &element == vertex;
    const bool is_index_list = &element == face &&
                               element.properties.size() == 1 &&
                               element.properties[0].is_list;
    std::vector<int64_t> corners;
    for (uint64_t i = 0; i < element.count; ++i) {
      if (!lines.NextNonBlank(&line)) {
        return Status::Error("the header declares " +
                             std::to_string(element.count) + " " +
                             element.name +
                             " elements, but the data ends at "
                             "line " +
                             std::to_string(lines.line_number()) + " after " +
                             std::to_string(i) + " of them");
      }
      SplitTokens(line, &tokens);
      const std::string where = LineTag(lines.line_number());
      if (is_vertex) {
        // Every value of a vertex must be finite, not only x, y, z: a
        // non-finite normal or colour is as wrong.
        const bool has_list =
            std::any_of(element.properties.begin(), element.properties.end(),
                        [](const PlyProperty& p) { return p.is_list; });
        const std::string problem = CheckNumbers(
            tokens, 0, has_list ? tokens.size() : element.properties.size(),
            Vertex(i));
        if (!problem.empty()) return Status::Error(where + problem);
      } else if (is_index_list) {
        int64_t corner_count = 0;
        if (!ParseInteger(tokens[0], &corner_count) || corner_count < 0 ||
            static_cast<uint64_t>(corner_count) != tokens.size() - 1) {
          return Status::Error(where + "face " + std::to_string(i) + ": " +
                               Quote(Trim(line)) +
                               " is not 'n' followed by n vertex indices");
        }
        corners.clear();
        for (size_t k = 1; k < tokens.size(); ++k) {
          int64_t index = 0;
          if (!ParseInteger(tokens[k], &index)) {
            return Status::Error(where + "face " + std::to_string(i) + ": " +
                                 Quote(tokens[k]) + " is not a vertex index");
          }
          corners.push_back(index);
        }
        const std::string problem =
            CheckCorners(corners, static_cast<size_t>(vertex->count), i);
        if (!problem.empty()) return Status::Error(where + problem);
      }
    }
  }
  return Status::Ok();
}

using Corner = std::array<float, 3>;

// OpenMesh's STL reader merges corners that compare equal within FLT_MIN per
// axis and drops a facet whose corners merge; this mirrors its test.
bool SameCorner(const Corner& a, const Corner& b) {
  for (size_t axis = 0; axis < 3; ++axis) {
    if (std::fabs(a[axis] - b[axis]) > std::numeric_limits<float>::min()) {
      return false;
    }
  }
  return true;
}

std::string CheckFacet(const Corner (&corners)[3], size_t facet) {
  for (size_t i = 0; i < 3; ++i) {
    for (size_t j = i + 1; j < 3; ++j) {
      if (SameCorner(corners[i], corners[j])) {
        return "facet " + std::to_string(facet) + " is degenerate: corners " +
               std::to_string(i) + " and " + std::to_string(j) +
               " are at the same position (OpenMesh would drop it)";
      }
    }
  }
  return "";
}

Status CensusStl(std::string_view bytes, Census* census) {
  census->vertex_count_exact = false;
  if (bytes.size() >= 84) {
    const uint64_t facets = ReadLittleEndian32(bytes, 80);
    if (84 + 50 * facets == bytes.size()) {
      census->binary = true;
      census->face_count = facets;
      for (size_t f = 0; f < facets; ++f) {
        const size_t record = 84 + 50 * f;
        Corner corners[3];
        for (size_t c = 0; c < 3; ++c) {
          for (size_t axis = 0; axis < 3; ++axis) {
            // Skip the facet normal (12 bytes) to corner c's axis.
            const uint32_t raw =
                ReadLittleEndian32(bytes, record + 12 + 12 * c + 4 * axis);
            std::memcpy(&corners[c][axis], &raw, sizeof(float));
            if (!std::isfinite(corners[c][axis])) {
              return Status::Error("facet " + std::to_string(f) + " (byte " +
                                   std::to_string(record) +
                                   ") has a non-finite corner coordinate");
            }
          }
        }
        const std::string problem = CheckFacet(corners, f);
        if (!problem.empty()) return Status::Error(problem);
      }
      return Status::Ok();
    }
  }
  if (Lower(Trim(bytes.substr(0, 512))).rfind("solid", 0) != 0) {
    std::string reason =
        "neither an ASCII STL (it does not start with 'solid') nor a binary "
        "STL";
    if (bytes.size() >= 84) {
      const uint64_t facets = ReadLittleEndian32(bytes, 80);
      reason += " (its header declares " + std::to_string(facets) +
                " triangles, which take " + std::to_string(84 + 50 * facets) +
                " bytes; the file has " + std::to_string(bytes.size()) + ")";
    } else {
      reason += " (shorter than the 84-byte binary header)";
    }
    return Status::Error(reason);
  }
  // OpenMesh starts a facet at any line containing "outer" or "OUTER" and
  // takes the next three lines as its corners.
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> tokens;
  size_t facets = 0;
  while (lines.Next(&line)) {
    const std::string_view trimmed = Trim(line);
    if (trimmed.find("outer") == std::string_view::npos &&
        trimmed.find("OUTER") == std::string_view::npos) {
      SplitTokens(trimmed, &tokens);
      if (!tokens.empty() && Lower(tokens[0]) == "vertex") {
        return Status::Error(LineTag(lines.line_number()) +
                             "a vertex outside the three of a facet's outer "
                             "loop (STL facets are triangles)");
      }
      continue;
    }
    Corner corners[3];
    for (size_t c = 0; c < 3; ++c) {
      if (!lines.Next(&line)) {
        return Status::Error("the file ends inside facet " +
                             std::to_string(facets));
      }
      SplitTokens(line, &tokens);
      const std::string where = LineTag(lines.line_number()) + "facet " +
                                std::to_string(facets) + " corner " +
                                std::to_string(c) + ": ";
      if (tokens.size() != 4 || Lower(tokens[0]) != "vertex") {
        return Status::Error(where + "expected 'vertex x y z', found " +
                             Quote(Trim(line)));
      }
      for (size_t axis = 0; axis < 3; ++axis) {
        switch (ParseReal(tokens[1 + axis], &corners[c][axis])) {
          case NumberStatus::kOk:
            break;
          case NumberStatus::kNotANumber:
            return Status::Error(where + Quote(tokens[1 + axis]) +
                                 " is not a number");
          case NumberStatus::kNonFinite:
            return Status::Error(where + "non-finite coordinate " +
                                 Quote(tokens[1 + axis]));
        }
      }
    }
    const std::string problem = CheckFacet(corners, facets);
    if (!problem.empty()) {
      return Status::Error(LineTag(lines.line_number()) + problem);
    }
    ++facets;
  }
  census->face_count = facets;
  return Status::Ok();
}

// ---------------------------------------------------------------------------
// Input bytes.

Status ReadFileBytes(const std::string& path, std::string* bytes) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(
      std::fopen(path.c_str(), "rb"), &std::fclose);
  if (file == nullptr) {
    return Status::Error(
        "cannot open the file: " +
        std::error_code(errno, std::generic_category()).message());
  }
  struct stat info {};
  if (fstat(fileno(file.get()), &info) != 0) {
    return Status::Error(
        "cannot stat the file: " +
        std::error_code(errno, std::generic_category()).message());
  }
  if (!S_ISREG(info.st_mode)) return Status::Error("not a regular file");
  const uint64_t size = static_cast<uint64_t>(info.st_size);
  if (size > kMaxMeshFileBytes) {
    return Status::Error("the file has " + std::to_string(size) +
                         " bytes, more than the limit of " +
                         std::to_string(kMaxMeshFileBytes));
  }
  bytes->resize(static_cast<size_t>(size));
  const size_t read = std::fread(bytes->data(), 1, bytes->size(), file.get());
  if (read != bytes->size() || std::ferror(file.get())) {
    return Status::Error("read error after " + std::to_string(read) + " of " +
                         std::to_string(size) + " bytes");
  }
  return Status::Ok();
}

std::string LzmaReason(lzma_ret code) {
  switch (code) {
    case LZMA_FORMAT_ERROR:
      return "not in .xz format (bad magic bytes)";
    case LZMA_OPTIONS_ERROR:
      return "unsupported .xz options";
    case LZMA_DATA_ERROR:
      return "corrupt .xz data (integrity check failed)";
    case LZMA_BUF_ERROR:
      return "truncated .xz data (the stream ends early)";
    case LZMA_MEM_ERROR:
      return "out of memory while decompressing";
    case LZMA_MEMLIMIT_ERROR:
      return "the decompressor's memory limit was reached";
    default:
      return "liblzma error " + std::to_string(static_cast<int>(code));
  }
}

Status DecompressXz(std::string_view compressed, std::string* out) {
  lzma_stream stream = LZMA_STREAM_INIT;
  // CONCATENATED: `xz` may write several streams into one file.
  lzma_ret code = lzma_stream_decoder(&stream, UINT64_MAX, LZMA_CONCATENATED);
  if (code != LZMA_OK) {
    return Status::Error("cannot start the .xz decoder: " + LzmaReason(code));
  }
  const std::unique_ptr<lzma_stream, void (*)(lzma_stream*)> cleanup(&stream,
                                                                     &lzma_end);
  stream.next_in = reinterpret_cast<const uint8_t*>(compressed.data());
  stream.avail_in = compressed.size();
  std::string result;
  result.resize(std::min(kMaxMeshFileBytes + 1,
                         std::max<size_t>(4 * compressed.size(), 1 << 16)));
  stream.next_out = reinterpret_cast<uint8_t*>(result.data());
  stream.avail_out = result.size();
  for (;;) {
    // All input is present, so FINISH from the start: a stream cut short is
    // then reported (BUF_ERROR) instead of waiting for more.
    code = lzma_code(&stream, LZMA_FINISH);
    if (code == LZMA_STREAM_END) break;
    if (code != LZMA_OK) {
      return Status::Error(LzmaReason(code) + " at compressed byte " +
                           std::to_string(stream.total_in) + " of " +
                           std::to_string(compressed.size()));
    }
    if (stream.avail_out == 0) {
      if (stream.total_out > kMaxMeshFileBytes) {
        return Status::Error("decompresses to more than " +
                             std::to_string(kMaxMeshFileBytes) + " bytes");
      }
      const size_t old_size = result.size();
      result.resize(std::min(kMaxMeshFileBytes + 1, 2 * old_size));
      stream.next_out = reinterpret_cast<uint8_t*>(result.data()) + old_size;
      stream.avail_out = result.size() - old_size;
    }
  }
  if (stream.total_out > kMaxMeshFileBytes) {
    return Status::Error("decompresses to more than " +
                         std::to_string(kMaxMeshFileBytes) + " bytes");
  }
  result.resize(static_cast<size_t>(stream.total_out));
  *out = std::move(result);
  return Status::Ok();
}

// ---------------------------------------------------------------------------
// OpenMesh side.

// Records what a reader delivers, as delivered: no topology, no checks that
// could drop or alter a face. Validation happens after the read.
class SoupImporter final : public OpenMesh::IO::BaseImporter {
 public:
  VertexHandle add_vertex(const Vec3f& point) override {
    positions_.insert(positions_.end(), {point[0], point[1], point[2]});
    normals_.insert(normals_.end(), {0.0f, 0.0f, 0.0f});
    has_normal_.push_back(false);
    return VertexHandle(static_cast<int>(has_normal_.size() - 1));
  }
  VertexHandle add_vertex() override { return add_vertex(Vec3f(0, 0, 0)); }
  FaceHandle add_face(const VHandles& corners) override {
    for (const VertexHandle& corner : corners) corners_.push_back(corner.idx());
    face_sizes_.push_back(corners.size());
    return FaceHandle(static_cast<int>(face_sizes_.size() - 1));
  }
  void set_point(VertexHandle vertex, const Vec3f& point) override {
    if (!Known(vertex, "a position")) return;
    const size_t v = static_cast<size_t>(vertex.idx());
    for (size_t axis = 0; axis < 3; ++axis)
      positions_[3 * v + axis] = point[axis];
  }
  void set_normal(VertexHandle vertex, const Vec3f& normal) override {
    if (!Known(vertex, "a normal")) return;
    const size_t v = static_cast<size_t>(vertex.idx());
    for (size_t axis = 0; axis < 3; ++axis)
      normals_[3 * v + axis] = normal[axis];
    has_normal_[v] = true;
  }
  void set_normal(VertexHandle vertex, const Vec3d& normal) override {
    set_normal(vertex, Vec3f(normal));
  }
  size_t n_vertices() const override { return has_normal_.size(); }
  size_t n_faces() const override { return face_sizes_.size(); }
  size_t n_edges() const override { return 0; }

  // Half-edge level construction is used only by OpenMesh's own .om format,
  // which LoadMesh does not accept; record it rather than half-build a mesh.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override {
    Fail("the reader built edges directly (only OpenMesh's .om format does)");
    return HalfedgeHandle();
  }
  FaceHandle add_face(HalfedgeHandle) override {
    Fail("the reader built faces from half-edges (only .om does)");
    return FaceHandle();
  }

  // Attributes the simulator does not use: colours, texture coordinates,
  // status bits, face normals.
  void add_face_texcoords(FaceHandle, VertexHandle,
                          const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle,
                          const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

  std::vector<float> positions_;
  std::vector<float> normals_;
  std::vector<bool> has_normal_;
  std::vector<int> corners_;  // all faces' corners, concatenated
  std::vector<size_t> face_sizes_;
  std::string error_;  // the first problem seen while reading

 private:
  bool Known(VertexHandle vertex, const char* what) {
    if (vertex.idx() >= 0 &&
        static_cast<size_t>(vertex.idx()) < has_normal_.size()) {
      return true;
    }
    Fail(std::string("the reader set ") + what + " on vertex " +
         std::to_string(vertex.idx()) + ", which does not exist");
    return false;
  }
  void Fail(const std::string& message) {
    if (error_.empty()) error_ = message;
  }
};

// Routes OpenMesh's omerr/omlog/omout into a string for the lifetime of the
// object by swapping the streams' buffers, and swaps them back afterwards.
// Not mostream::connect/disconnect: disconnect does not free the target that
// connect allocated, so each load would leak (AddressSanitizer sees it).
class OpenMeshLogCapture {
 public:
  OpenMeshLogCapture()
      : err_(omerr().rdbuf(&captured_)),
        log_(omlog().rdbuf(&captured_)),
        out_(omout().rdbuf(&captured_)) {}
  ~OpenMeshLogCapture() {
    omerr().rdbuf(err_);
    omlog().rdbuf(log_);
    omout().rdbuf(out_);
  }
  OpenMeshLogCapture(const OpenMeshLogCapture&) = delete;
  OpenMeshLogCapture& operator=(const OpenMeshLogCapture&) = delete;

  std::string Text() const { return captured_.str(); }

 private:
  std::stringbuf captured_;  // before the saved buffers: constructed first
  std::streambuf* err_;
  std::streambuf* log_;
  std::streambuf* out_;
};

// OpenMesh's diagnostics, one per line, repeats folded into a count, at most
// a few distinct lines: a reader may print the same complaint per face.
std::string SummariseLog(const std::string& log) {
  constexpr size_t kMaxLines = 8;
  std::vector<std::pair<std::string, size_t>> lines;
  LineReader reader(log);
  std::string_view line;
  while (reader.Next(&line)) {
    const std::string text(Trim(line));
    if (text.empty()) continue;
    auto it = std::find_if(lines.begin(), lines.end(),
                           [&text](const auto& l) { return l.first == text; });
    if (it != lines.end()) {
      ++it->second;
    } else {
      lines.emplace_back(text, 1);
    }
  }
  std::string summary;
  for (size_t i = 0; i < lines.size() && i < kMaxLines; ++i) {
    if (!summary.empty()) summary += "; ";
    summary += lines[i].first;
    if (lines[i].second > 1) {
      summary += " (" + std::to_string(lines[i].second) + " times)";
    }
  }
  if (lines.size() > kMaxLines) {
    summary += "; and " + std::to_string(lines.size() - kMaxLines) +
               " more distinct messages";
  }
  return summary;
}

std::mutex& OpenMeshMutex() {
  static std::mutex mutex;
  return mutex;
}

// A private directory (mode 0700, from mkdtemp) holding one file, removed
// with the object: for OFF, whose stream reader ignores the header's flags
// (a NOFF file's normals, OFF BINARY), so OpenMesh must read a file.
class ScopedTempFile {
 public:
  ScopedTempFile() = default;
  ScopedTempFile(const ScopedTempFile&) = delete;
  ScopedTempFile& operator=(const ScopedTempFile&) = delete;
  ~ScopedTempFile() {
    if (directory_.empty()) return;
    std::error_code ignored;
    std::filesystem::remove_all(directory_, ignored);
  }

  Status Create(const std::string& file_name, std::string_view contents) {
    std::error_code error;
    const std::filesystem::path base =
        std::filesystem::temp_directory_path(error);
    if (error) {
      return Status::Error("no temporary directory: " + error.message());
    }
    std::string pattern = (base / "vpsim-mesh-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      return Status::Error(
          "cannot create a temporary directory in " + base.string() + ": " +
          std::error_code(errno, std::generic_category()).message());
    }
    directory_ = pattern;
    path_ = (std::filesystem::path(directory_) / file_name).string();
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) {
      return Status::Error("cannot write the temporary copy " + path_);
    }
    return Status::Ok();
  }

  const std::string& path() const { return path_; }

 private:
  std::string directory_;
  std::string path_;
};

// ---------------------------------------------------------------------------
// From the soup to the Mesh.

// Everything OpenMesh delivered, checked against itself; empty if fine.
std::string CheckSoup(const SoupImporter& soup) {
  const size_t vertex_count = soup.n_vertices();
  for (size_t v = 0; v < vertex_count; ++v) {
    const float* p = &soup.positions_[3 * v];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      return "vertex " + std::to_string(v) + " has a non-finite coordinate (" +
             std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " +
             std::to_string(p[2]) + ")";
    }
    const float* n = &soup.normals_[3 * v];
    if (soup.has_normal_[v] && (!std::isfinite(n[0]) || !std::isfinite(n[1]) ||
                                !std::isfinite(n[2]))) {
      return "vertex " + std::to_string(v) + " has a non-finite normal";
    }
  }
  std::vector<int64_t> corners;
  size_t first = 0;
  for (size_t f = 0; f < soup.face_sizes_.size(); ++f) {
    corners.assign(soup.corners_.begin() + static_cast<std::ptrdiff_t>(first),
                   soup.corners_.begin() + static_cast<std::ptrdiff_t>(
                                               first + soup.face_sizes_[f]));
    first += soup.face_sizes_[f];
    const std::string problem = CheckCorners(corners, vertex_count, f);
    if (!problem.empty()) return problem;
  }
  return "";
}

void BuildMesh(SoupImporter* soup, Mesh* mesh) {
  const size_t vertex_count = soup->n_vertices();
  mesh->positions = std::move(soup->positions_);
  mesh->indices.clear();
  mesh->indices.reserve(3 *
                        (soup->corners_.size() - 2 * soup->face_sizes_.size()));
  size_t first = 0;
  for (const size_t size : soup->face_sizes_) {
    const int* corner = &soup->corners_[first];
    for (size_t k = 1; k + 1 < size; ++k) {
      mesh->indices.insert(
          mesh->indices.end(),
          {static_cast<uint32_t>(corner[0]), static_cast<uint32_t>(corner[k]),
           static_cast<uint32_t>(corner[k + 1])});
    }
    first += size;
  }

  // Area-weighted vertex normals: the unnormalised cross product of a
  // triangle's edges is twice its area times its unit normal. In double, so
  // that many small triangles do not lose the sum.
  std::vector<double> sums(3 * vertex_count, 0.0);
  std::vector<bool> used(vertex_count, false);
  const std::vector<float>& p = mesh->positions;
  for (size_t t = 0; t < mesh->indices.size(); t += 3) {
    const size_t a = mesh->indices[t];
    const size_t b = mesh->indices[t + 1];
    const size_t c = mesh->indices[t + 2];
    double ab[3];
    double ac[3];
    for (size_t axis = 0; axis < 3; ++axis) {
      ab[axis] = double{p[3 * b + axis]} - double{p[3 * a + axis]};
      ac[axis] = double{p[3 * c + axis]} - double{p[3 * a + axis]};
    }
    const double cross[3] = {ab[1] * ac[2] - ab[2] * ac[1],
                             ab[2] * ac[0] - ab[0] * ac[2],
                             ab[0] * ac[1] - ab[1] * ac[0]};
    for (const size_t v : {a, b, c}) {
      used[v] = true;
      for (size_t axis = 0; axis < 3; ++axis) sums[3 * v + axis] += cross[axis];
    }
  }
  mesh->normals.assign(3 * vertex_count, 0.0f);
  mesh->file_normal_count = 0;
  mesh->unreferenced_vertex_count = 0;
  for (size_t v = 0; v < vertex_count; ++v) {
    if (!used[v]) ++mesh->unreferenced_vertex_count;
    double n[3] = {sums[3 * v], sums[3 * v + 1], sums[3 * v + 2]};
    if (soup->has_normal_[v]) {
      const double file[3] = {soup->normals_[3 * v], soup->normals_[3 * v + 1],
                              soup->normals_[3 * v + 2]};
      if (file[0] * file[0] + file[1] * file[1] + file[2] * file[2] > 0.0) {
        std::copy(file, file + 3, n);
        ++mesh->file_normal_count;
      }
    }
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (length > 0.0 && std::isfinite(length)) {
      for (size_t axis = 0; axis < 3; ++axis) {
        mesh->normals[3 * v + axis] = static_cast<float>(n[axis] / length);
      }
    } else {
      mesh->normals[3 * v + 2] = 1.0f;  // +z, see mesh_loader.h
    }
  }
}

// ---------------------------------------------------------------------------

Status ParseExtension(const std::string& path, Format* format, bool* xz,
                      std::string* extension) {
  std::string name = Lower(std::filesystem::path(path).filename().string());
  *xz = name.size() > 3 && name.compare(name.size() - 3, 3, ".xz") == 0;
  if (*xz) name.resize(name.size() - 3);
  const size_t dot = name.rfind('.');
  *extension = dot == std::string::npos ? "" : name.substr(dot + 1);
  static constexpr std::pair<std::string_view, Format> kFormats[] = {
      {"ply", Format::kPly},
      {"obj", Format::kObj},
      {"off", Format::kOff},
      {"stl", Format::kStl}};
  for (const auto& [ext, f] : kFormats) {
    if (*extension == ext) {
      *format = f;
      return Status::Ok();
    }
  }
  return Status::Error(
      "unknown mesh format " +
      (extension->empty() ? std::string("(no extension)")
                          : Quote("." + *extension)) +
      ": expected .ply, .obj, .off or .stl, optionally followed by .xz");
}

Status LoadMeshOrError(const std::string& path, Mesh* mesh) {
  Format format = Format::kPly;
  bool xz = false;
  std::string extension;
  Status status = ParseExtension(path, &format, &xz, &extension);
  if (!status.ok()) return status;

  std::string bytes;
  status = ReadFileBytes(path, &bytes);
  if (!status.ok()) return status;
  if (bytes.empty()) return Status::Error("the file is empty");
  if (xz) {
    std::string decompressed;
    status = DecompressXz(bytes, &decompressed);
    if (!status.ok()) return status;
    if (decompressed.empty()) {
      return Status::Error("the file is empty after decompression");
    }
    bytes = std::move(decompressed);
  }

  Census census;
  switch (format) {
    case Format::kPly:
      status = CensusPly(bytes, &census);
      break;
    case Format::kObj:
      status = CensusObj(bytes, &census);
      break;
    case Format::kOff:
      status = CensusOff(bytes, &census);
      break;
    case Format::kStl:
      status = CensusStl(bytes, &census);
      break;
  }
  if (!status.ok()) return status;
  if (census.face_count == 0) {
    return Status::Error("the file has no faces (" +
                         (census.vertex_count_exact
                              ? std::to_string(census.vertex_count)
                              : std::string("no")) +
                         " vertices); a point set is not a mesh to render");
  }

  ScopedTempFile temp_file;
  if (format == Format::kOff) {
    status = temp_file.Create("mesh.off", bytes);
    if (!status.ok()) return status;
  }
  SoupImporter soup;
  OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexNormal;
  if (census.binary) options += OpenMesh::IO::Options::Binary;
  bool read_ok = false;
  bool stream_failed = false;
  std::string log;
  {
    std::istringstream stream(std::move(bytes));
    const std::lock_guard<std::mutex> lock(OpenMeshMutex());
    OpenMeshLogCapture capture;
    if (format == Format::kOff) {
      read_ok = OpenMesh::IO::IOManager().read(temp_file.path(), soup, options);
    } else {
      read_ok =
          OpenMesh::IO::IOManager().read(stream, extension, soup, options);
    }
    stream_failed = stream.fail();
    log = SummariseLog(capture.Text());
  }
  const std::string openmesh_said =
      log.empty() ? "" : " [OpenMesh: " + log + "]";

  if (!read_ok) {
    return Status::Error(
        "OpenMesh's " + extension + " reader rejected the file after reading " +
        std::to_string(soup.n_vertices()) + " vertices and " +
        std::to_string(soup.n_faces()) + " faces" + openmesh_said);
  }
  if (!soup.error_.empty()) return Status::Error(soup.error_ + openmesh_said);
  const std::string delivered =
      "OpenMesh read " + std::to_string(soup.n_vertices()) + " vertices and " +
      std::to_string(soup.n_faces()) + " faces";
  // OpenMesh's PLY reader reads exactly the declared elements, so hitting
  // the end of the data, or a token it cannot parse, fails the stream.
  if (format == Format::kPly && stream_failed) {
    return Status::Error(
        "the data ends early or holds a value OpenMesh cannot parse (" +
        delivered + " of the " + std::to_string(census.vertex_count) + " and " +
        std::to_string(census.face_count) + " declared)" + openmesh_said);
  }
  if ((census.vertex_count_exact && soup.n_vertices() != census.vertex_count) ||
      soup.n_faces() != census.face_count) {
    return Status::Error("the file holds " +
                         (census.vertex_count_exact
                              ? std::to_string(census.vertex_count)
                              : std::string("?")) +
                         " vertices and " + std::to_string(census.face_count) +
                         " faces, but " + delivered + openmesh_said);
  }
  const std::string problem = CheckSoup(soup);
  if (!problem.empty()) return Status::Error(problem + openmesh_said);

  Mesh result;
  BuildMesh(&soup, &result);
  result.source = path;
  result.warnings = log;
  *mesh = std::move(result);
  return Status::Ok();
}

}  // namespace

Status LoadMesh(const std::string& path, Mesh* mesh) {
  VPSIM_CHECK(mesh != nullptr);
  Status status;
  try {
    status = LoadMeshOrError(path, mesh);
  } catch (const std::bad_alloc&) {
    status = Status::Error("out of memory while loading");
  } catch (const std::exception& e) {
    status = Status::Error(std::string("unexpected exception: ") + e.what());
  }
  if (status.ok()) return status;
  return Status::Error(path + ": " + status.message());
}

}  // namespace vpsim
