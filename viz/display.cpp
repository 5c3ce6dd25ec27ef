#include "viz/display.h"

#include <X11/Xlib.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>

#include <cstdlib>
#include <mutex>

namespace vpsim::viz {

bool DisplayAvailable(std::string* why) {
  static std::once_flag once;
  static bool available = false;
  static std::string reason;
  std::call_once(once, [] {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0') {
      reason = "DISPLAY is not set";
      return;
    }
    Display* x = XOpenDisplay(nullptr);
    if (x == nullptr) {
      reason = std::string("cannot open X display '") + display + "'";
      return;
    }
    // Kept open for the life of the process, on purpose: an X server such
    // as Xvfb resets when its last client disconnects, and a VTK window that
    // connects during the reset aborts ("bad X server connection"). Each
    // VTK window opens and closes its own connection, so without this one
    // the picture and the charts after it would race the reset.
    static Display* const held = x;
    static_cast<void>(held);
    // Only now is it safe to let VTK make a window; SupportsOpenGL opens a
    // context of its own and reports whether GLX gives it a usable one.
    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    if (window->SupportsOpenGL() == 0) {
      reason = std::string("X display '") + display +
               "' has no usable OpenGL for VTK";
      return;
    }
    available = true;
  });
  if (why != nullptr) *why = reason;
  return available;
}

std::string NoDisplayMessage(const std::string& why) {
  return "pictures need a display (" + why + "): run under xvfb-run -a";
}

}  // namespace vpsim::viz
