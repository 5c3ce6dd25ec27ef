# core: what every module shares: fixed-point arithmetic, statistics groups,
# status and checks. No third-party dependencies.
vpsim_module(vpsim_core)
