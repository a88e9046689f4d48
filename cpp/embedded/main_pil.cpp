// The processor-in-the-loop firmware: the EvITE controller on the
// Cortex-M4, its table read from flash, driven over USART1 by the
// simulator on a host (evite-controller pil). Each line from the host is a
// step (8 raw IR values) or a command; each gets one line back
// (cpp/embedded/wire.hpp, docs/controller.md "Processor in the loop").
//
// Capacities are fixed at build time (EVITE_PIL_MAX_S, _MAX_A, _LAMBDA,
// _MU; the e-puck2's, evite/controller/epuck2_capacities.hpp, when not
// given); the S(i, j) windows fill the CCM first and continue in SRAM, the
// rest of the controller is in SRAM.
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "evite/controller.hpp"
#include "evite/controller/epuck2_capacities.hpp"
#include "evite/controller/host.hpp"
#include "evite/controller/table_fit.hpp"
#include "firmware.hpp"
#include "flash_slots.hpp"
#include "semihosting.hpp"
#include "stm32f4_hal.hpp"
#include "wire.hpp"

#ifndef EVITE_PIL_MAX_S
#define EVITE_PIL_MAX_S EVITE_EPUCK2_MAX_S
#endif
#ifndef EVITE_PIL_MAX_A
#define EVITE_PIL_MAX_A EVITE_EPUCK2_MAX_A
#endif
#ifndef EVITE_PIL_LAMBDA
#define EVITE_PIL_LAMBDA EVITE_EPUCK2_LAMBDA
#endif
#ifndef EVITE_PIL_MU
#define EVITE_PIL_MU EVITE_EPUCK2_MU
#endif
// bytes of the CCM given to windows (the linker fails if they do not fit)
#ifndef EVITE_PIL_CCM_WINDOW_BYTES
#define EVITE_PIL_CCM_WINDOW_BYTES 65536
#endif

extern "C" {
extern const std::uint8_t _table_a_start[], _table_a_end[], _table_b_start[], _table_b_end[];
}

