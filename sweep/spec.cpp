#include "sweep/spec.h"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <map>
#include <sstream>

#include "chip_model/chip_config.h"
#include "tools/run_command.h"
#include "vpsim/vp.h"
#include "workloads/scene.h"
#include "workloads/yaml_reader.h"

namespace vpsim::sweep {
namespace {

constexpr uint64_t kMaxSpecFileBytes = 1 << 20;

// The sweep schema's value checks, beyond the shared ones
// (workloads/yaml_reader.h).
class Reader : public YamlReader {
 public:
  using YamlReader::YamlReader;

  std::string Text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, "expected a string" + Got(node));
    return node.Scalar();
  }

  // One value or a non-empty list of them, each read by `one`, none twice.
  template <typename T, typename F>
  std::vector<T> Axis(const YAML::Node& root, const char* key, F one) const {
    const YAML::Node node = root[key];
    std::vector<T> values;
    if (node.IsSequence()) {
      if (node.size() == 0)
        Fail(node, key, "an empty list (give at least one value)");
      for (size_t i = 0; i < node.size(); ++i) {
        const std::string k = std::string(key) + "[" + std::to_string(i) + "]";
        T v = one(node[i], k);
        if (std::find(values.begin(), values.end(), v) != values.end()) {
          Fail(node[i], k, "repeated value '" + node[i].Scalar() + "'");
        }
        values.push_back(v);
      }
    } else {
      values.push_back(one(node, key));
    }
    return values;
  }

  std::string Choice(const YAML::Node& node, const std::string& key,
                     std::initializer_list<const char*> allowed) const {
    const std::string v = Text(node, key);
    std::string list;
    for (const char* a : allowed) {
      if (v == a) return v;
      list += std::string(list.empty() ? "" : ", ") + a;
    }
    Fail(node, key, "expected one of " + list + ", got '" + v + "'");
  }
};

bool IsSceneFile(const std::string& path) {
  return path.ends_with(".yaml") || path.ends_with(".yml") ||
         path.ends_with(".json");
}

