// evite-controller pil --table FILE --arena ARENA_FILE --epochs E --seed S
//     [--steps T] [--firmware ELF] [--qemu BIN] [--update FILE --update-epoch K] [--icount] [--timeout SEC]
//
// The table goes into the firmware's boot slot in flash (and --update into
// its update slot), QEMU runs the firmware with USART1 on a pipe, and the
// simulator here drives one robot with what the firmware answers: each
// control step sends the 8 IR readings and reads back the two wheel speeds
// (cpp/embedded/wire.hpp). The output is `evite-controller sim`'s,
// `epoch,p1,p2,collisions` per epoch; what the firmware reports goes to stderr.
#include "pil.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "evite/controller/epuck2_capacities.hpp"
#include "flash_slots.hpp"
#include "sim/arena.hpp"
#include "sim/coverage.hpp"
#include "sim/robot_controller.hpp"
#include "sim/runner.hpp"
#include "sim/world.hpp"
#include "wire.hpp"

namespace evite::tools {

namespace {

#define EVITE_PIL_TEXT(x) #x
#define EVITE_PIL_NUMBER(x) EVITE_PIL_TEXT(x)
// what `make embedded` builds for QEMU, from the repository's root: the firmware of the e-puck2's capacities
#define EVITE_PIL_DEFAULT_FIRMWARE                                                                   \
  "build/embedded/pil-qemu-" EVITE_PIL_NUMBER(EVITE_EPUCK2_MAX_S) "x" EVITE_PIL_NUMBER(EVITE_EPUCK2_MAX_A) "x" \
      EVITE_PIL_NUMBER(EVITE_EPUCK2_LAMBDA) "x" EVITE_PIL_NUMBER(EVITE_EPUCK2_MU) ".elf"

constexpr const char* kPilUsage =
    "usage: evite-controller pil --table FILE --arena ARENA_FILE --epochs E --seed S [--steps T (2000)]\n"
    "         [--firmware ELF ($EVITE_PIL_FIRMWARE, else " EVITE_PIL_DEFAULT_FIRMWARE ")]\n"
    "         [--qemu BIN (qemu-system-arm)] [--update FILE --update-epoch K]\n"
    "         [--icount] [--timeout SECONDS (60)]\n";

constexpr const char* kDefaultFirmware = EVITE_PIL_DEFAULT_FIRMWARE;

[[noreturn]] void fail(const std::string& msg, int code = 2) {
  std::fprintf(stderr, "evite-controller pil: %s\n", msg.c_str());
  std::exit(code);
}

struct Options {
  std::string table, arena, firmware, qemu = "qemu-system-arm", update;
  long long epochs = -1, steps = 2000, update_epoch = -1, timeout = 60;
  unsigned long long seed = 0;
  bool has_seed = false, icount = false;
};

long long to_integer(const std::string& key, const char* v, long long lo) {
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(v, &end, 10);
  if (!*v || *end || errno == ERANGE || x < lo)
    fail("argument " + key + " must be an integer >= " + std::to_string(lo) + ", got '" + v + "'");
  return x;
}

Options parse(int argc, char** argv) {
  Options o;
  const char* env = std::getenv("EVITE_PIL_FIRMWARE");
  o.firmware = env && *env ? env : kDefaultFirmware;
  for (int k = 2; k < argc; ++k) {
    const std::string key = argv[k];
    if (key == "--icount") {
      o.icount = true;
      continue;
    }
    if (k + 1 >= argc) fail("argument " + key + " needs a value\n" + kPilUsage);
    const char* v = argv[++k];
    if (key == "--table") o.table = v;
    else if (key == "--arena") o.arena = v;
    else if (key == "--firmware") o.firmware = v;
    else if (key == "--qemu") o.qemu = v;
    else if (key == "--update") o.update = v;
    else if (key == "--epochs") o.epochs = to_integer(key, v, 0);
    else if (key == "--steps") o.steps = to_integer(key, v, 0);
    else if (key == "--update-epoch") o.update_epoch = to_integer(key, v, 0);
    else if (key == "--timeout") o.timeout = to_integer(key, v, 1);
    else if (key == "--seed") {
      errno = 0;
      char* end = nullptr;
      o.seed = std::strtoull(v, &end, 10);
      if (!*v || *v == '-' || *end || errno == ERANGE) fail(std::string("argument --seed must be an integer >= 0, got '") + v + "'");
      o.has_seed = true;
    } else {
      fail("unknown argument '" + key + "'\n" + kPilUsage);
    }
  }
  if (o.table.empty()) fail(std::string("missing argument --table\n") + kPilUsage);
  if (o.arena.empty()) fail(std::string("missing argument --arena\n") + kPilUsage);
  if (o.epochs < 0) fail(std::string("missing argument --epochs\n") + kPilUsage);
  if (!o.has_seed) fail(std::string("missing argument --seed\n") + kPilUsage);
  if (o.update.empty() != (o.update_epoch < 0)) fail("--update and --update-epoch go together");
  return o;
}

// a file that must exist and fit a flash slot
void check_slot_file(const std::string& path, const char* what) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) fail(path + ": cannot read the " + what);
  if (static_cast<unsigned long long>(st.st_size) > embedded::kTableSlotBytes)
    fail(path + ": " + std::to_string(st.st_size) + " bytes do not fit the firmware's table slot of " +
         std::to_string(embedded::kTableSlotBytes));
}