namespace {

using namespace evite;
using ctl::Status;

constexpr int kMaxS = EVITE_PIL_MAX_S, kMaxA = EVITE_PIL_MAX_A, kLambda = EVITE_PIL_LAMBDA, kMu = EVITE_PIL_MU;
constexpr int kPairs = kMaxS * kMaxA;
// a window slot is one state index: 8 bits while n_s <= 256, as the controller stores it
using Slot = std::conditional_t<(kMaxS <= 256), std::uint8_t, std::uint16_t>;
constexpr int kCcmRowsFit = static_cast<int>(EVITE_PIL_CCM_WINDOW_BYTES / (sizeof(Slot) * kLambda));
constexpr int kCcmRows = kCcmRowsFit < kPairs ? kCcmRowsFit : kPairs;
constexpr int kSramRows = kPairs - kCcmRows;

// the windows' two blocks (at least one row each, so that both arrays exist)
__attribute__((section(".ccm_bss"))) Slot g_windows_ccm[static_cast<std::size_t>(kCcmRows > 0 ? kCcmRows : 1) * kLambda];
Slot g_windows_sram[static_cast<std::size_t>(kSramRows > 0 ? kSramRows : 1) * kLambda];

// the controller's S(i, j) windows: rows [0, kCcmRows) in CCM, the others in SRAM
template <class T, int Pairs, int Lambda>
struct TwoRegionWindows {
  static_assert(std::is_same_v<T, Slot> && Pairs == kPairs && Lambda == kLambda, "built for the firmware's controller");
  static T* at(int p) {
    return p < kCcmRows ? g_windows_ccm + static_cast<std::size_t>(p) * Lambda
                        : g_windows_sram + static_cast<std::size_t>(p - kCcmRows) * Lambda;
  }
  T* row(int p) { return at(p); }
  const T* row(int p) const { return at(p); }
  void clear() {
    for (auto& v : g_windows_ccm) v = 0;
    for (auto& v : g_windows_sram) v = 0;
  }
};

using PilController = ctl::Controller<kMaxS, kMaxA, kLambda, kMu, 8, 2, TwoRegionWindows>;
PilController g_controller(0);

struct LinkSink {
  void put(const char* s) { embedded::link_write(s); }
};
LinkSink g_sink;
using Printer = example::Printer<LinkSink>;

[[noreturn]] void on_assert(const char* expr, const char*, int) {
  embedded::link_write("error assert failed: ");
  embedded::link_write(expr);
  embedded::link_write("\n");
  embedded::semihost_exit(4);
}

// time spent in step(), per mode: steps and counter ticks; and the longest step
struct StepClock {
  std::uint32_t steps[ctl::kModeCount] = {0, 0, 0};
  std::uint64_t ticks[ctl::kModeCount] = {0, 0, 0};
  std::uint32_t max_ticks = 0;
};
StepClock g_clock;

// a loop of exactly 2 instructions per turn (subs, bne), to relate ticks to instructions
__attribute__((noinline, naked)) void spin(std::uint32_t) {
  __asm__ volatile(
      "1: subs r0, r0, #1\n"
      "bne 1b\n"
      "bx lr\n");
}

std::uint32_t ticks_of_spin(std::uint32_t turns) {
  const std::uint32_t t0 = embedded::ticks();
  spin(turns);
  return embedded::ticks() - t0;
}

// one table slot into the controller; a refused table leaves it as it was.
// Prints "ready ..." / "ok table ..." or "refused <status>: <reason>".
Status load_slot(const char* slot_name, const std::uint8_t* slot, std::size_t slot_bytes, const char* ok_word) {
  Printer p(g_sink);
  ctl::TableSizes needs;
  if (!ctl::table_sizes(slot, slot_bytes, &needs)) {
    p.str(wire::kRefused).str(" table_truncated: slot ").str(slot_name).str(" is smaller than a header").endl();
    return Status::TableTruncated;
  }
  std::size_t n = ctl::table::load_u32(slot + ctl::table::kOffFileBytes);
  if (n > slot_bytes) n = slot_bytes;
  const Status s = ctl::load_table(&g_controller, slot, n).status;
  if (s == Status::Ok) {
    p.str(ok_word).str(" slot=").str(slot_name)
        .str(" n_s=").dec(static_cast<std::uint32_t>(g_controller.n_sensor_clusters()))
        .str(" n_a=").dec(static_cast<std::uint32_t>(g_controller.n_action_clusters()))
        .str(" lam=").dec(g_controller.params().lam).str(" mu=").dec(g_controller.params().mu)
        .str(" bytes=").dec(static_cast<std::uint32_t>(n)).str(" crc=").hex(ctl::table::load_u32(slot + n - 4))
        .endl();
    return s;
  }
  p.str(wire::kRefused).str(" ").str(ctl::status_name(s)).str(": slot ").str(slot_name);
  const ctl::TableExcess x = ctl::first_excess(needs, ctl::compiled_sizes<PilController>());
  if (s == Status::TableTooLarge && x.name) {
    p.str(": table needs ").str(x.name).str(" = ").dec(x.needed).str(" > ").dec(x.compiled).str(" compiled");
  } else if (s == Status::TableBadMagic) {
    p.str(" holds no table");
  } else if (s == Status::TableTruncated && ctl::table::load_u32(slot + ctl::table::kOffFileBytes) > slot_bytes) {
    p.str(": table of ").dec(ctl::table::load_u32(slot + ctl::table::kOffFileBytes)).str(" bytes > slot of ")
        .dec(static_cast<std::uint32_t>(slot_bytes));
  }
  p.endl();
  return s;
}

// reads one line (without its newline) into buf; false when it is too long
// or bytes of it were lost (the rest of it is read and dropped)
bool read_line(char* buf, std::size_t* len) {
  std::size_t n = 0;
  bool fits = true;
  for (;;) {
    char c;
    fits = embedded::link_read(&c) && fits;
    if (c == '\n') break;
    if (n < wire::kMaxLine) buf[n++] = c;
    else fits = false;
  }
  *len = n;
  return fits;
}

void error(const char* what, const char* detail = nullptr) {
  Printer p(g_sink);
  p.str(wire::kError).str(" ").str(what);
  if (detail) p.str(detail);
  p.endl();
}

void do_step(const char* const* word, const std::size_t* word_len) {
  float ir[8], m[2];
  for (int k = 0; k < 8; ++k)
    if (!wire::parse_float(word[k], word_len[k], &ir[k])) return error("bad_number: not an exact float in step line");
  ctl::Decision d;
  const std::uint32_t t0 = embedded::ticks();
  const Status s = g_controller.step(ir, m, &d);
  const std::uint32_t t1 = embedded::ticks();
  if (s != Status::Ok) return error(ctl::status_name(s));
  const int mode = static_cast<int>(d.mode);
  ++g_clock.steps[mode];
  g_clock.ticks[mode] += t1 - t0;
  if (t1 - t0 > g_clock.max_ticks) g_clock.max_ticks = t1 - t0;
  char a[wire::kMaxFloatChars], b[wire::kMaxFloatChars];
  wire::format_float(m[0], a);
  wire::format_float(m[1], b);
  Printer(g_sink).str(a).str(" ").str(b).endl();
}

void do_seed(const char* w, std::size_t n) {
  std::uint64_t v = 0;
  bool ok = n > 0 && n <= 20;
  for (std::size_t k = 0; ok && k < n; ++k) {
    ok = w[k] >= '0' && w[k] <= '9';
    const std::uint64_t next = v * 10u + static_cast<std::uint64_t>(w[k] - '0');
    ok = ok && next / 10u == v;
    v = next;
  }
  if (!ok) return error("bad_seed: seed needs an integer in [0, 2^64)");
  g_controller.reseed(ctl::controller_seed(v));
  Printer(g_sink).str(wire::kOk).str(" seed").endl();
}

void do_stats() {
  // the counter's cost: two reads back to back; and ticks for 2,000 instructions
  const std::uint32_t t0 = embedded::ticks();
  const std::uint32_t read_ticks = embedded::ticks() - t0;
  const std::uint32_t per_2000 = ticks_of_spin(2000) - ticks_of_spin(1000);
  // per mode (b babbling, c curious, e exploratory): steps, then ticks as two 32-bit halves
  Printer p(g_sink);
  p.str(wire::kOk).str(" stats");
  const char* name[ctl::kModeCount] = {"b", "c", "e"};
  for (int m = 0; m < ctl::kModeCount; ++m)
    p.str(" ").str(name[m]).str("=").dec(g_clock.steps[m])
        .str(",").dec(static_cast<std::uint32_t>(g_clock.ticks[m] >> 32))
        .str(",").dec(static_cast<std::uint32_t>(g_clock.ticks[m]));
  p.str(" max=").dec(g_clock.max_ticks).str(" read=").dec(read_ticks).str(" per2000=").dec(per_2000).endl();
}

}  // namespace

