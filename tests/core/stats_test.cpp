// Statistics groups: counters, formulas evaluated on read, Reset, the dump rows
// the analysis module reads, and lookup by name.
#include "core/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace vpsim {
namespace {

TEST(CounterTest, CountsSetsAndResets) {
  Counter c;
  EXPECT_EQ(c.value(), 0u);
  ++c;
  ++c;
  c += 40;
  EXPECT_EQ(c.value(), 42u);
  c.SetMax(10);  // lower: no change
  EXPECT_EQ(c.value(), 42u);
  c.SetMax(100);
  EXPECT_EQ(c.value(), 100u);
  c.Set(7);  // Set may lower
  EXPECT_EQ(c.value(), 7u);
  c.Reset();
  EXPECT_EQ(c.value(), 0u);
}

TEST(RatioTest, ZeroDenominatorGivesZero) {
  EXPECT_EQ(Ratio(5, 0), 0.0);
  EXPECT_EQ(Ratio(0, 0), 0.0);
  EXPECT_EQ(Ratio(-3, 0), 0.0);
  EXPECT_EQ(Ratio(1, 4), 0.25);
  EXPECT_EQ(Ratio(0, 4), 0.0);
  EXPECT_EQ(Ratio(3, -2), -1.5);
}

TEST(StatUnitTest, Names) {
  EXPECT_STREQ(ToString(Unit::kCount), "count");
  EXPECT_STREQ(ToString(Unit::kBytes), "bytes");
  EXPECT_STREQ(ToString(Unit::kBits), "bits");
  EXPECT_STREQ(ToString(Unit::kCycles), "cycles");
  EXPECT_STREQ(ToString(Unit::kRatio), "ratio");
  EXPECT_STREQ(ToString(Unit::kPixels), "pixels");
  EXPECT_STREQ(ToString(Unit::kNanoseconds), "ns");
}

// A small cache-like group, as a component would declare it.
class CacheStats {
 public:
  CacheStats()
      : group_("cache"),
        hits_(group_.AddCounter("hits", Unit::kCount, "lookups that hit")),
        misses_(
            group_.AddCounter("misses", Unit::kCount, "lookups that missed")) {
    group_.AddFormula("hit_ratio", Unit::kRatio, "hits / (hits + misses)",
                      [this] {
                        return Ratio(double(hits_.value()),
                                     double(hits_.value() + misses_.value()));
                      });
  }
  StatGroup& group() { return group_; }
  Counter& hits() { return hits_; }
  Counter& misses() { return misses_; }

 private:
  StatGroup group_;
  Counter& hits_;
  Counter& misses_;
};

TEST(StatGroupTest, CountersAndFormulasByName) {
  CacheStats stats;
  EXPECT_EQ(stats.group().name(), "cache");
  EXPECT_EQ(stats.group().Get("hits"), 0.0);
  EXPECT_EQ(stats.group().Get("hit_ratio"), 0.0);  // 0/0 is 0, not NaN
  stats.hits() += 3;
  ++stats.misses();
  EXPECT_EQ(stats.group().Get("hits"), 3.0);
  EXPECT_EQ(stats.group().Get("misses"), 1.0);
  EXPECT_EQ(stats.group().Get("hit_ratio"), 0.75);  // evaluated on read
  ++stats.misses();
  EXPECT_EQ(stats.group().Get("hit_ratio"), 0.6);
}

TEST(StatGroupTest, ResetZeroesCountersAndTheFormulasFollow) {
  CacheStats stats;
  stats.hits() += 5;
  stats.misses() += 5;
  ASSERT_EQ(stats.group().Get("hit_ratio"), 0.5);
  stats.group().Reset();
  EXPECT_EQ(stats.group().Get("hits"), 0.0);
  EXPECT_EQ(stats.group().Get("misses"), 0.0);
  EXPECT_EQ(stats.group().Get("hit_ratio"), 0.0);
  EXPECT_FALSE(std::isnan(stats.group().Get("hit_ratio")));
  ++stats.hits();  // counting goes on after a reset, through the same reference
  EXPECT_EQ(stats.group().Get("hit_ratio"), 1.0);
}

TEST(StatGroupTest, AppendToGivesOneRowPerStatistic) {
  CacheStats stats;
  stats.hits() += 2;
  stats.misses() += 6;
  std::vector<StatValue> rows;
  rows.push_back({"earlier", "row", Unit::kBytes, "kept", 1.0, false});
  stats.group().AppendTo(&rows);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].group, "earlier");  // appended, not replaced

  EXPECT_EQ(rows[1].group, "cache");
  EXPECT_EQ(rows[1].name, "hits");
  EXPECT_EQ(rows[1].unit, Unit::kCount);
  EXPECT_EQ(rows[1].description, "lookups that hit");
  EXPECT_EQ(rows[1].value, 2.0);
  EXPECT_FALSE(rows[1].is_formula);

  EXPECT_EQ(rows[2].name, "misses");
  EXPECT_EQ(rows[2].description, "lookups that missed");
  EXPECT_EQ(rows[2].value, 6.0);
  EXPECT_FALSE(rows[2].is_formula);

  EXPECT_EQ(rows[3].group, "cache");
  EXPECT_EQ(rows[3].name, "hit_ratio");
  EXPECT_EQ(rows[3].unit, Unit::kRatio);
  EXPECT_EQ(rows[3].description, "hits / (hits + misses)");
  EXPECT_EQ(rows[3].value, 0.25);
  EXPECT_TRUE(rows[3].is_formula);
}

