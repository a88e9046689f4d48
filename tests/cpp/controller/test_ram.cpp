// RAM of the controller per configuration: the paper's lam = 500 and
// mu = 60 with n_s * n_a <= 288 must fit the e-puck2's 192 KB; the table
// printed here is the one in docs/controller.md.
#include <cstdio>
#include <cstring>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/epuck2_capacities.hpp"

using evite::ctl::Controller;

inline constexpr unsigned long kEpuck2Ram = 192ul * 1024ul;  // STM32F407: 128 KB SRAM + 64 KB CCM

// the e-puck2 firmware's own capacities, then the other configurations of 288 pairs
using Epuck2 = Controller<EVITE_EPUCK2_MAX_S, EVITE_EPUCK2_MAX_A, EVITE_EPUCK2_LAMBDA, EVITE_EPUCK2_MU>;
static_assert(sizeof(Epuck2) <= kEpuck2Ram, "the e-puck2's capacities must fit its RAM");
static_assert(sizeof(Controller<18, 16, 500, 60>) <= kEpuck2Ram, "18 x 16 (288 pairs) must fit");
static_assert(sizeof(Controller<32, 9, 500, 60>) <= kEpuck2Ram, "32 x 9 (288 pairs) must fit");

// whether the file holds `line` as one of its lines
static bool doc_has_line(const char* path, const char* line) {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) return false;
  char buf[256];
  bool found = false;
  while (!found && std::fgets(buf, sizeof buf, f) != nullptr) found = std::strcmp(buf, line) == 0;
  std::fclose(f);
  return found;
}

template <int S, int A, int L, int M>
static void row() {
  const unsigned long b = sizeof(Controller<S, A, L, M>);
  char line[128];
  std::snprintf(line, sizeof line, "| %d | %d | %d | %d | %d | %lu | %.1f |\n", S, A, S * A, L, M, b, b / 1024.0);
  std::fputs(line, stdout);
  // docs/controller.md prints this very row (its λ and μ headers aside)
  CHECK(doc_has_line(EVITE_CONTROLLER_DOC, line));
}

TEST_CASE("each_size_is_the_row_docs_controller_md_prints") {
  std::printf("| max n_s | max n_a | pairs | lam | mu | bytes | KiB |\n|---|---|---|---|---|---|---|\n");
  row<24, 12, 500, 60>();
  row<18, 16, 500, 60>();
  row<32, 9, 500, 60>();
  row<30, 16, 500, 60>();
  row<32, 16, 500, 60>();
  row<12, 8, 100, 20>();
  row<64, 32, 500, 60>();
}

TEST_MAIN()
