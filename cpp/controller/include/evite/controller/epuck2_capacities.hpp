// The e-puck2 firmware's capacities: the most sensor clusters n_s and action
// clusters n_a a table may have on the robot, and the longest windows lambda
// and mu (docs/controller.md, "On the robot"). With the windows split between
// the STM32F407's 128 KB SRAM and 64 KB CCM, these fit its 192 KB.
//
// This file is the one place they are written. The firmware (main_pil.cpp),
// the C++ tools and the Python core include it; make and CMake read its
// #define lines (mk/embedded.mk, cpp/embedded/CMakeLists.txt) and Python has
// them from the core (evite._core.EPUCK2, evite.target.EPUCK2).
// tests/python/test_capacities.py reads this file on its own and fails when
// any of them holds other values. Keep each value on a line
// "#define EVITE_EPUCK2_NAME VALUE", a decimal integer, for make and CMake.
#pragma once

#define EVITE_EPUCK2_MAX_S 24
#define EVITE_EPUCK2_MAX_A 12
#define EVITE_EPUCK2_LAMBDA 500
#define EVITE_EPUCK2_MU 60
