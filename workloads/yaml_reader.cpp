#include "workloads/yaml_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

namespace vpsim {

void YamlReader::Fail(const YAML::Node& node, const std::string& key,
                      const std::string& reason, int fallback_line) const {
  const int line = Line(node, fallback_line);
  std::string message = path_;
  if (line > 0) message += ":" + std::to_string(line);
  message += ": ";
  if (!key.empty()) message += key + ": ";
  throw YamlError{message + reason};
}

int YamlReader::Line(const YAML::Node& node, int fallback) {
  if (!node.IsDefined()) return fallback;
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

void YamlReader::CheckMap(const YAML::Node& node, const std::string& key,
                          std::span<const char* const> allowed) const {
  if (!node.IsMap()) Fail(node, key, "expected a map of keys");
  std::vector<std::string> seen;
  for (const auto& entry : node) {
    const YAML::Node k = entry.first;
    if (!k.IsScalar()) Fail(k, key, "a key must be a plain name");
    const std::string name = k.Scalar();
    const std::string full = key.empty() ? name : key + "." + name;
    bool known = false;
    for (const char* a : allowed) known = known || name == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) {
        list += std::string(list.empty() ? "" : ", ") + a;
      }
      Fail(k, full, "unknown key (expected one of: " + list + ")");
    }
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
      Fail(k, full, "duplicate key");
    }
    seen.push_back(name);
  }
}

std::string YamlReader::Plain(const YAML::Node& node, const std::string& key,
                              const char* what) const {
  if (!node.IsScalar() || node.Tag() == "!") {
    Fail(node, key, std::string("expected ") + what + Got(node));
  }
  return node.Scalar();
}

double YamlReader::Number(const YAML::Node& node, const std::string& key,
                          double lo, double hi, bool lo_open,
                          bool hi_open) const {
  const std::string text = Plain(node, key, "a number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  const bool parsed =
      !text.empty() && *end == '\0' && errno == 0 && std::isfinite(v);
  const bool in_range =
      (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!parsed || !in_range) {
    Fail(node, key,
         "expected a number in " + std::string(lo_open ? "(" : "[") +
             Format(lo) + ", " + Format(hi) + (hi_open ? ")" : "]") +
             ", got '" + text + "'");
  }
  return v;
}

int64_t YamlReader::Integer(const YAML::Node& node, const std::string& key,
                            int64_t lo, int64_t hi) const {
  const std::string text = Plain(node, key, "an integer");
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) {
    Fail(node, key,
         "expected an integer in [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "], got '" + text + "'");
  }
  return v;
}

std::string YamlReader::Format(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::string YamlReader::Got(const YAML::Node& node) {
  if (node.IsScalar()) return ", got '" + node.Scalar() + "'";
  if (node.IsSequence()) {
    return ", got a list of " + std::to_string(node.size());
  }
  if (node.IsMap()) return ", got a map";
  return ", got nothing";
}

std::string Folder(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

std::string Resolve(const std::string& folder, const std::string& file) {
  if (file.empty() || file[0] == '/') return file;
  return folder + file;
}

Status ReadTextFile(const std::string& path, const char* what,
                    uint64_t max_bytes, std::string* text) {
  const auto cannot_read = [&](int error) {
    return Status::Error(path + ": cannot read " + what + ": " +
                         std::strerror(error));
  };
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return cannot_read(errno);
  if (!S_ISREG(st.st_mode)) return Status::Error(path + ": not a regular file");
  if (uint64_t(st.st_size) > max_bytes) {
    return Status::Error(path + ": " + std::to_string(st.st_size) +
                         " bytes, above the " + what + " limit of " +
                         std::to_string(max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return cannot_read(errno);
  *text = std::string((std::istreambuf_iterator<char>(in)), {});
  return Status::Ok();
}

Status ParseYaml(const std::string& text, const std::string& path,
                 const std::string& empty,
                 const std::function<void(const YAML::Node& root)>& parse) {
  try {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      const std::string where =
          e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) + ":" +
                                 std::to_string(e.mark.column + 1)
                           : "";
      return Status::Error(path + where + ": YAML syntax: " + e.msg);
    }
    if (!root.IsDefined() || root.IsNull()) {
      return Status::Error(path + ": " + empty);
    }
    parse(root);
  } catch (const YamlError& e) {
    return Status::Error(e.message);
  } catch (const YAML::Exception& e) {
    // A conversion the reader did not foresee: still the file's fault.
    const std::string where =
        e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) : "";
    return Status::Error(path + where + ": " + e.msg);
  }
  return Status::Ok();
}

}  // namespace vpsim
