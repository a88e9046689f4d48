// The firmware-like program shared by the host build and the Cortex-M4
// build: make a table from a recorded run of the fake robot, write it to a
// table file in memory, load it back, then loop read sensors -> decide ->
// write motors. Each step prints one line with the decision and the two
// wheel commands as IEEE-754 bit patterns, so outputs compare byte for byte;
// then the sensor spaces' transforms of a few readings, as bit patterns too.
#pragma once

#include <cstddef>
#include <cstdint>

#include "evite/controller.hpp"
#include "evite/robot/ir.hpp"
#include "fake_robot.hpp"

namespace evite::example {

/// The firmware's controller: up to 12 sensor and 8 action clusters, lambda 100, mu 20.
using FirmwareController = evite::ctl::Controller<12, 8, 100, 20>;
/// Room for its largest table file.
inline constexpr std::size_t kTableCapacity =
    evite::ctl::table::layout(12, 8, 8, 2, 100, 20).file_bytes;

inline constexpr int kArchiveSteps = 6000;
inline constexpr float kSensorEpsilon = 1500.0f;  ///< raw IR units
inline constexpr int kActionClusters = 6;

/// Text sink: put(const char*) writes a NUL-terminated string.
template <class Out>
class Printer {
 public:
  explicit Printer(Out& out) : out_(out) {}
  Printer& str(const char* s) {
    for (; *s; ++s) push(*s);
    return *this;
  }
  Printer& dec(std::uint32_t v) {
    char tmp[11];
    int n = 0;
    do {
      tmp[n++] = static_cast<char>('0' + v % 10u);
      v /= 10u;
    } while (v);
    while (n) push(tmp[--n]);
    return *this;
  }
  Printer& hex(std::uint32_t v) {
    for (int k = 7; k >= 0; --k) push("0123456789abcdef"[(v >> (4 * k)) & 0xFu]);
    return *this;
  }
  Printer& bits(float f) {
    std::uint32_t b;
    __builtin_memcpy(&b, &f, sizeof b);
    return hex(b);
  }
  /// End the line; returns the running CRC-32 of everything printed.
  std::uint32_t endl() {
    push('\n');
    line_[len_] = '\0';
    out_.put(line_);
    crc_ = update_crc(crc_, line_, len_);
    len_ = 0;
    return crc_;
  }
  std::uint32_t crc() const { return crc_; }

