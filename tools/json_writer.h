// A small streaming JSON writer for results files: objects, arrays, strings
// (escaped), integers and doubles (shortest round-trip form; NaN and infinity,
// which JSON lacks, as null).
#ifndef VPSIM_TOOLS_JSON_WRITER_H_
#define VPSIM_TOOLS_JSON_WRITER_H_

#include <charconv>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace vpsim {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}
  ~JsonWriter() { out_ << '\n'; }

  void BeginObject() { Open('{'); }
  void EndObject() { Close('}'); }
  void BeginArray() { Open('['); }
  void EndArray() { Close(']'); }
  void Key(const std::string& key) {
    Separate();
    String(key);
    out_ << ':';
    after_key_ = true;
  }
  void Value(const std::string& v) { Separate(); String(v); }
  void Value(const char* v) { Value(std::string(v)); }
  void Value(uint64_t v) { Separate(); out_ << v; }
  void Value(bool v) { Separate(); out_ << (v ? "true" : "false"); }
  void Value(double v) {
    Separate();
    if (!std::isfinite(v)) {
      out_ << "null";
      return;
    }
    char text[32];
    const auto r = std::to_chars(text, text + sizeof text, v);
    out_.write(text, r.ptr - text);
  }
  template <typename T>
  void Field(const std::string& key, const T& v) {
    Key(key);
    Value(v);
  }
  void Field(const std::string& key, const double* v, int n) {
    Key(key);
    BeginArray();
    for (int i = 0; i < n; ++i) Value(v[i]);
    EndArray();
  }

 private:
  void Open(char c) {
    Separate();
    out_ << c;
    first_.push_back(true);
  }
  void Close(char c) {
    out_ << c;
    first_.pop_back();
  }
  void Separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_.empty()) {
      if (!first_.back()) out_ << ',';
      first_.back() = false;
    }
  }
  void String(const std::string& s) {
    out_ << '"';
    for (unsigned char c : s) {
      if (c == '"' || c == '\\') {
        out_ << '\\' << c;
      } else if (c < 0x20) {
        char esc[8];
        std::snprintf(esc, sizeof esc, "\\u%04x", c);
        out_ << esc;
      } else {
        out_ << c;
      }
    }
    out_ << '"';
  }
  std::ostream& out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

}  // namespace vpsim

#endif  // VPSIM_TOOLS_JSON_WRITER_H_
