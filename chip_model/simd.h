// How n-bit operations pack into the SIMD datapath's lanes, and what that
// costs in issues. This is the chip's counterpart of the paper's Table 3 idea
// (one 32-bit operation = two 16-bit = four 8-bit = eight 4-bit), made
// concrete for a datapath of simd_width_bits with the configured lane widths.
#ifndef VPSIM_CHIP_MODEL_SIMD_H_
#define VPSIM_CHIP_MODEL_SIMD_H_

#include <cstdint>

#include "chip_model/chip_config.h"

namespace vpsim {

struct SimdPacking {
  uint64_t issues = 0;        // datapath issues
  uint64_t active_lanes = 0;  // lanes that carried an operation
  uint64_t issued_lanes = 0;  // lanes issued (active + idle in the last issue)
  uint64_t operand_bits = 0;  // bits the operations needed
  uint64_t issued_bits = 0;   // datapath bits issued (issues * simd width)
  uint64_t lane_bits = 0;     // lane bits the operations occupied
};

// `ops` independent operations on `operand_bits`-bit operands, packed into
// lanes of config.LaneWidthFor(operand_bits), as many lanes per issue as the
// datapath holds. Only the last issue can be partly idle.
inline SimdPacking PackOperations(const ChipConfig& config, int operand_bits,
                                  uint64_t ops) {
  SimdPacking p;
  if (ops == 0) return p;
  const int lane = config.LaneWidthFor(operand_bits);
  const uint64_t lanes_per_issue = uint64_t(config.simd_width_bits / lane);
  p.issues = (ops + lanes_per_issue - 1) / lanes_per_issue;
  p.active_lanes = ops;
  p.issued_lanes = p.issues * lanes_per_issue;
  p.operand_bits = ops * uint64_t(operand_bits);
  p.issued_bits = p.issues * uint64_t(config.simd_width_bits);
  p.lane_bits = ops * uint64_t(lane);
  return p;
}

inline void operator+=(SimdPacking& a, const SimdPacking& b) {
  a.issues += b.issues;
  a.active_lanes += b.active_lanes;
  a.issued_lanes += b.issued_lanes;
  a.operand_bits += b.operand_bits;
  a.issued_bits += b.issued_bits;
  a.lane_bits += b.lane_bits;
}

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_SIMD_H_
