# chip_model: the simulated T&L chip. Depends only on core.
vpsim_module(vpsim_chip DEPS vpsim_core)
