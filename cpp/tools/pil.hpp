// evite-controller pil: the simulator on this host, the controller on an
// emulated Cortex-M4 (QEMU), in closed loop over a serial line.
#pragma once

namespace evite::tools {

/// Runs `evite-controller pil ...` (argv[1] is "pil"); returns the exit status.
int run_pil(int argc, char** argv);

}  // namespace evite::tools
