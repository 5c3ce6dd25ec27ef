// The parts of a YAML (or JSON) input file reader that the scene files
// (workloads/scene.h) and the sweep specs (sweep/spec.h) share: reading the
// file with a size limit, loading it, and the checks on single values, each
// failing with a message "PATH:LINE: KEY: reason".
//
// The checks throw YamlError, inside a reader only: a schema's checks are
// many small ones, and an early return from each level of the walk would
// bury them. ParseYaml catches it and returns it as a Status.
#ifndef VPSIM_WORKLOADS_YAML_READER_H_
#define VPSIM_WORKLOADS_YAML_READER_H_

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>

#include "core/status.h"

namespace vpsim {

struct YamlError {
  std::string message;
};

class YamlReader {
 public:
  explicit YamlReader(const std::string& path) : path_(path) {}

  // Throws YamlError "path:LINE: key: reason"; the line is the node's, else
  // fallback_line (0: none), and "key: " is left out for an empty key.
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& reason,
                         int fallback_line = 0) const;
  // The node's 1-based line, or fallback.
  static int Line(const YAML::Node& node, int fallback = 0);

  // A map whose keys are all in `allowed`, each once.
  void CheckMap(const YAML::Node& node, const std::string& key,
                std::span<const char* const> allowed) const;
  void CheckMap(const YAML::Node& node, const std::string& key,
                std::initializer_list<const char*> allowed) const {
    CheckMap(node, key,
             std::span<const char* const>(allowed.begin(), allowed.size()));
  }

  // A plain (unquoted) scalar: a quoted "12" is a string in JSON and YAML.
  // `what` names the expected value in the message ("a number").
  std::string Plain(const YAML::Node& node, const std::string& key,
                    const char* what) const;
  // A finite number in [lo, hi]; lo_open / hi_open make that end open.
  double Number(const YAML::Node& node, const std::string& key, double lo,
                double hi, bool lo_open = false, bool hi_open = false) const;
  int64_t Integer(const YAML::Node& node, const std::string& key, int64_t lo,
                  int64_t hi) const;

  const std::string& path() const { return path_; }

  // %g, for ranges in messages.
  static std::string Format(double v);
  // ", got 'text'", ", got a list of N", ", got a map" or ", got nothing".
  static std::string Got(const YAML::Node& node);

 private:
  std::string path_;
};

// The folder part of path, with its trailing '/' ("" for none).
std::string Folder(const std::string& path);
// A file named in a file in `folder`: relative to that folder unless
// absolute.
std::string Resolve(const std::string& folder, const std::string& file);

// The regular file at path, at most max_bytes; `what` names it in the
// messages ("scene", "sweep spec").
Status ReadTextFile(const std::string& path, const char* what,
                    uint64_t max_bytes, std::string* text);

// Loads text (the file at path) as YAML and hands a non-empty root to
// `parse`; its YamlError, a syntax error ("path:LINE:COLUMN: YAML syntax:
// ...") or a conversion error yaml-cpp throws becomes the returned error.
// An empty document is the error "path: <empty>".
Status ParseYaml(const std::string& text, const std::string& path,
                 const std::string& empty,
                 const std::function<void(const YAML::Node& root)>& parse);

}  // namespace vpsim

#endif  // VPSIM_WORKLOADS_YAML_READER_H_
