// A controller whose S(i, j) windows live outside the object (two blocks,
// as the firmware splits them between CCM and SRAM) decides, learns and
// saves exactly as the same controller with its windows inside.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/table_file.hpp"
#include "fixtures.hpp"

using namespace evite::ctl;

constexpr int kS = 6, kA = 5, kLam = 12, kMu = 7;
constexpr int kFirstRows = 11;  // rows of the first block; the other 19 go in the second

static std::uint8_t g_first[kFirstRows * kLam];
static std::uint8_t g_second[(kS * kA - kFirstRows) * kLam];

template <class T, int Pairs, int Lambda>
struct TwoBlocks {
  static_assert(Pairs == kS * kA && Lambda == kLam, "the test's sizes");
  static T* at(int p) { return p < kFirstRows ? g_first + p * Lambda : g_second + (p - kFirstRows) * Lambda; }
  T* row(int p) { return at(p); }
  const T* row(int p) const { return at(p); }
  void clear() {
    std::memset(g_first, 0, sizeof g_first);
    std::memset(g_second, 0, sizeof g_second);
  }
};

using Inline = Controller<kS, kA, kLam, kMu>;
using Split = Controller<kS, kA, kLam, kMu, 8, 2, TwoBlocks>;

TEST_CASE("split_windows_give_the_same_steps_and_table") {
  static Inline a(99);
  static Split b(99);
  ControllerParams p = evite_test::params(kLam, kMu, 5);
  CHECK(evite_test::configure_line(&a, p, kS, kA) == Status::Ok);
  CHECK(evite_test::configure_line(&b, p, kS, kA) == Status::Ok);
  PortableRng r(4);
  float s[8], ma[2], mb[2];
  int differ = 0, curious = 0;
  for (int t = 0; t < 4000; ++t) {
    evite_test::sensor_of(static_cast<int>(r.below(kS)), s);
    Decision da, db;
    CHECK(a.step(s, ma, &da) == Status::Ok);
    CHECK(b.step(s, mb, &db) == Status::Ok);
    differ += std::memcmp(ma, mb, sizeof ma) != 0 || da.action != db.action || da.mode != db.mode;
    curious += da.mode == Mode::Curious;
  }
  CHECK_EQ(differ, 0);
  CHECK(curious > 1000);  // the windows filled, so the scores read them
  // rows of both blocks are in use
  bool first_used = false, second_used = false;
  for (auto v : g_first) first_used = first_used || v != 0;
  for (auto v : g_second) second_used = second_used || v != 0;
  CHECK(first_used && second_used);
  static std::uint8_t fa[16384], fb[16384];
  std::size_t na = 0, nb = 0;
  CHECK(save_table(a, fa, sizeof fa, &na) == Status::Ok);
  CHECK(save_table(b, fb, sizeof fb, &nb) == Status::Ok);
  CHECK(na == nb && std::memcmp(fa, fb, na) == 0);
  // and the file loads back into the split build with the same windows
  static Split c(1);
  CHECK(load_table(&c, fa, na) == Status::Ok);
  for (int i = 0; i < kS; ++i)
    for (int j = 0; j < kA; ++j) {
      CHECK_EQ(c.window_size(i, j), a.window_size(i, j));
      for (int k = 0; k < a.window_size(i, j); ++k) CHECK_EQ(c.window_state(i, j, k), a.window_state(i, j, k));
    }
}

TEST_CASE("inline_windows_keep_the_controller_size") {
  // the default storage is the array it replaced: one state index per slot, inside the object
  static_assert(sizeof(InlineWindows<std::uint8_t, 288, 500>) == 288 * 500, "no overhead");
  // (up to one alignment's padding may go with the array that moved out)
  static_assert(sizeof(Split) + sizeof g_first + sizeof g_second + alignof(std::max_align_t) >= sizeof(Inline),
                "the windows moved out");
  CHECK(sizeof(Inline) - sizeof(Split) >= kS * kA * kLam - 8);
}

TEST_MAIN()
