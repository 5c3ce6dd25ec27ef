// A rendered VTK window to a PNG file (internal to viz/).
#ifndef VPSIM_VIZ_PNG_OUTPUT_H_
#define VPSIM_VIZ_PNG_OUTPUT_H_

#include <vtkRenderWindow.h>

#include <string>

#include "core/status.h"

namespace vpsim::viz {

// Reads the window's back buffer (RGB) and writes it; `what` prefixes an
// error (which names the path).
Status WriteWindowPng(vtkRenderWindow* window, const std::string& path,
                      const std::string& what);

}  // namespace vpsim::viz

#endif  // VPSIM_VIZ_PNG_OUTPUT_H_
