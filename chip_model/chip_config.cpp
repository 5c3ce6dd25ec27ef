#include "chip_model/chip_config.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>
#include <type_traits>
#include <variant>

#include "core/check.h"
#include "core/fixed_point.h"

namespace vpsim {
namespace {

// ------------------------------------------------------------ key table --

using Member = std::variant<std::string ChipConfig::*, double ChipConfig::*,
                            int ChipConfig::*, bool ChipConfig::*,
                            std::vector<int> ChipConfig::*>;

// Integer bounds, inclusive; for an int list they bound every item. Doubles
// are always "positive and finite", strings and bools have no range.
struct IntRange {
  int min = 1;
  int max = INT_MAX;
};

struct KeySpec {
  const char* section;
  const char* name;
  Member member;
  const char* unit;
  IntRange range;
  const char* description;
  // A rule beyond the range, checked in FindViolation and shown in the docs.
  const char* rule = "";
};

// The name is stringified from the member so a key can never drift from the
// member it sets.
#define VPSIM_KEY(section, member, unit, range, description) \
  KeySpec { section, #member, &ChipConfig::member, unit, range, description }
#define VPSIM_KEY_WITH_RULE(section, member, unit, range, description, rule) \
  KeySpec {                                                                  \
    section, #member, &ChipConfig::member, unit, range, description, rule    \
  }

constexpr IntRange kPositive{1, INT_MAX};
// Overheads and latencies outside the datapath may be 0: an idealised what-if
// (a bus with no latency) is still a meaningful experiment.
constexpr IntRange kNonNegative{0, INT_MAX};
// A pipelined unit delivers its result at least one cycle after issue.
constexpr IntRange kLatency{1, INT_MAX};
constexpr IntRange kNoRange{0, 0};

constexpr const char kIdentity[] = "Identity";
constexpr const char kCore[] = "Core";
constexpr const char kBus[] = "Host bus";
constexpr const char kSimd[] = "SIMD datapath";
constexpr const char kLighting[] = "Lighting unit";
constexpr const char kStages[] = "Vertex fetch, output and buffering";

const KeySpec kKeys[] = {
    VPSIM_KEY(kIdentity, name, "-", kNoRange,
              "Configuration name, reported with every result."),
    VPSIM_KEY(kCore, core_clock_mhz, "MHz", kNoRange,
              "Core clock; every `*_cycles` key counts cycles of this clock."),
    VPSIM_KEY(kBus, bus_megabytes_per_second, "MB/s", kNoRange,
              "Host bus bandwidth in 10^6 bytes per second (AGP 4x: 1066, "
              "PCI: 133)."),
    // 4096 bytes, a page, is more than any host bus bursts (PCIe's largest
    // payload); beyond it a value is a typo, not a chip.
    VPSIM_KEY_WITH_RULE(kBus, bus_burst_bytes, "bytes", (IntRange{1, 4096}),
                        "Bus transfer granule; a packet occupies whole bursts.",
                        "power of two"),
    VPSIM_KEY(kBus, bus_latency_cycles, "cycles", kNonNegative,
              "From a bus request to its first byte."),
    VPSIM_KEY(kBus, bus_transaction_overhead_cycles, "cycles", kNonNegative,
              "Per packet: arbitration and address phase."),
    VPSIM_KEY_WITH_RULE(
        kSimd, simd_width_bits, "bits", (IntRange{kMaxFixedBits, INT_MAX}),
        "SIMD datapath width.", "a multiple of every lane width"),
    VPSIM_KEY_WITH_RULE(kSimd, lane_widths_bits, "bits",
                        (IntRange{kMinFixedBits, kMaxFixedBits}),
                        "Lane widths the datapath splits into; an operand "
                        "takes the smallest lane that holds it.",
                        "strictly ascending, the largest 32"),
    VPSIM_KEY(kSimd, any_lane_width, "-", kNoRange,
              "Bit-sliced lanes: an n-bit operand takes exactly n bits "
              "(lane_widths_bits is then not used for packing)."),
    VPSIM_KEY(kSimd, simd_mac_issues_per_cycle, "issues/cycle", kPositive,
              "SIMD multiply-accumulate instructions issued per cycle."),
    VPSIM_KEY(kSimd, simd_add_issues_per_cycle, "issues/cycle", kPositive,
              "SIMD add instructions issued per cycle."),
    VPSIM_KEY(kSimd, multiply_latency_cycles, "cycles", kLatency,
              "Multiply (and multiply-accumulate) result latency."),
    VPSIM_KEY(kSimd, add_latency_cycles, "cycles", kLatency,
              "Add result latency."),
    VPSIM_KEY(kSimd, table_lookup_latency_cycles, "cycles", kLatency,
              "Table lookup result latency."),
    VPSIM_KEY(kSimd, reciprocal_latency_cycles, "cycles", kLatency,
              "Reciprocal (divide unit) result latency."),
    VPSIM_KEY(kSimd, reciprocal_issues_per_cycle, "issues/cycle", kPositive,
              "SIMD instructions the divide unit accepts per cycle."),
    VPSIM_KEY(kLighting, lighting_issues_per_cycle, "issues/cycle", kPositive,
              "SIMD instructions the lighting unit (§6) issues per cycle."),
    VPSIM_KEY(kLighting, lighting_latency_cycles, "cycles", kLatency,
              "From a vertex's first lighting issue to its colour "
              "(normalisation, dot products, specular power table)."),
    VPSIM_KEY(kLighting, lighting_fallback_issues, "issues", kNonNegative,
              "Lighting-stage issues charged per evaluation on the "
              "double-precision fallback path (a half vector shorter than "
              "1/2): about 16 double operations of 2 issues each."),
    VPSIM_KEY(kStages, unpack_bits_per_cycle, "bits/cycle", kPositive,
              "Stream bits the vertex unpacker consumes per cycle."),
    VPSIM_KEY(kStages, output_vertices_per_cycle, "vertices/cycle", kPositive,
              "Vertices handed to triangle setup per cycle."),
    VPSIM_KEY(kStages, command_cycles_per_packet, "cycles", kNonNegative,
              "Command processor decode time per packet."),
    // 65536 keeps an index into a batch within 16 bits.
    VPSIM_KEY(kStages, batch_vertices, "vertices", (IntRange{1, 65536}),
              "Vertices per transform batch (paper §7.1: a few hundred)."),
    VPSIM_KEY(kStages, vertex_cache_entries, "entries", kPositive,
              "Post-transform vertex cache (FIFO replacement) size."),
    VPSIM_KEY_WITH_RULE(
        kStages, vertex_fetch, "-", kNoRange,
        "stream: each vertex a draw sends is transformed once, in stream "
        "order. indexed: indexed draws walk their indices through the "
        "post-transform cache; a miss transforms and lights the vertex, a "
        "hit skips both.",
        "stream or indexed"),
    VPSIM_KEY(kStages, fifo_depth_vertices, "vertices", kPositive,
              "Depth of each FIFO between stages."),
};

#undef VPSIM_KEY
#undef VPSIM_KEY_WITH_RULE

const KeySpec* FindKey(std::string_view name) {
  for (const KeySpec& spec : kKeys) {
    if (name == spec.name) return &spec;
  }
  return nullptr;
}

// By member pointer rather than by name, so that the compiler catches a
// renamed member in the cross-key rules too.
const KeySpec& KeyOf(Member member) {
  for (const KeySpec& spec : kKeys) {
    if (spec.member == member) return spec;
  }
  VPSIM_CHECK_MSG(false, "member missing from the chip config key table");
  return kKeys[0];
}

// ------------------------------------------------------- type dispatch --

const char* TypeName(const std::string*) { return "string"; }
const char* TypeName(const double*) { return "double"; }
const char* TypeName(const int*) { return "int"; }
const char* TypeName(const bool*) { return "bool"; }
const char* TypeName(const std::vector<int>*) { return "int list"; }

std::string Format(const std::string& v) { return v; }
std::string Format(double v) {
  // Shortest text that reads back to the same double: round trip is exact
  // and 200.0 stays "200".
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  VPSIM_CHECK(result.ec == std::errc());
  return std::string(buffer, result.ptr);
}
std::string Format(int v) { return std::to_string(v); }
std::string Format(bool v) { return v ? "true" : "false"; }
std::string Format(const std::vector<int>& v) {
  std::string text;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(v[i]);
  }
  return text;
}

std::string FormatMember(const ChipConfig& config, const KeySpec& spec) {
  return std::visit([&](auto member) { return Format(config.*member); },
                    spec.member);
}

std::string Quoted(std::string_view text) {
  return "\"" + std::string(text) + "\"";
}

// What follows a number that parsed only as a prefix ("200MHz" -> "MHz"),
// because that is usually a unit the user typed out of habit.
std::string TrailingNote(std::string_view text, const char* end) {
  const size_t used = static_cast<size_t>(end - text.data());
  if (used == 0) return "";
  return " (unexpected " + Quoted(text.substr(used)) + " after " +
         std::string(text.substr(0, used)) + ")";
}

// Each Parse returns "" on success, else why the text is not a T.
std::string Parse(std::string_view text, std::string* out) {
  *out = std::string(text);
  return "";
}

// The whole text as a T by std::from_chars; `out_of_range` says why a
// number too large for T is not one, `not_a` what other text is not.
template <typename T>
std::string ParseNumber(std::string_view text, T* out,
                        const std::string& out_of_range, const char* not_a) {
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, *out);
  if (result.ec == std::errc::result_out_of_range)
    return Quoted(text) + out_of_range;
  if (result.ec != std::errc() || result.ptr != end) {
    return Quoted(text) + " is not " + not_a +
           (result.ec == std::errc() ? TrailingNote(text, result.ptr) : "");
  }
  return "";
}

std::string Parse(std::string_view text, double* out) {
  return ParseNumber(text, out, " is out of the range of a double", "a number");
}

std::string Parse(std::string_view text, int* out) {
  return ParseNumber(text, out,
                     " does not fit in an int (" + std::to_string(INT_MIN) +
                         ".." + std::to_string(INT_MAX) + ")",
                     "an integer");
}

std::string Parse(std::string_view text, bool* out) {
  if (text == "true") {
    *out = true;
  } else if (text == "false") {
    *out = false;
  } else {
    return Quoted(text) + " is not a bool (write true or false)";
  }
  return "";
}

std::string_view Trim(std::string_view text) {
  constexpr std::string_view kSpace = " \t\r\v\f";
  const size_t begin = text.find_first_not_of(kSpace);
  if (begin == std::string_view::npos) return {};
  const size_t end = text.find_last_not_of(kSpace);
  return text.substr(begin, end - begin + 1);
}

std::string Parse(std::string_view text, std::vector<int>* out) {
  std::vector<int> items;
  size_t item_number = 1;
  while (true) {
    const size_t comma = text.find(',');
    const std::string_view item = Trim(text.substr(0, comma));
    const std::string where = "item " + std::to_string(item_number) + ": ";
    if (item.empty()) return where + "empty (expected e.g. 4, 8, 16, 32)";
    int value = 0;
    const std::string why = Parse(item, &value);
    if (!why.empty()) return where + why;
    items.push_back(value);
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
    ++item_number;
  }
  *out = std::move(items);
  return "";
}

// ----------------------------------------------------------- validation --

struct Violation {
  std::string key;
  std::string message;  // "key = value: reason"
};

Violation Bad(const ChipConfig& config, const KeySpec& spec,
              const std::string& reason) {
  return {spec.name, std::string(spec.name) + " = " +
                         FormatMember(config, spec) + ": " + reason};
}

std::string RangeText(IntRange range) {
  if (range.max == INT_MAX) return ">= " + std::to_string(range.min);
  return std::to_string(range.min) + ".." + std::to_string(range.max);
}

bool InRange(int v, IntRange range) { return v >= range.min && v <= range.max; }

bool IsPrintableName(const std::string& name) {
  if (name.empty() || name.front() == ' ' || name.back() == ' ') return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return c >= ' ' && c <= '~' && c != '#'; });
}

