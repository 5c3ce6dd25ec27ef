#include "core/stats.h"

#include "core/check.h"

namespace vpsim {

const char* ToString(Unit unit) {
  switch (unit) {
    case Unit::kCount: return "count";
    case Unit::kBytes: return "bytes";
    case Unit::kBits: return "bits";
    case Unit::kCycles: return "cycles";
    case Unit::kRatio: return "ratio";
    case Unit::kPixels: return "pixels";
    case Unit::kNanoseconds: return "ns";
  }
  return "unknown";
}

bool StatGroup::Has(const std::string& name) const {
  for (const CounterEntry& entry : counters_) {
    if (entry.name == name) return true;
  }
  for (const FormulaEntry& entry : formulas_) {
    if (entry.name == name) return true;
  }
  return false;
}

Counter& StatGroup::AddCounter(std::string name, Unit unit,
                               std::string description) {
  VPSIM_CHECK_MSG(!Has(name), ("duplicate statistic " + name_ + "." + name).c_str());
  counters_.push_back({std::move(name), unit, std::move(description), Counter()});
  return counters_.back().counter;
}

void StatGroup::AddFormula(std::string name, Unit unit, std::string description,
                           std::function<double()> formula) {
  VPSIM_CHECK_MSG(!Has(name), ("duplicate statistic " + name_ + "." + name).c_str());
  formulas_.push_back(
      {std::move(name), unit, std::move(description), std::move(formula)});
}

void StatGroup::Reset() {
  for (CounterEntry& entry : counters_) entry.counter.Reset();
}

void StatGroup::AppendTo(std::vector<StatValue>* out) const {
  for (const CounterEntry& entry : counters_) {
    out->push_back({name_, entry.name, entry.unit, entry.description,
                    static_cast<double>(entry.counter.value()), false});
  }
  for (const FormulaEntry& entry : formulas_) {
    out->push_back(
        {name_, entry.name, entry.unit, entry.description, entry.formula(), true});
  }
}

double StatGroup::Get(const std::string& name) const {
  for (const CounterEntry& entry : counters_) {
    if (entry.name == name) return static_cast<double>(entry.counter.value());
  }
  for (const FormulaEntry& entry : formulas_) {
    if (entry.name == name) return entry.formula();
  }
  VPSIM_CHECK_MSG(false, ("no statistic named " + name).c_str());
}

}  // namespace vpsim
