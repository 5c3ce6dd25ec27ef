# viz: VTK output of runs (issue 7): .vtp frames, bits pictures, charts.
vpsim_module(vpsim_viz DEPS vpsim_api vpsim_driver vpsim_analysis vpsim_core
  PRIVATE_DEPS VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOImage
    VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingAnnotation
    VTK::RenderingFreeType VTK::InteractionStyle VTK::ChartsCore
    VTK::ViewsContext2D VTK::RenderingContextOpenGL2 X11::X11)
# The rendering back ends VTK picks at run time (OpenGL2, FreeType text,
# context 2D) register through its object factories.
vtk_module_autoinit(TARGETS vpsim_viz MODULES VTK::RenderingOpenGL2
  VTK::RenderingFreeType VTK::InteractionStyle VTK::RenderingContextOpenGL2)
