// The host build of the EvITE controller: the capacities that the Python
// experiments and the standalone evite-controller binary share, so that a
// table file learned in one runs identically in the other.
#pragma once

#include <cstdint>

#include "evite/controller/controller.hpp"

namespace evite::ctl {

/// n_s <= 1280 sensor clusters, n_a <= 32 action clusters, lambda <= 500, mu <= 60.
/// The paper's sensor epsilon (450 raw IR units) gives 600 to 1,200 sensor
/// clusters over an archive of 100,000 steps, and the default motor epsilon
/// (150 steps/s) 8 to 32 motor clusters (docs/evolution.md); the object takes
/// about 150 MB, so it lives on the heap, where a configuration writes (and
/// the system maps) only the rows its n_s x n_a clusters use: a few MB for
/// 24 x 12. The microcontroller builds use
/// small capacities (docs/controller.md).
using HostController = Controller<1280, 32, 500, 60>;

/// The controller's seed for a run seed: the world takes the run seed itself,
/// the controller this one (an odd constant added, so the two generators never
/// share a seed).
constexpr std::uint64_t controller_seed(std::uint64_t run_seed) { return run_seed + 0x9E3779B97F4A7C15ull; }

}  // namespace evite::ctl