// The per-type rules from the table, then the rules that tie keys together.
std::optional<Violation> FindViolation(const ChipConfig& c) {
  for (const KeySpec& spec : kKeys) {
    std::string why;
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(c.*member)>;
          const T& v = c.*member;
          if constexpr (std::is_same_v<T, double>) {
            if (!std::isfinite(v) || !(v > 0)) {
              why = "must be a positive finite number";
            }
          } else if constexpr (std::is_same_v<T, int>) {
            if (!InRange(v, spec.range)) {
              why = "must be " + RangeText(spec.range);
            }
          } else if constexpr (std::is_same_v<T, std::vector<int>>) {
            if (v.empty()) why = "must list at least one lane width";
            for (size_t i = 0; why.empty() && i < v.size(); ++i) {
              if (!InRange(v[i], spec.range)) {
                why = "lane " + std::to_string(v[i]) + " must be " +
                      RangeText(spec.range);
              } else if (i > 0 && v[i] <= v[i - 1]) {
                why = "must be strictly ascending (" + std::to_string(v[i]) +
                      " after " + std::to_string(v[i - 1]) + ")";
              }
            }
          } else if constexpr (std::is_same_v<T, std::string>) {
            if (!IsPrintableName(v)) {
              why =
                  "must be non-empty printable ASCII without '#' or "
                  "leading/trailing spaces";
            }
          }
        },
        spec.member);
    if (!why.empty()) return Bad(c, spec, why);
  }

  if (c.lane_widths_bits.back() != kMaxFixedBits) {
    return Bad(c, KeyOf(&ChipConfig::lane_widths_bits),
               "the largest lane must be 32 so that every operand fits");
  }
  for (int lane : c.lane_widths_bits) {
    if (c.simd_width_bits % lane != 0) {
      return Bad(c, KeyOf(&ChipConfig::simd_width_bits),
                 "must be a multiple of every lane width (lane " +
                     std::to_string(lane) + " does not divide it)");
    }
  }
  if (c.vertex_fetch != "stream" && c.vertex_fetch != "indexed") {
    return Bad(c, KeyOf(&ChipConfig::vertex_fetch), "must be stream or indexed");
  }
  if ((c.bus_burst_bytes & (c.bus_burst_bytes - 1)) != 0) {
    return Bad(c, KeyOf(&ChipConfig::bus_burst_bytes),
               "must be a power of two");
  }
  const double bytes_per_cycle = c.bus_bytes_per_cycle();
  if (!std::isfinite(bytes_per_cycle) || !(bytes_per_cycle > 0)) {
    return Bad(c, KeyOf(&ChipConfig::bus_megabytes_per_second),
               "gives " + Format(bytes_per_cycle) +
                   " bytes per core cycle at " + Format(c.core_clock_mhz) +
                   " MHz; must be positive finite");
  }
  return std::nullopt;
}

