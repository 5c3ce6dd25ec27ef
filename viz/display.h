// Whether VTK can render here. Debian's VTK renders through an X window even
// off screen, and without an X display it aborts the process; so every
// picture and chart asks first and, without one, the caller says that
// pictures need a display (run under `xvfb-run -a`) and writes the rest.
#ifndef VPSIM_VIZ_DISPLAY_H_
#define VPSIM_VIZ_DISPLAY_H_

#include <string>

namespace vpsim::viz {

// True when DISPLAY is set, XOpenDisplay opens it and VTK's render window
// reports OpenGL support there; else false and *why (may be null) says which.
// The answer is computed once per process.
bool DisplayAvailable(std::string* why = nullptr);

// The message for a picture that was not made, naming the reason.
std::string NoDisplayMessage(const std::string& why);

}  // namespace vpsim::viz

#endif  // VPSIM_VIZ_DISPLAY_H_