 private:
  void push(char c) {
    if (len_ < sizeof line_ - 2) line_[len_++] = c;
  }
  static std::uint32_t update_crc(std::uint32_t crc, const char* s, std::size_t n) {
    crc = ~crc;
    for (std::size_t k = 0; k < n; ++k) {
      crc ^= static_cast<std::uint8_t>(s[k]);
      for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
  }
  Out& out_;
  char line_[128];
  std::size_t len_ = 0;
  std::uint32_t crc_ = 0;
};

/// The whole program; returns 0 on success, the failing status otherwise.
/// learner and runner are two controllers (static storage in the caller),
/// table a buffer of kTableCapacity bytes; *checksum receives the CRC-32
/// of the table line and the step lines.
template <class Out>
int run_firmware(Out& out, FirmwareController& learner, FirmwareController& runner, std::uint8_t* table,
                 std::uint64_t seed, int steps, std::uint32_t* checksum = nullptr) {
  using namespace evite::ctl;
  Printer<Out> p(out);

  // motor clusters: a 3 x 2 grid of wheel-speed pairs with +-150 steps/s boxes
  float motor_centres[kActionClusters * 2], lo[kActionClusters * 2], hi[kActionClusters * 2];
  for (int j = 0; j < kActionClusters; ++j) {
    motor_centres[2 * j] = -600.0f + 600.0f * static_cast<float>(j % 3);
    motor_centres[2 * j + 1] = j < 3 ? 700.0f : -300.0f;
    for (int d = 0; d < 2; ++d) {
      lo[2 * j + d] = motor_centres[2 * j + d] - 150.0f;
      hi[2 * j + d] = motor_centres[2 * j + d] + 150.0f;
    }
  }
  // the archive: the fake robot under cyclic commands, recorded twice
  // (epsilon-clustering first, then learning), as phase 1 would record K
  auto archive_motor = [&](int t, float m[2]) {
    const int j = (t / 7 + (t / 53) * 3) % kActionClusters;
    m[0] = motor_centres[2 * j] + static_cast<float>((t * 37) % 200 - 100);
    m[1] = motor_centres[2 * j + 1] + static_cast<float>((t * 53) % 200 - 100);
  };
  static FixedEpsilonClusters<FirmwareController::kMaxSensorClusters, 8> clusters;
  clusters.reset(kSensorEpsilon);
  {
    FakeRobot robot(seed);
    float s[8], m[2];
    for (int t = 0; t < kArchiveSteps; ++t) {
      robot.read(s);
      int idx;
      const Status st = clusters.add(s, &idx);
      if (st != Status::Ok && st != Status::CapacityExceeded) return static_cast<int>(st);
      archive_motor(t, m);
      robot.drive(m);
    }
  }
  float sensor_centres[FirmwareController::kMaxSensorClusters * 8];
  for (int i = 0; i < clusters.size(); ++i)
    for (int d = 0; d < 8; ++d) sensor_centres[8 * i + d] = clusters.centre(i)[d];

  ControllerParams params;
  params.lam = 100;
  params.mu = 20;
  params.babble_threshold = 40;
  params.eps_sensor = kSensorEpsilon;
  params.eps_motor = 300.0f;
  Status st = learner.configure(params, clusters.size(), kActionClusters, sensor_centres, motor_centres, lo, hi).status;
  if (st != Status::Ok) return static_cast<int>(st);
  {
    FakeRobot robot(seed);
    float s[8], m[2];
    for (int t = 0; t < kArchiveSteps; ++t) {
      robot.read(s);
      archive_motor(t, m);
      st = learner.observe(s, m);
      if (st != Status::Ok) return static_cast<int>(st);
      robot.drive(m);
    }
    learner.begin_epoch();
  }

  // the table file round trip, as a robot loading its tables at boot
  std::size_t bytes = 0;
  st = save_table(learner, table, kTableCapacity, &bytes);
  if (st != Status::Ok) return static_cast<int>(st);
  st = load_table(&runner, table, bytes).status;
  if (st != Status::Ok) return static_cast<int>(st);
  runner.reseed(seed);
  p.str("table n_s=").dec(static_cast<std::uint32_t>(runner.n_sensor_clusters()))
      .str(" n_a=").dec(static_cast<std::uint32_t>(runner.n_action_clusters()))
      .str(" bytes=").dec(static_cast<std::uint32_t>(bytes))
      .str(" crc=").hex(table::load_u32(table + bytes - 4))
      .endl();

  // the main loop: read sensors, decide, write motors
  FakeRobot robot(seed ^ 0xF00Du);
  float s[8], m[2];
  for (int t = 0; t < steps; ++t) {
    robot.read(s);
    Decision d;
    st = runner.step(s, m, &d);
    if (st != Status::Ok) return static_cast<int>(st);
    robot.drive(m);
    p.dec(static_cast<std::uint32_t>(t)).str(" s=").dec(static_cast<std::uint32_t>(d.state))
        .str(" a=").dec(static_cast<std::uint32_t>(d.action))
        .str(" m=").dec(static_cast<std::uint32_t>(d.mode))
        .str(" L=").bits(m[0]).str(" R=").bits(m[1])
        .endl();
  }
  const std::uint32_t crc = p.crc();
  if (checksum) *checksum = crc;
  // the sensor spaces' transforms of a few readings, bit for bit (not in the checksum)
  {
    FakeRobot probe(seed ^ 0xBEEFu);
    const robot::SensorSpace spaces[] = {robot::SensorSpace::Distance, robot::SensorSpace::Log};
    const robot::IrTable tables[] = {robot::IrTable::Webots2022, robot::IrTable::Webots6};
    for (int t = 0; t < 8; ++t) {
      float raw[8], v[8];
      probe.read(raw);
      raw[t] = 4095.0f * static_cast<float>(t) / 7.0f;  // the whole range, one sensor at a time
      for (robot::SensorSpace space : spaces)
        for (robot::IrTable tab : tables) {
          robot::sensor_transform(space, tab, raw, v, 8);
          p.str("space ").str(robot::option_name(space)).str(" ").str(robot::option_name(tab));
          for (int d = 0; d < 8; ++d) p.str(" ").bits(v[d]);
          p.endl();
        }
    }
  }
  p.str("modes babbling=").dec(runner.mode_count(Mode::Babbling))
      .str(" curious=").dec(runner.mode_count(Mode::Curious))
      .str(" exploratory=").dec(runner.mode_count(Mode::Exploratory))
      .endl();
  p.str("checksum=").hex(crc).endl();
  return 0;
}

}  // namespace evite::example
