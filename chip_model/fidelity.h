// Timing fidelity of the chip model (DESIGN.md, "Fidelity levels"). Both
// levels run the same bit-exact arithmetic and produce the same output
// vertices; only the cycle statistics differ.
//   approximate: per-batch analytic timing (timing_model.h), the fast default;
//   cycle:       stage-by-stage cycle stepping with FIFOs, stalls and bus
//                bursts (cycle_model.h), the timing reference.
#ifndef VPSIM_CHIP_MODEL_FIDELITY_H_
#define VPSIM_CHIP_MODEL_FIDELITY_H_

#include <atomic>
#include <string>

#include "core/status.h"

namespace vpsim {

enum class Fidelity { kApproximate, kCycle };

inline const char* ToString(Fidelity fidelity) {
  return fidelity == Fidelity::kCycle ? "cycle" : "approximate";
}

// "approximate" or "cycle"; anything else is an error naming the value.
inline Status ParseFidelity(const std::string& text, Fidelity* fidelity) {
  if (text == "approximate") {
    *fidelity = Fidelity::kApproximate;
  } else if (text == "cycle") {
    *fidelity = Fidelity::kCycle;
  } else {
    return Status::Error("fidelity " + text + ": expected approximate or cycle");
  }
  return Status::Ok();
}

// The fidelity a Chip gets when its creator does not choose one (the driver
// and the API create chips from a ChipConfig alone). Process-wide; set it
// before creating the context. Prefer what is per chip: Chip's constructor
// argument or set_fidelity(), and through the API, per context,
// vpHint(VP_FIDELITY_HINT, VP_APPROXIMATE_FIDELITY | VP_CYCLE_FIDELITY).
inline std::atomic<Fidelity>& DefaultFidelityStorage() {
  static std::atomic<Fidelity> fidelity{Fidelity::kApproximate};
  return fidelity;
}
inline void SetDefaultFidelity(Fidelity fidelity) { DefaultFidelityStorage() = fidelity; }
inline Fidelity DefaultFidelity() { return DefaultFidelityStorage(); }

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_FIDELITY_H_
