// Statistics groups: each component owns one, with named counters that carry a
// unit and a description, and derived values declared once as formulas over
// them (gem5's statistics::Group, Scalar and Formula). Counters are integers so
// that a frame's statistics are the same bit for bit on every run; formulas are
// evaluated when read.
//
// A group's name is its component ("bus", "transform"); counter names are flat
// ("position_bytes"), never hierarchy packed into a string.
#ifndef VPSIM_CORE_STATS_H_
#define VPSIM_CORE_STATS_H_

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

namespace vpsim {

enum class Unit { kCount, kBytes, kBits, kCycles, kRatio, kPixels, kNanoseconds };
const char* ToString(Unit unit);

class Counter {
 public:
  void operator+=(uint64_t n) { value_ += n; }
  void operator++() { ++value_; }
  void Set(uint64_t v) { value_ = v; }
  void SetMax(uint64_t v) {
    if (v > value_) value_ = v;
  }
  uint64_t value() const { return value_; }
  void Reset() { value_ = 0; }

 private:
  uint64_t value_ = 0;
};

// One row of a dump: what the analysis module reads.
struct StatValue {
  std::string group;
  std::string name;
  Unit unit;
  std::string description;
  double value;       // counters converted exactly (below 2^53)
  bool is_formula;
};

class StatGroup {
 public:
  explicit StatGroup(std::string name) : name_(std::move(name)) {}
  StatGroup(const StatGroup&) = delete;
  StatGroup& operator=(const StatGroup&) = delete;

  // The returned reference stays valid for the group's lifetime. Names are
  // unique within the group (CHECKed).
  Counter& AddCounter(std::string name, Unit unit, std::string description);
  // A derived value, e.g. occupancy = active / issued; evaluated on read.
  // A formula whose denominator is zero should return 0, not NaN.
  void AddFormula(std::string name, Unit unit, std::string description,
                  std::function<double()> formula);

  const std::string& name() const { return name_; }
  bool Has(const std::string& name) const;
  void Reset();
  void AppendTo(std::vector<StatValue>* out) const;
  // Value of a counter or formula by name; CHECKs that it exists.
  double Get(const std::string& name) const;

 private:
  struct CounterEntry {
    std::string name;
    Unit unit;
    std::string description;
    Counter counter;
  };
  struct FormulaEntry {
    std::string name;
    Unit unit;
    std::string description;
    std::function<double()> formula;
  };
  std::string name_;
  std::deque<CounterEntry> counters_;  // deque: stable references
  std::vector<FormulaEntry> formulas_;
};

// Safe ratio for formulas: 0 when the denominator is 0.
inline double Ratio(double num, double den) { return den == 0 ? 0.0 : num / den; }

}  // namespace vpsim

#endif  // VPSIM_CORE_STATS_H_
