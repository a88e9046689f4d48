// Whether a table fits a build: the sizes a header declares, the first one
// above a capacity, and that a controller refuses exactly the tables this
// says do not fit.
#include <cstdint>
#include <cstring>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/table_file.hpp"
#include "evite/controller/table_fit.hpp"
#include "fixtures.hpp"

using namespace evite::ctl;

using Big = Controller<8, 6, 12, 10>;
using Small = Controller<5, 4, 10, 8>;
static std::uint8_t g_file[32768];

// a table of n_s x n_a with windows lambda, mu from the big build
static std::size_t make_table(int n_s, int n_a, std::uint32_t lambda, std::uint32_t mu) {
  static Big c;
  ControllerParams p = evite_test::params(lambda, mu);
  CHECK(evite_test::configure_line(&c, p, n_s, n_a) == Status::Ok);
  std::size_t n = 0;
  CHECK(save_table(c, g_file, sizeof g_file, &n) == Status::Ok);
  return n;
}

TEST_CASE("header_sizes_are_read_back") {
  const std::size_t n = make_table(7, 5, 11, 9);
  TableSizes s;
  CHECK(table_sizes(g_file, n, &s));
  CHECK_EQ(s.n_s, 7u);
  CHECK_EQ(s.n_a, 5u);
  CHECK_EQ(s.lam, 11u);
  CHECK_EQ(s.mu, 9u);
  CHECK(!table_sizes(g_file, table::kHeaderBytes - 1, &s));
  CHECK(!table_sizes(nullptr, n, &s));
}

TEST_CASE("compiled_sizes_are_the_template_capacities") {
  constexpr TableSizes c = compiled_sizes<Small>();
  static_assert(c.n_s == 5 && c.n_a == 4 && c.lam == 10 && c.mu == 8, "capacities of Controller<5, 4, 10, 8>");
}

TEST_CASE("first_excess_names_the_first_size_over") {
  const TableSizes cap{24, 12, 500, 60};
  CHECK(first_excess({24, 12, 500, 60}, cap).name == nullptr);
  const TableExcess a = first_excess({40, 12, 500, 60}, cap);
  CHECK(std::strcmp(a.name, "n_s") == 0 && a.needed == 40 && a.compiled == 24);
  // n_s is named before n_a, n_a before lambda, lambda before mu
  CHECK(std::strcmp(first_excess({40, 13, 600, 70}, cap).name, "n_s") == 0);
  CHECK(std::strcmp(first_excess({1, 13, 600, 70}, cap).name, "n_a") == 0);
  CHECK(std::strcmp(first_excess({1, 1, 600, 70}, cap).name, "lam") == 0);
  const TableExcess m = first_excess({1, 1, 1, 61}, cap);
  CHECK(std::strcmp(m.name, "mu") == 0 && m.needed == 61 && m.compiled == 60);
}

// the controller's own refusal (TableTooLarge) agrees with first_excess on every size
TEST_CASE("small_build_refuses_exactly_what_does_not_fit") {
  static Small s;
  const TableSizes cap = compiled_sizes<Small>();
  const int sizes[][4] = {{5, 4, 10, 8}, {6, 4, 10, 8}, {5, 5, 10, 8}, {5, 4, 11, 8}, {5, 4, 10, 9}, {3, 2, 4, 3}, {8, 6, 12, 10}};
  for (const auto& z : sizes) {
    const std::size_t n = make_table(z[0], z[1], static_cast<std::uint32_t>(z[2]), static_cast<std::uint32_t>(z[3]));
    TableSizes need;
    CHECK(table_sizes(g_file, n, &need));
    const bool fits = first_excess(need, cap).name == nullptr;
    const Status st = load_table(&s, g_file, n).status;
    CHECK(fits ? st == Status::Ok : st == Status::TableTooLarge);
  }
}

TEST_MAIN()
