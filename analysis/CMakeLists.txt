# analysis: the double-precision reference pipeline (GLM) and error metrics.
vpsim_module(vpsim_analysis DEPS vpsim_core glm::glm)
