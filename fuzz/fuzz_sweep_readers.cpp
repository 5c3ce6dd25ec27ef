// libFuzzer: the sweep's three readers on arbitrary text, picked by the first
// byte: 0 the spec (sweep/spec.h; then the grid of a small accepted one), 1
// a results table (sweep/results_table.h; an accepted table written again
// must read back the same), 2 a point journal (sweep/point_result.h). Any
// input may be rejected; none may crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sweep/grid.h"
#include "sweep/point_result.h"
#include "sweep/results_table.h"
#include "sweep/spec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 3) {
    case 0: {
      vpsim::sweep::Spec spec;
      if (!vpsim::sweep::ParseSpec(text, "fuzz.yaml", &spec).ok()) return 0;
      vpsim::sweep::CanonicalHash(vpsim::sweep::CanonicalText(spec));
      // The expansion is linear in max_points (up to 10^6): keep it small.
      if (spec.max_points > 4096) return 0;
      vpsim::sweep::Grid grid;
      (void)vpsim::sweep::ExpandGrid(spec, &grid);
      return 0;
    }
    case 1: {
      vpsim::sweep::ResultsTable table;
      if (!vpsim::sweep::ParseResultsCsv(text, "fuzz.csv", &table).ok())
        return 0;
      const std::string csv = table.ToCsv();
      vpsim::sweep::ResultsTable again;
      if (!vpsim::sweep::ParseResultsCsv(csv, "again.csv", &again).ok() ||
          again.ToCsv() != csv) {
        std::abort();  // a table the writer cannot read back
      }
      (void)table.ToJson({"key"});
      return 0;
    }
    default: {
      // The hash the text claims, so the table behind it is parsed too.
      std::string hash;
      const size_t at = text.find("\nspec ");
      if (at != std::string::npos) {
        const size_t end = text.find('\n', at + 6);
        hash = text.substr(at + 6, end == std::string::npos ? std::string::npos
                                                            : end - at - 6);
      }
      vpsim::sweep::PointResult point;
      (void)vpsim::sweep::ParsePoint(text, "fuzz.point", hash, &point);
      return 0;
    }
  }
}