// ------------------------------------------------------------- parsing --

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1,
                         diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The known key a typo most likely meant: within a third of the longer
// name's length, so "core_clock" finds "core_clock_mhz" but "batch" alone
// suggests nothing.
std::string Suggestion(std::string_view key) {
  const KeySpec* best = nullptr;
  size_t best_distance = SIZE_MAX;
  for (const KeySpec& spec : kKeys) {
    const size_t distance = EditDistance(key, spec.name);
    if (distance < best_distance) {
      best_distance = distance;
      best = &spec;
    }
  }
  const size_t longer =
      std::max(key.size(), std::string_view(best->name).size());
  if (best_distance * 3 > longer) return "";
  return " (did you mean " + std::string(best->name) + "?)";
}

// Text after "# " on a line of at most 80 columns.
constexpr size_t kCommentWidth = 80 - 2;

// "# "-prefixed lines broken at spaces, so that the written file reads well
// in an editor.
std::string CommentLines(std::string_view text) {
  std::string lines;
  while (!text.empty()) {
    size_t cut = text.size();
    if (cut > kCommentWidth) {
      cut = text.rfind(' ', kCommentWidth);
      if (cut == std::string_view::npos || cut == 0) cut = text.find(' ');
      if (cut == std::string_view::npos) cut = text.size();
    }
    lines += "# " + std::string(text.substr(0, cut)) + "\n";
    text.remove_prefix(std::min(text.size(), cut + 1));
  }
  return lines;
}

}  // namespace

