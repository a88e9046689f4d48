// The table file: round trip, and every kind of bad file refused with its
// own status while the controller stays as it was.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "check.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/table_file.hpp"
#include "fixtures.hpp"

using namespace evite::ctl;
using namespace evite::ctl::table;
using evite_test::configure_line;

// the header byte of each parameter as docs/table-format.md gives it, written here again on purpose: the test holds
// the field table (EVITE_CONTROLLER_PARAMS) to the documented format, and corrupts files at these bytes
struct Documented {
  const char* name;
  std::uint32_t byte;
};
constexpr Documented kDocumented[] = {
    {"lam", 36},    {"mu", 40},         {"babble_threshold", 44}, {"sample_tries", 48},
    {"alpha", 52},  {"curious_probability", 56}, {"eps_sensor", 60}, {"eps_motor", 64},
    {"sensor_space", 68}, {"ir_table", 69}, {"babble_test", 70},   {"motor_vector", 71}};

// the documented byte of a parameter
static std::uint32_t at(const char* name) {
  for (const Documented& d : kDocumented)
    if (std::strcmp(d.name, name) == 0) return d.byte;
  CHECK(!"a parameter the document names");
  return 0;
}

using C = Controller<6, 4, 10, 8>;
static std::uint8_t g_file[16384];
static std::size_t g_size = 0;

// a trained controller and its file
static void make_file(C* c) {
  ControllerParams p = evite_test::params(10, 8, 4);
  p.alpha = 0.25f;
  p.curious_probability = 0.9f;
  p.eps_sensor = 450.0f;
  p.eps_motor = 333.0f;
  CHECK(configure_line(c, p, 5, 3) == Status::Ok);
  PortableRng r(3);
  float s[8], m[2] = {0.0f, 0.0f};
  for (int t = 0; t < 600; ++t) {
    evite_test::sensor_of(static_cast<int>(r.below(5)), s);
    CHECK(c->step(s, m, nullptr) == Status::Ok);
  }
  CHECK(save_table(*c, g_file, sizeof g_file, &g_size) == Status::Ok);
  CHECK_EQ(g_size, table_bytes(*c));
}

// the trained controller whose file g_file holds, made once
static C& trained() {
  static C c(1);
  static bool made = false;
  if (!made) {
    make_file(&c);
    made = true;
  }
  return c;
}

static void refix_crc(std::uint8_t* f, std::size_t n) { store_u32(f + n - 4, crc32(f, n - 4)); }

TEST_CASE("round_trip_is_exact") {
  trained();
  static C a(1), b(2);
  make_file(&a);
  CHECK(load_table(&b, g_file, g_size) == Status::Ok);
  static std::uint8_t again[16384];
  std::size_t n2 = 0;
  CHECK(save_table(b, again, sizeof again, &n2) == Status::Ok);
  CHECK_EQ(n2, g_size);
  CHECK(std::memcmp(again, g_file, g_size) == 0);
  // counts and entropies are rebuilt from the windows
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 3; ++j) {
      CHECK_EQ(a.q(i, j), b.q(i, j));
      CHECK_EQ(a.stay_probability(i, j), b.stay_probability(i, j));
      CHECK_EQ(a.clogc_sum(i, j), b.clogc_sum(i, j));
      CHECK_EQ(a.babbling(i), b.babbling(i));
      CHECK_EQ(a.mu_action_count(i, j), b.mu_action_count(i, j));
    }
  CHECK_EQ(b.params().alpha, 0.25f);
  CHECK_EQ(b.params().babble_threshold, 4u);
  CHECK_EQ(b.params().eps_motor, 333.0f);
  // the file's layout: magic, aligned sections, CRC at the end
  CHECK(std::memcmp(g_file, "EVITETBL", 8) == 0);
  const Layout l = layout(5, 3, 8, 2, 10, 8);
  CHECK_EQ(l.file_bytes, g_size);
  CHECK_EQ(l.window_states % 8, 0u);
  CHECK_EQ(l.mu_actions % 8, 0u);
  CHECK_EQ(crc32(reinterpret_cast<const std::uint8_t*>("123456789"), 9), 0xCBF43926u);
  // too small an output buffer
  std::size_t n3 = 0;
  CHECK(save_table(a, again, g_size - 1, &n3) == Status::BufferTooSmall);
}