// The file name without its folder and its extensions (".ply.xz").
std::string Stem(const std::string& path) {
  const size_t slash = path.rfind('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find('.');
  if (dot != std::string::npos && dot > 0) name.resize(dot);
  return name;
}

const char* const kKeys[] = {
    "workloads", "chips",          "modes",         "coherence", "cull",
    "lights",    "colour_bits",    "tolerances_px", "fidelity",  "width",
    "height",    "distance_scale", "frames",        "max_points"};

void ParseDocument(const Reader& r, const YAML::Node& root,
                   const std::string& path, Spec* spec) {
  if (!root.IsMap()) r.Fail(root, "", "expected a map of sweep keys");
  r.CheckMap(root, "", kKeys);
  const std::string folder = Folder(path);

  if (!root["workloads"]) {
    r.Fail(root, "workloads", "required (mesh files, scene files or bundled)");
  }
  const std::vector<std::string> workloads = r.Axis<std::string>(
      root, "workloads", [&](const YAML::Node& n, const std::string& k) {
        const std::string text = r.Text(n, k);
        if (text == "bundled") return text;
        const std::string resolved = Resolve(folder, text);
        struct stat st;
        errno = 0;
        if (stat(resolved.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
          r.Fail(
              n, k,
              "cannot read " + resolved + ": " +
                  (errno != 0 ? std::strerror(errno) : "not a regular file"));
        }
        if (IsSceneFile(resolved)) {
          Scene scene;
          if (Status s = ReadScene(resolved, &scene); !s.ok()) {
            r.Fail(n, k, "scene " + s.message());
          }
        }
        return text;
      });
  spec->workloads.clear();
  for (const std::string& text : workloads) {
    Workload w;
    w.text = text;
    w.path = text == "bundled" ? "" : Resolve(folder, text);
    w.scene = IsSceneFile(w.path);
    w.label = text == "bundled" ? "bundled" : Stem(text);
    spec->workloads.push_back(w);
  }
  // Two workloads with the same stem get their position in the list too.
  for (size_t i = 0; i < spec->workloads.size(); ++i) {
    for (size_t j = 0; j < spec->workloads.size(); ++j) {
      if (i != j &&
          Stem(spec->workloads[i].text) == Stem(spec->workloads[j].text)) {
        spec->workloads[i].label =
            Stem(spec->workloads[i].text) + "~" + std::to_string(i);
      }
    }
  }

  if (root["chips"]) {
    const std::vector<std::string> chips = r.Axis<std::string>(
        root, "chips", [&](const YAML::Node& n, const std::string& k) {
          return r.Text(n, k);
        });
    spec->chips.clear();
    size_t i = 0;
    for (const std::string& text : chips) {
      const bool is_path =
          text.find('/') != std::string::npos || text.ends_with(".cfg");
      Chip c{text, is_path ? Resolve(folder, text) : text};
      ChipConfig config;
      if (Status s = ResolveChipConfig(c.name_or_path, ConfigsDir(), &config);
          !s.ok()) {
        const YAML::Node n =
            root["chips"].IsSequence() ? root["chips"][i] : root["chips"];
        r.Fail(n,
               root["chips"].IsSequence() ? "chips[" + std::to_string(i) + "]"
                                          : "chips",
               s.message());
      }
      spec->chips.push_back(c);
      ++i;
    }
  }
  auto choices = [&](const char* key,
                     std::initializer_list<const char*> allowed,
                     std::vector<std::string>* out) {
    if (!root[key]) return;
    *out = r.Axis<std::string>(root, key,
                               [&](const YAML::Node& n, const std::string& k) {
                                 return r.Choice(n, k, allowed);
                               });
  };
  auto integers = [&](const char* key, int64_t lo, int64_t hi,
                      std::vector<int>* out) {
    if (!root[key]) return;
    *out =
        r.Axis<int>(root, key, [&](const YAML::Node& n, const std::string& k) {
          return int(r.Integer(n, k, lo, hi));
        });
  };
  auto numbers = [&](const char* key, double lo, double hi,
                     std::vector<double>* out) {
    if (!root[key]) return;
    *out = r.Axis<double>(root, key,
                          [&](const YAML::Node& n, const std::string& k) {
                            return r.Number(n, k, lo, hi);
                          });
  };
  choices("modes", {"uniform", "view-dependent", "float32"}, &spec->modes);
  choices("coherence", {"none", "spatial", "temporal", "spatial+temporal"},
          &spec->coherence);
  choices("cull", {"none", "frustum", "backface", "all"}, &spec->cull);
  integers("lights", 0, VP_MAX_LIGHTS_COUNT, &spec->lights);
  integers("colour_bits", 1, 16, &spec->colour_bits);
  // The ranges of vpsim run's options (tools/run_command.cpp).
  numbers("tolerances_px", 1.0 / 65536, 1e6, &spec->tolerances_px);
  choices("fidelity", {"approximate", "cycle"}, &spec->fidelity);
  integers("width", 1, VP_MAX_VIEWPORT_DIM, &spec->width);
  integers("height", 1, VP_MAX_VIEWPORT_DIM, &spec->height);
  numbers("distance_scale", 0.01, 1e6, &spec->distance_scale);
  if (root["frames"]) {
    spec->frames = int(r.Integer(root["frames"], "frames", 1, 1000000));
    spec->frames_given = true;
  }
  if (root["max_points"]) {
    spec->max_points =
        r.Integer(root["max_points"], "max_points", 1, kMaxPointsLimit);
  }
}

void Line(std::ostringstream& out, const char* key,
          const std::vector<std::string>& values) {
  out << key << ':';
  for (size_t i = 0; i < values.size(); ++i)
    out << (i == 0 ? " " : "; ") << values[i];
  out << '\n';
}

template <typename T>
std::vector<std::string> Texts(const std::vector<T>& values) {
  std::vector<std::string> out;
  for (const T& v : values) out.push_back(FormatNumber(double(v)));
  return out;
}

}  // namespace

std::string FormatNumber(double v) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

Status ParseSpec(const std::string& text, const std::string& path, Spec* spec) {
  Spec parsed;
  parsed.path = path;
  parsed.chips = {Chip{"geforce2", "geforce2"}};
  parsed.modes = {"uniform"};
  parsed.coherence = {"none"};
  parsed.cull = {"none"};
  parsed.lights = {0};
  parsed.colour_bits = {8};
  parsed.tolerances_px = {1.0};
  parsed.fidelity = {"approximate"};
  parsed.width = {1024};
  parsed.height = {1024};
  parsed.distance_scale = {1.0};
  const Reader reader(path);
  const Status status =
      ParseYaml(text, path, "empty sweep spec (needs workloads)",
                [&](const YAML::Node& root) {
                  ParseDocument(reader, root, path, &parsed);
                });
  if (!status.ok()) return status;
  *spec = std::move(parsed);
  return Status::Ok();
}

Status ReadSpec(const std::string& path, Spec* spec) {
  std::string text;
  if (Status s = ReadTextFile(path, "sweep spec", kMaxSpecFileBytes, &text);
      !s.ok()) {
    return s;
  }
  return ParseSpec(text, path, spec);
}

std::string CanonicalText(const Spec& spec) {
  std::ostringstream out;
  out << "vpsim-sweep-spec 1\n";
  std::vector<std::string> workloads, chips;
  for (const Workload& w : spec.workloads) workloads.push_back(w.text);
  for (const Chip& c : spec.chips) chips.push_back(c.text);
  Line(out, "workloads", workloads);
  Line(out, "chips", chips);
  Line(out, "modes", spec.modes);
  Line(out, "coherence", spec.coherence);
  Line(out, "cull", spec.cull);
  Line(out, "lights", Texts(spec.lights));
  Line(out, "colour_bits", Texts(spec.colour_bits));
  Line(out, "tolerances_px", Texts(spec.tolerances_px));
  Line(out, "fidelity", spec.fidelity);
  Line(out, "width", Texts(spec.width));
  Line(out, "height", Texts(spec.height));
  Line(out, "distance_scale", Texts(spec.distance_scale));
  out << "frames: "
      << (spec.frames_given ? std::to_string(spec.frames) : "default") << '\n';
  return out.str();
}

std::string CanonicalHash(const std::string& canonical_text) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : canonical_text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", (unsigned long long)h);
  return text;
}

std::string DescribeDifference(const std::string& was, const std::string& now) {
  // Lines are "key: values"; compare by key.
  auto split = [](const std::string& text) {
    std::map<std::string, std::string> lines;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      const size_t colon = line.find(':');
      const std::string key =
          colon == std::string::npos ? line : line.substr(0, colon);
      const std::string value =
          colon == std::string::npos
              ? ""
              : line.substr(std::min(line.size(), colon + 2));
      lines[key] = value;
    }
    return lines;
  };
  const auto a = split(was), b = split(now);
  std::string out;
  for (const auto& [key, value] : b) {
    const auto it = a.find(key);
    if (it == a.end()) {
      out += (out.empty() ? "" : "; ") + key + ": new, '" + value + "'";
    } else if (it->second != value) {
      out += (out.empty() ? "" : "; ") + key + ": was '" + it->second +
             "', now '" + value + "'";
    }
  }
  for (const auto& [key, value] : a) {
    if (b.find(key) == b.end())
      out += (out.empty() ? "" : "; ") + key + ": gone";
  }
  return out;
}

}  // namespace vpsim::sweep