// a path inside a QEMU option value, where a comma is written twice
std::string option_value(const std::string& path) {
  std::string out;
  for (char c : path) {
    out += c;
    if (c == ',') out += ',';
  }
  return out;
}

std::string hex_address(std::uint32_t a) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", a);
  return buf;
}

// QEMU's process while it runs: every way out of this program (fail() calls
// std::exit, which skips destructors) stops it first
pid_t g_qemu = -1;
void stop_qemu() {
  if (g_qemu > 0) {
    ::kill(g_qemu, SIGTERM);
    ::waitpid(g_qemu, nullptr, 0);
    g_qemu = -1;
  }
}

// QEMU running the firmware, its USART1 on two pipes
class Firmware {
 public:
  Firmware(const Options& o) : timeout_ms_(static_cast<int>(o.timeout * 1000)) {
    int to_fw[2], from_fw[2];
    if (::pipe(to_fw) != 0 || ::pipe(from_fw) != 0) fail(std::string("pipe: ") + std::strerror(errno), 1);
    std::vector<std::string> args = {o.qemu, "-machine", "netduinoplus2", "-display", "none", "-monitor", "none",
                                     "-serial", "stdio", "-chardev", "file,id=semihost,path=/dev/stderr",
                                     "-semihosting-config", "enable=on,target=native,chardev=semihost",
                                     "-device", "loader,file=" + option_value(o.table) + ",addr=" + hex_address(embedded::kTableSlotA) + ",force-raw=on"};
    if (!o.update.empty())
      args.insert(args.end(), {"-device", "loader,file=" + option_value(o.update) + ",addr=" + hex_address(embedded::kTableSlotB) + ",force-raw=on"});
    // one instruction is one nanosecond of the emulated clock
    if (o.icount) args.insert(args.end(), {"-icount", "shift=0,sleep=off"});
    args.insert(args.end(), {"-kernel", o.firmware});
    std::atexit(stop_qemu);
    pid_ = ::fork();
    if (pid_ < 0) fail(std::string("fork: ") + std::strerror(errno), 1);
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // and if this program is killed, QEMU goes too
      ::dup2(to_fw[0], 0);
      ::dup2(from_fw[1], 1);
      ::close(to_fw[0]);
      ::close(to_fw[1]);
      ::close(from_fw[0]);
      ::close(from_fw[1]);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execvp(argv[0], argv.data());
      std::fprintf(stderr, "evite-controller pil: cannot run %s: %s\n", argv[0], std::strerror(errno));
      ::_exit(127);
    }
    g_qemu = pid_;
    ::close(to_fw[0]);
    ::close(from_fw[1]);
    out_ = to_fw[1];
    in_ = from_fw[0];
  }

  ~Firmware() { stop_qemu(); }

  void send(const std::string& line) {
    const std::string s = line + "\n";
    for (std::size_t done = 0; done < s.size();) {
      const ssize_t n = ::write(out_, s.data() + done, s.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail("the firmware stopped reading (QEMU exited?)", 1);
      done += static_cast<std::size_t>(n);
    }
  }

  // the next line from the firmware, without its newline
  std::string receive() {
    for (;;) {
      const std::size_t nl = buf_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        return line;
      }
      if (buf_.size() > 4 * wire::kMaxLine) fail("the firmware sent a line longer than the protocol allows", 1);
      pollfd p{in_, POLLIN, 0};
      const int r = ::poll(&p, 1, timeout_ms_);
      if (r < 0 && errno == EINTR) continue;
      if (r == 0) fail("the firmware did not answer within " + std::to_string(timeout_ms_ / 1000) + " s", 1);
      char chunk[512];
      const ssize_t n = ::read(in_, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail("the firmware closed the line (QEMU exited" + exit_note() + ")", 1);
      buf_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  // a command's answer, which must start with "ok"
  std::string command(const std::string& line) {
    send(line);
    const std::string a = receive();
    if (a.rfind(wire::kOk, 0) != 0) fail("the firmware answered '" + line + "' with: " + a, 1);
    return a;
  }

  // waits for QEMU to end after "quit"; its exit status
  int wait() {
    int st = 0;
    ::close(out_);
    if (::waitpid(pid_, &st, 0) < 0) return -1;
    pid_ = g_qemu = -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }

 private:
  std::string exit_note() {
    int st = 0;
    if (pid_ > 0 && ::waitpid(pid_, &st, 0) == pid_) {
      pid_ = g_qemu = -1;
      return WIFEXITED(st) ? ", status " + std::to_string(WEXITSTATUS(st)) : ", signal " + std::to_string(WTERMSIG(st));
    }
    return "";
  }

  int timeout_ms_;
  pid_t pid_ = -1;
  int out_ = -1, in_ = -1;
  std::string buf_;
};

// the robot's controller is the firmware: each act() is one line each way
class FirmwareDriver final : public sim::RobotController {
 public:
  explicit FirmwareDriver(Firmware& fw) : fw_(fw) {}

  void begin_epoch() override { fw_.command(wire::kCmdEpoch); }

  void act(const float* ir, float* wheels) override {
    std::string line;
    char num[wire::kMaxFloatChars];
    for (int k = 0; k < sim::epuck::kNumIR; ++k) {
      wire::format_float(ir[k], num);
      if (k) line += ' ';
      line += num;
    }
    fw_.send(line);
    const std::string a = fw_.receive();
    const char* word[3];
    std::size_t len[3];
    const int n = wire::split_words(a.data(), a.size(), word, len, 2);
    if (n != 2 || !wire::parse_float(word[0], len[0], &wheels[0]) || !wire::parse_float(word[1], len[1], &wheels[1]))
      fail("the firmware answered a step with: " + a, 1);
  }

 private:
  Firmware& fw_;
};

// "key=value" of an answer line, as a number
unsigned long long field(const std::string& line, const std::string& key) {
  const std::size_t at = line.find(" " + key + "=");
  if (at == std::string::npos) fail("the firmware's stats lack " + key + ": " + line, 1);
  return std::strtoull(line.c_str() + at + key.size() + 2, nullptr, 10);
}

}  // namespace

int run_pil(int argc, char** argv) {
  const Options o = parse(argc, argv);
  check_slot_file(o.table, "table file");
  if (!o.update.empty()) check_slot_file(o.update, "update table file");
  struct stat st;
  if (::stat(o.firmware.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    fail(o.firmware + ": no such firmware (make embedded builds it; or give --firmware ELF)");
  sim::Arena arena;
  try {
    arena = sim::load_arena(o.arena);
  } catch (const sim::ArenaError& e) {
    fail(e.what());
  }
  ::signal(SIGPIPE, SIG_IGN);

  Firmware fw(o);
  const std::string hello = fw.receive();
  if (hello.rfind(wire::kReady, 0) != 0) fail(o.table + ": the firmware " + hello, 1);
  std::fprintf(stderr, "firmware: %s\n", hello.c_str());
  fw.command(std::string(wire::kCmdSeed) + " " + std::to_string(o.seed));

  sim::WorldDef def;
  def.seed = o.seed;
  sim::World world(arena, def);
  const int robot = world.add_robot();
  sim::Coverage coverage(arena);
  FirmwareDriver driver(fw);
  std::printf("epoch,p1,p2,collisions\n");
  for (long long e = 0; e < o.epochs; ++e) {
    if (e == o.update_epoch) {
      fw.send(wire::kCmdLoad);
      const std::string a = fw.receive();
      std::fprintf(stderr, "firmware, update before epoch %lld: %s\n", e, a.c_str());
    }
    const sim::EpochStats s = sim::run_epoch(world, robot, driver, static_cast<int>(o.steps), &coverage);
    std::printf("%lld,%d,%d,%lld\n", e, s.p1, s.p2, static_cast<long long>(s.collisions));
    std::fflush(stdout);
  }

  const std::string stats = fw.command(wire::kCmdStats);
  if (o.icount) {
    // ticks per instruction from the firmware's own 2,000-instruction loop; the counter's cost taken off
    const double per = static_cast<double>(field(stats, "per2000")) / 2000.0;
    const double read = static_cast<double>(field(stats, "read"));
    auto instructions = [&](double ticks, double steps) { return (ticks / steps - read) / per; };
    double all_steps = 0, all_ticks = 0;
    std::string modes;
    const char* names[] = {"babbling", "curious", "exploratory"};
    const char* keys[] = {"b", "c", "e"};
    for (int m = 0; m < 3; ++m) {
      // "b=STEPS,TICKS_HI,TICKS_LO"
      const std::size_t at = stats.find(std::string(" ") + keys[m] + "=");
      unsigned long long n = 0, hi = 0, lo = 0;
      if (at == std::string::npos || std::sscanf(stats.c_str() + at + 3, "%llu,%llu,%llu", &n, &hi, &lo) != 3)
        fail("the firmware's stats are malformed: " + stats, 1);
      const double steps = static_cast<double>(n);
      const double ticks = static_cast<double>((hi << 32) + lo);
      all_steps += steps;
      all_ticks += ticks;
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s%s %.0f steps %.1f", m ? ", " : "", names[m], steps,
                    steps > 0 ? instructions(ticks, steps) : 0.0);
      modes += buf;
    }
    if (all_steps > 0 && per > 0)
      std::fprintf(stderr,
                   "firmware: %.0f steps, %.1f instructions per step (%s), longest %.0f "
                   "(QEMU instruction count, not cycles)\n",
                   all_steps, instructions(all_ticks, all_steps), modes.c_str(),
                   instructions(static_cast<double>(field(stats, "max")), 1.0));
  }
  fw.command(wire::kCmdQuit);
  const int status = fw.wait();
  if (status != 0) fail("QEMU exited with status " + std::to_string(status), 1);
  return 0;
}

}  // namespace evite::tools