// apply a corruption to a copy of the good file and expect a status;
// the loaded controller must keep its tables
static void expect_refused(const char* what, Status want, void (*corrupt)(std::uint8_t*, std::size_t*)) {
  static std::uint8_t f[16384 + 8];
  std::memcpy(f, g_file, g_size);
  std::size_t n = g_size;
  corrupt(f, &n);
  static C probe(9);
  static std::uint8_t before[16384], after[16384];
  std::size_t nb = 0, na = 0;
  CHECK(load_table(&probe, g_file, g_size) == Status::Ok);
  CHECK(save_table(probe, before, sizeof before, &nb) == Status::Ok);
  const Status got = load_table(&probe, f, n).status;
  if (got != want) std::fprintf(stderr, "%s: got %s, want %s\n", what, status_name(got), status_name(want));
  CHECK(got == want);
  CHECK(validate_table<C>(f, n) == want);
  CHECK(save_table(probe, after, sizeof after, &na) == Status::Ok);
  CHECK(na == nb && std::memcmp(before, after, nb) == 0);
}

TEST_CASE("bad_files_are_refused_with_their_reason") {
  trained();
  expect_refused("empty", Status::TableTruncated, [](std::uint8_t*, std::size_t* n) { *n = 0; });
  expect_refused("header cut", Status::TableTruncated, [](std::uint8_t*, std::size_t* n) { *n = 40; });
  expect_refused("payload cut", Status::TableTruncated, [](std::uint8_t*, std::size_t* n) { *n -= 1; });
  expect_refused("magic", Status::TableBadMagic, [](std::uint8_t* f, std::size_t*) { f[3] = 'X'; });
  expect_refused("version", Status::TableBadVersion, [](std::uint8_t* f, std::size_t*) { store_u32(f + kOffVersion, 3); });
  expect_refused("option in version 1", Status::TableBadHeader, [](std::uint8_t* f, std::size_t* n) {
    f[at("motor_vector")] = 1;
    refix_crc(f, *n);
  });
  expect_refused("version 2 with default options", Status::TableBadHeader, [](std::uint8_t* f, std::size_t* n) {
    store_u32(f + kOffVersion, 2);
    refix_crc(f, *n);
  });
  expect_refused("sensor space out of range", Status::TableBadParameter, [](std::uint8_t* f, std::size_t* n) {
    store_u32(f + kOffVersion, 2);
    f[at("sensor_space")] = 3;
    refix_crc(f, *n);
  });
  expect_refused("babble test out of range", Status::TableBadParameter, [](std::uint8_t* f, std::size_t* n) {
    store_u32(f + kOffVersion, 2);
    f[at("babble_test")] = 3;
    refix_crc(f, *n);
  });
  expect_refused("header size", Status::TableBadHeader,
                 [](std::uint8_t* f, std::size_t*) { store_u32(f + kOffHeaderBytes, 96); });
  expect_refused("file size", Status::TableBadHeader,
                 [](std::uint8_t* f, std::size_t*) { store_u32(f + kOffFileBytes, load_u32(f + kOffFileBytes) + 8); });
  expect_refused("zero clusters", Status::TableBadHeader, [](std::uint8_t* f, std::size_t*) { store_u32(f + kOffNa, 0); });
  expect_refused("sensor dim", Status::TableDimensionMismatch,
                 [](std::uint8_t* f, std::size_t*) { store_u32(f + kOffSensorDim, 6); });
  expect_refused("n_s above capacity", Status::TableTooLarge, [](std::uint8_t* f, std::size_t*) { store_u32(f + kOffNs, 7); });
  expect_refused("n_a above capacity", Status::TableTooLarge, [](std::uint8_t* f, std::size_t*) { store_u32(f + kOffNa, 5); });
  expect_refused("lambda above capacity", Status::TableTooLarge,
                 [](std::uint8_t* f, std::size_t*) { store_u32(f + at("lam"), 11); });
  expect_refused("mu above capacity", Status::TableTooLarge, [](std::uint8_t* f, std::size_t*) { store_u32(f + at("mu"), 9); });
  expect_refused("trailing byte", Status::TableSizeMismatch, [](std::uint8_t* f, std::size_t* n) { f[(*n)++] = 0; });
  expect_refused("crc", Status::TableBadCrc, [](std::uint8_t* f, std::size_t* n) { f[*n / 2] ^= 0x10; });
  expect_refused("reserved", Status::TableBadHeader, [](std::uint8_t* f, std::size_t* n) {
    std::uint32_t b = kHeaderBytes - 1;  // the last byte no parameter holds
    while (is_param_byte(b)) --b;
    f[b] = 1;
    refix_crc(f, *n);
  });
  expect_refused("padding", Status::TableBadPadding, [](std::uint8_t* f, std::size_t* n) {
    const Layout l = layout(5, 3, 8, 2, 10, 8);
    f[l.mu_actions - 1] = 1;  // the gap after mu_sizes: 5 u32 = 20 bytes, padded to 24
    refix_crc(f, *n);
  });
  expect_refused("alpha", Status::TableBadParameter, [](std::uint8_t* f, std::size_t* n) {
    store_f32(f + at("alpha"), 1.5f);
    refix_crc(f, *n);
  });
  expect_refused("threshold above lambda", Status::TableBadParameter, [](std::uint8_t* f, std::size_t* n) {
    store_u32(f + at("babble_threshold"), 11);
    refix_crc(f, *n);
  });
  expect_refused("threshold zero", Status::TableBadParameter, [](std::uint8_t* f, std::size_t* n) {
    store_u32(f + at("babble_threshold"), 0);
    refix_crc(f, *n);
  });
  expect_refused("NaN sensor centre", Status::TableNonFiniteCentre, [](std::uint8_t* f, std::size_t* n) {
    store_f32(f + layout(5, 3, 8, 2, 10, 8).sensor_centres + 4 * 17, std::nanf(""));
    refix_crc(f, *n);
  });
  expect_refused("inf motor centre", Status::TableNonFiniteCentre, [](std::uint8_t* f, std::size_t* n) {
    store_f32(f + layout(5, 3, 8, 2, 10, 8).motor_centres + 4, 1.0f / 0.0f);
    refix_crc(f, *n);
  });
  expect_refused("box lo > hi", Status::TableBadBox, [](std::uint8_t* f, std::size_t* n) {
    const Layout l = layout(5, 3, 8, 2, 10, 8);
    store_f32(f + l.box_lo + 8, load_f32(f + l.box_hi + 8) + 1.0f);
    refix_crc(f, *n);
  });
  expect_refused("window longer than lambda", Status::TableBadWindow, [](std::uint8_t* f, std::size_t* n) {
    store_u32(f + layout(5, 3, 8, 2, 10, 8).window_sizes + 4 * 2, 11);
    refix_crc(f, *n);
  });
  expect_refused("unknown next state", Status::TableBadWindow, [](std::uint8_t* f, std::size_t* n) {
    const Layout l = layout(5, 3, 8, 2, 10, 8);
    store_u32(f + l.window_sizes, 10);
    store_u16(f + l.window_states + 2 * 3, 5);
    refix_crc(f, *n);
  });
  expect_refused("window padding", Status::TableBadWindow, [](std::uint8_t* f, std::size_t* n) {
    const Layout l = layout(5, 3, 8, 2, 10, 8);
    store_u32(f + l.window_sizes, 2);
    store_u16(f + l.window_states + 2 * 5, 1);
    refix_crc(f, *n);
  });
  expect_refused("unknown mu action", Status::TableBadMuWindow, [](std::uint8_t* f, std::size_t* n) {
    const Layout l = layout(5, 3, 8, 2, 10, 8);
    store_u32(f + l.mu_sizes, 8);
    store_u16(f + l.mu_actions + 2 * 7, 3);
    refix_crc(f, *n);
  });
  expect_refused("mu window longer than mu", Status::TableBadMuWindow, [](std::uint8_t* f, std::size_t* n) {
    store_u32(f + layout(5, 3, 8, 2, 10, 8).mu_sizes + 4, 9);
    refix_crc(f, *n);
  });
}