int ChipConfig::LaneWidthFor(int operand_bits) const {
  VPSIM_CHECK(operand_bits >= kMinFixedBits && operand_bits <= kMaxFixedBits);
  if (any_lane_width) return operand_bits;
  // Lanes are ascending, so the first that is wide enough is the smallest.
  const auto lane =
      std::find_if(lane_widths_bits.begin(), lane_widths_bits.end(),
                   [&](int width) { return width >= operand_bits; });
  VPSIM_CHECK_MSG(lane != lane_widths_bits.end(),
                  "no lane holds the operand; the config was not validated "
                  "(its widest lane must be 32)");
  return *lane;
}

bool ChipConfig::Validate(std::string* error) const {
  const std::optional<Violation> violation = FindViolation(*this);
  if (violation && error != nullptr) *error = violation->message;
  return !violation;
}

const std::vector<ChipConfigKey>& ChipConfigKeys() {
  static const std::vector<ChipConfigKey> keys = [] {
    std::vector<ChipConfigKey> result;
    for (const KeySpec& spec : kKeys) {
      ChipConfigKey key;
      key.section = spec.section;
      key.name = spec.name;
      key.unit = spec.unit;
      key.description = spec.description;
      std::visit(
          [&](auto member) {
            using T = std::remove_cvref_t<decltype(ChipConfig().*member)>;
            key.type = TypeName(static_cast<const T*>(nullptr));
            if constexpr (std::is_same_v<T, double>) {
              key.range = "> 0, finite";
            } else if constexpr (std::is_same_v<T, int> ||
                                 std::is_same_v<T, std::vector<int>>) {
              key.range = RangeText(spec.range);
              if constexpr (std::is_same_v<T, std::vector<int>>) {
                key.range += " each";
              }
            } else if constexpr (std::is_same_v<T, bool>) {
              key.range = "true, false";
            } else if (spec.rule[0] == '\0') {
              key.range = "printable ASCII, no '#'";
            }
          },
          spec.member);
      if (spec.rule[0] != '\0') {
        key.range += (key.range.empty() ? "" : "; ") + std::string(spec.rule);
      }
      result.push_back(std::move(key));
    }
    return result;
  }();
  return keys;
}