TEST(StatGroupTest, EmptyGroupAppendsNothing) {
  StatGroup group("empty");
  std::vector<StatValue> rows;
  group.AppendTo(&rows);
  EXPECT_TRUE(rows.empty());
  group.Reset();  // harmless
}

TEST(StatGroupTest, CounterReferencesStayValidAsTheGroupGrows) {
  StatGroup group("bus");
  Counter& first = group.AddCounter("c0", Unit::kBytes, "first");
  std::vector<Counter*> all = {&first};
  for (int i = 1; i < 1000; ++i) {
    all.push_back(&group.AddCounter("c" + std::to_string(i), Unit::kBytes, ""));
  }
  for (size_t i = 0; i < all.size(); ++i) *all[i] += i;
  EXPECT_EQ(group.Get("c0"), 0.0);
  EXPECT_EQ(group.Get("c1"), 1.0);
  EXPECT_EQ(group.Get("c999"), 999.0);
  first += 17;
  EXPECT_EQ(group.Get("c0"), 17.0);
}

TEST(StatGroupTest, CountersUpToTwoToThe53AreExactInRows) {
  StatGroup group("big");
  Counter& c = group.AddCounter("bytes", Unit::kBytes, "");
  c.Set((uint64_t{1} << 53) - 1);
  std::vector<StatValue> rows;
  group.AppendTo(&rows);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].value, 9007199254740991.0);
  EXPECT_EQ(static_cast<uint64_t>(rows[0].value), (uint64_t{1} << 53) - 1);
}

TEST(StatGroupTest, GroupsAreIndependent) {
  CacheStats a, b;
  a.hits() += 1;
  b.misses() += 1;
  EXPECT_EQ(a.group().Get("hit_ratio"), 1.0);
  EXPECT_EQ(b.group().Get("hit_ratio"), 0.0);
  a.group().Reset();
  EXPECT_EQ(b.group().Get("misses"), 1.0);
}

TEST(StatGroupDeathTest, GetOfUnknownNameIsABug) {
  CacheStats stats;
  EXPECT_DEATH(stats.group().Get("hit_rate"), "no statistic named hit_rate");
}

}  // namespace
}  // namespace vpsim

namespace vpsim {
namespace {

TEST(StatGroupDeathTest, DuplicateNamesAreABug) {
  EXPECT_DEATH(
      {
        StatGroup group("g");
        group.AddCounter("x", Unit::kCount, "first");
        group.AddFormula("x", Unit::kRatio, "second", [] { return 0.0; });
      },
      "duplicate statistic g.x");
}

}  // namespace
}  // namespace vpsim
