# driver: precision planning, stream encoding, submission to the chip.
vpsim_module(vpsim_driver DEPS vpsim_chip vpsim_core)