std::string ChipConfigKeysMarkdown(const ChipConfig& values) {
  std::string text =
      "| key | type | unit | range | default | meaning |\n"
      "|---|---|---|---|---|---|\n";
  const std::vector<ChipConfigKey>& keys = ChipConfigKeys();
  for (size_t i = 0; i < keys.size(); ++i) {
    const ChipConfigKey& key = keys[i];
    text += "| `" + key.name + "` | " + key.type + " | " + key.unit + " | " +
            key.range + " | " + FormatMember(values, kKeys[i]) + " | " +
            key.description + " |\n";
  }
  return text;
}

Status ParseChipConfig(const std::string& text, const std::string& source_name,
                       ChipConfig* config) {
  VPSIM_CHECK(config != nullptr);
  ChipConfig parsed = *config;
  std::map<std::string, int, std::less<>> line_of_key;
  std::string_view rest = text;
  int line_number = 0;
  while (!rest.empty()) {
    ++line_number;
    const size_t newline = rest.find('\n');
    std::string_view line = rest.substr(0, newline);
    rest.remove_prefix(newline == std::string_view::npos ? rest.size()
                                                         : newline + 1);
    const std::string where =
        source_name + ":" + std::to_string(line_number) + ": ";
    line = Trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;

    const size_t equals = line.find('=');
    if (equals == std::string_view::npos) {
      return Status::Error(where + std::string(line) +
                           ": missing '=' (expected key = value)");
    }
    const std::string_view key = Trim(line.substr(0, equals));
    const std::string_view value = Trim(line.substr(equals + 1));
    if (key.empty()) {
      return Status::Error(where + "missing key before '='");
    }
    const KeySpec* spec = FindKey(key);
    if (spec == nullptr) {
      return Status::Error(where + std::string(key) + ": unknown key" +
                           Suggestion(key));
    }
    if (const auto it = line_of_key.find(key); it != line_of_key.end()) {
      return Status::Error(where + std::string(key) +
                           ": duplicate key (first set on line " +
                           std::to_string(it->second) + ")");
    }
    line_of_key.emplace(std::string(key), line_number);
    if (value.empty()) {
      return Status::Error(where + std::string(key) + ": empty value");
    }
    const std::string why =
        std::visit([&](auto member) { return Parse(value, &(parsed.*member)); },
                   spec->member);
    if (!why.empty()) {
      return Status::Error(where + std::string(key) + ": " + why);
    }
  }

  if (const std::optional<Violation> violation = FindViolation(parsed)) {
    // Point at the line that set the offending key; a key left at its
    // default has no line, and then the whole source is to blame.
    const auto it = line_of_key.find(violation->key);
    const std::string where =
        it == line_of_key.end()
            ? source_name + ": "
            : source_name + ":" + std::to_string(it->second) + ": ";
    return Status::Error(where + violation->message);
  }
  *config = std::move(parsed);
  return Status::Ok();
}