int main() {
  ctl::set_assert_handler(&on_assert);
  embedded::link_init();
  embedded::ticks_init();
  if (reinterpret_cast<std::uintptr_t>(_table_a_start) != embedded::kTableSlotA ||
      reinterpret_cast<std::uintptr_t>(_table_b_start) != embedded::kTableSlotB ||
      static_cast<std::uint32_t>(_table_a_end - _table_a_start) != embedded::kTableSlotBytes) {
    error("bad_link: the table slots differ from flash_slots.hpp");
    return 5;
  }
  const std::size_t slot_bytes = embedded::kTableSlotBytes;
  load_slot("A", _table_a_start, slot_bytes, wire::kReady);  // refused: only load, stats and quit work

  char line[wire::kMaxLine];
  const char* word[9];
  std::size_t word_len[9];
  for (;;) {
    std::size_t len = 0;
    if (!read_line(line, &len)) {
      error("bad_line: longer than the protocol allows, or bytes lost");
      continue;
    }
    const int n = wire::split_words(line, len, word, word_len, 8);
    if (n == 0) {
      error("empty_line");
    } else if (wire::word_is(word[0], word_len[0], wire::kCmdQuit)) {
      Printer(g_sink).str(wire::kOk).str(" quit").endl();
      return 0;
    } else if (wire::word_is(word[0], word_len[0], wire::kCmdStats)) {
      do_stats();
    } else if (wire::word_is(word[0], word_len[0], wire::kCmdLoad)) {
      load_slot("B", _table_b_start, slot_bytes, wire::kOk);
    } else if (g_controller.n_sensor_clusters() == 0) {
      error("not_configured: no table loaded");
    } else if (wire::word_is(word[0], word_len[0], wire::kCmdEpoch)) {
      g_controller.begin_epoch();
      Printer(g_sink).str(wire::kOk).str(" epoch").endl();
    } else if (wire::word_is(word[0], word_len[0], wire::kCmdSeed) && n == 2) {
      do_seed(word[1], word_len[1]);
    } else if (n == 8) {
      do_step(word, word_len);
    } else {
      error("bad_line: expected 8 numbers or a command (epoch, seed N, load, stats, quit)");
    }
  }
}