// every option away from its default: version 2, the options at bytes 68..71
TEST_CASE("a_refusal_of_the_version_reads_the_files_own") {
  trained();
  static std::uint8_t f[16384 + 8];
  std::memcpy(f, g_file, g_size);
  CHECK(file_version(f, g_size) == kVersion1);
  store_u32(f + kOffVersion, 7);
  CHECK(file_version(f, g_size) == 7);
  CHECK(file_version(f, kOffVersion + 3) == 0);  // too short to hold one
  CHECK(file_version(nullptr, 0) == 0);
}

TEST_CASE("options_go_into_a_version_2_header") {
  trained();
  static C a(1), b(2);
  ControllerParams p = evite_test::params(10, 8, 25);
  p.sensor_space = SensorSpace::Log;
  p.ir_table = IrTable::Webots6;
  p.babble_test = BabbleTest::SumBelow;
  p.motor_vector = MotorVector::Hold;
  CHECK(configure_line(&a, p, 5, 3) == Status::Ok);
  PortableRng r(3);
  float s[8], m[2];
  for (int t = 0; t < 300; ++t) {
    evite_test::sensor_of(static_cast<int>(r.below(5)), s);
    CHECK(a.step(s, m, nullptr) == Status::Ok);
  }
  static std::uint8_t f[16384], again[16384];
  std::size_t n = 0, n2 = 0;
  CHECK(save_table(a, f, sizeof f, &n) == Status::Ok);
  CHECK_EQ(load_u32(f + kOffVersion), 2u);
  CHECK_EQ(f[at("sensor_space")], 2);
  CHECK_EQ(f[at("ir_table")], 1);
  CHECK_EQ(f[at("babble_test")], 2);
  CHECK_EQ(f[at("motor_vector")], 1);
  for (std::uint32_t b = kOffParams; b < kHeaderBytes; ++b) CHECK(is_param_byte(b) || f[b] == 0);  // reserved: zero
  CHECK(load_table(&b, f, n) == Status::Ok);
  CHECK(b.params().sensor_space == SensorSpace::Log && b.params().ir_table == IrTable::Webots6);
  CHECK(b.params().babble_test == BabbleTest::SumBelow && b.params().motor_vector == MotorVector::Hold);
  CHECK(save_table(b, again, sizeof again, &n2) == Status::Ok);
  CHECK(n2 == n && std::memcmp(again, f, n) == 0);
  int babbling = 0;
  for (int i = 0; i < 5; ++i) {
    CHECK_EQ(b.babbling(i), a.babbling(i));
    babbling += a.babbling(i);
  }
  CHECK(babbling < 5);
  // a sum_below threshold above lambda * n_a is refused
  store_u32(f + at("babble_threshold"), 10 * 3 + 1);
  refix_crc(f, n);
  CHECK(validate_table<C>(f, n) == Status::TableBadParameter);
  // one option alone makes version 2; none, version 1
  p = ControllerParams{};
  p.lam = 10;
  p.mu = 8;
  for (int k = 0; k < 5; ++k) {
    ControllerParams q = p;
    if (k == 1) q.sensor_space = SensorSpace::Distance;
    if (k == 2) q.ir_table = IrTable::Webots6;
    if (k == 3) q.babble_test = BabbleTest::SomeUntried;
    if (k == 4) q.motor_vector = MotorVector::Hold;
    CHECK(configure_line(&a, q, 5, 3) == Status::Ok);
    CHECK(save_table(a, f, sizeof f, &n) == Status::Ok);
    CHECK_EQ(load_u32(f + kOffVersion), k == 0 ? 1u : 2u);
    CHECK(load_table(&b, f, n) == Status::Ok);
  }
}

TEST_CASE("each_parameter_lies_at_its_documented_byte") {
  trained();
  for (const Documented& d : kDocumented) {
    const evite::fields::Field* f = evite::fields::find<ControllerParams>(d.name);
    CHECK(f != nullptr && f->header.byte == static_cast<int>(d.byte));
    for (std::uint32_t b = d.byte; b < d.byte + (f && f->kind == evite::fields::Kind::Option ? 1u : 4u); ++b)
      CHECK(is_param_byte(b));
  }
  // a refused parameter is named
  static std::uint8_t f[16384];
  std::memcpy(f, g_file, g_size);
  store_f32(f + at("alpha"), 1.5f);
  refix_crc(f, g_size);
  const Outcome o = validate_table<C>(f, g_size);
  CHECK(o == Status::TableBadParameter && o.field && std::strcmp(o.field, "alpha") == 0);
}

TEST_MAIN()
