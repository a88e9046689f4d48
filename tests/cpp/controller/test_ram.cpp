// RAM of the controller per configuration: the paper's lambda = 500 and
// mu = 60 with n_s * n_a <= 288 must fit the e-puck2's 192 KB; the table
// printed here is the one in docs/controller.md.
#include <cstdio>

#include "check.hpp"
#include "evite/controller/controller.hpp"

using evite::ctl::Controller;

inline constexpr unsigned long kEpuck2Ram = 192ul * 1024ul;  // STM32F407: 128 KB SRAM + 64 KB CCM

static_assert(sizeof(Controller<24, 12, 500, 60>) <= kEpuck2Ram, "24 x 12 (288 pairs) must fit");
static_assert(sizeof(Controller<18, 16, 500, 60>) <= kEpuck2Ram, "18 x 16 (288 pairs) must fit");
static_assert(sizeof(Controller<32, 9, 500, 60>) <= kEpuck2Ram, "32 x 9 (288 pairs) must fit");

template <int S, int A, int L, int M>
static void row() {
  const unsigned long b = sizeof(Controller<S, A, L, M>);
  std::printf("| %d | %d | %d | %d | %d | %lu | %.1f |\n", S, A, S * A, L, M, b, b / 1024.0);
  // the windows dominate: at least one byte per S(i, j) slot
  CHECK(b >= static_cast<unsigned long>(S) * A * L);
}

int main() {
  std::printf("| max n_s | max n_a | pairs | lambda | mu | bytes | KiB |\n|---|---|---|---|---|---|---|\n");
  row<24, 12, 500, 60>();
  row<18, 16, 500, 60>();
  row<32, 9, 500, 60>();
  row<30, 16, 500, 60>();
  row<32, 16, 500, 60>();
  row<12, 8, 100, 20>();
  row<64, 32, 500, 60>();
  CHECK(sizeof(Controller<24, 12, 500, 60>) <= kEpuck2Ram);
  return evite_test::report("test_ram");
}
