# fit: Ceres-fitted throughput models of a frame's cycles (issue 7) and the
# fitted fidelity level that predicts them without simulating the chip.
# yaml-cpp reads fit.json back (JSON is YAML).
find_package(yaml-cpp REQUIRED)
vpsim_module(vpsim_fit DEPS vpsim_chip Ceres::ceres PRIVATE_DEPS yaml-cpp)
