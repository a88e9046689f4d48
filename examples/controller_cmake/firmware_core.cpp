// The robot's side of a firmware on the EvITE controller: a controller of the e-puck2's capacities (24 sensor and
// 12 action clusters, lambda 500, mu 60: evite/controller/epuck2_capacities.hpp; docs/controller.md) in static
// storage, loaded from a table file's bytes (flash) and stepped once per control step by the firmware's loop. No
// heap, no exceptions.
#include <cstddef>
#include <cstdint>

#include "evite/controller/epuck2_capacities.hpp"
#include "evite/controller/host.hpp"
#include "evite/controller/table_file.hpp"

namespace {
using RobotController =
    evite::ctl::Controller<EVITE_EPUCK2_MAX_S, EVITE_EPUCK2_MAX_A, EVITE_EPUCK2_LAMBDA, EVITE_EPUCK2_MU>;
RobotController g_controller(0);
}  // namespace

/// Loads a table file's bytes; 0 when loaded, otherwise the refusal's evite::ctl::Status.
extern "C" int evite_firmware_load(const std::uint8_t* table, std::size_t bytes, std::uint64_t run_seed) {
  g_controller.reseed(evite::ctl::controller_seed(run_seed));
  return static_cast<int>(evite::ctl::load_table(&g_controller, table, bytes).status);
}

/// One control step: 8 raw IR values in, the wheel speeds (steps/s) out; 0 when the step succeeded.
extern "C" int evite_firmware_step(const float* ir, float* wheels) {
  return static_cast<int>(g_controller.step(ir, wheels));
}