Status LoadChipConfig(const std::string& path, ChipConfig* config) {
  // A directory opens and reads as empty on Linux, which would silently give
  // the defaults.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    return Status::Error("cannot open chip config " + path +
                         ": is a directory");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    const std::error_code error(errno, std::generic_category());
    return Status::Error("cannot open chip config " + path + ": " +
                         error.message());
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) {
    return Status::Error("cannot read chip config " + path);
  }
  return ParseChipConfig(text.str(), path, config);
}

std::string ChipConfigToText(const ChipConfig& config) {
  std::string text =
      "# vpsim chip configuration. Keys are the members of ChipConfig\n"
      "# (chip_model/chip_config.h); '#' starts a comment; a key not given\n"
      "# keeps its built-in default.\n";
  const std::vector<ChipConfigKey>& keys = ChipConfigKeys();
  for (size_t i = 0; i < keys.size(); ++i) {
    const ChipConfigKey& key = keys[i];
    if (i == 0 || key.section != keys[i - 1].section) {
      text += "\n## " + key.section + "\n";
    }
    // [unit; range], so the file alone tells what a value means and may be;
    // on a line of its own when it does not fit after the description.
    const std::string bracket =
        "[" + (key.unit == "-" ? "" : key.unit + "; ") + key.range + "]";
    const std::string one_line = key.description + " " + bracket;
    text += one_line.size() <= kCommentWidth
                ? CommentLines(one_line)
                : CommentLines(key.description) + CommentLines(bracket);
    text += key.name + " = " + FormatMember(config, kKeys[i]) + "\n";
  }
  return text;
}

Status ResolveChipConfig(const std::string& name_or_path,
                         const std::string& configs_dir, ChipConfig* config) {
  namespace fs = std::filesystem;
  if (name_or_path.find('/') != std::string::npos ||
      name_or_path.ends_with(".cfg")) {
    return LoadChipConfig(name_or_path, config);
  }
  const fs::path path = fs::path(configs_dir) / (name_or_path + ".cfg");
  std::error_code error;
  if (!name_or_path.empty() && fs::is_regular_file(path, error)) {
    return LoadChipConfig(path.string(), config);
  }

  std::vector<std::string> names;
  for (fs::directory_iterator it(configs_dir, error), end; !error && it != end;
       it.increment(error)) {
    if (it->path().extension() == ".cfg") {
      names.push_back(it->path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  std::string message = "unknown chip config \"" + name_or_path + "\"; ";
  if (error) {
    message += "cannot list " + configs_dir + ": " + error.message();
  } else if (names.empty()) {
    message += "no .cfg files in " + configs_dir;
  } else {
    message += "shipped configs in " + configs_dir + ":";
    for (const std::string& name : names) message += " " + name;
  }
  return Status::Error(message + " (or give a path to a .cfg file)");
}

}  // namespace vpsim
