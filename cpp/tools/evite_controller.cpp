// evite-controller: runs a learned EvITE table file without Python.
//
//   evite-controller sim  --table FILE --arena ARENA --epochs E --steps T --seed S [--save-table OUT] [WORLD]
//   evite-controller loop --table FILE --seed S
//   evite-controller pil  --table FILE --arena ARENA_FILE --epochs E --seed S ... (pil.cpp)
//   evite-controller defaults
//
// ARENA is an .arena file or the name of one, looked up in $EVITE_ARENAS, then
// beside the install (share/evite/arenas), then in the source tree's arenas/.
//
// `sim` runs the controller in the simulator (tables keep learning across
// epochs) and prints `epoch,p1,p2,collisions` per epoch: for the same table,
// arena, seed and world options, the numbers of evite's Python API. WORLD is
// any of the world's options (sim/world.hpp, EVITE_WORLD_OPTIONS) as flags:
// --time-step S, --motor-noise F, --ir-noise-scale F, --ir-table NAME,
// --contact NAME, --wall-friction F; one not given is the world's default. `loop` is a firmware-like
// loop: each stdin line holds 8 raw IR values in [0, 4095], each stdout line the
// two wheel speeds (steps/s) the controller chose; blank lines are skipped.
// `defaults` prints the value `sim` gives each world option it is not given,
// one `name = value` line each (an option's name quoted): the field table's
// defaults, which are the Python tree's sim.* defaults too.
// A user error prints one line and exits 2; a controller failure exits 1.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "evite/controller/host.hpp"
#include "evite/controller/table_file.hpp"
#include "evite/controller/table_fit.hpp"
#include "evite/fields/text.hpp"
#include "pil.hpp"
#include "sim/arena.hpp"
#include "sim/coverage.hpp"
#include "driver/evite_driver.hpp"
#include "sim/runner.hpp"
#include "sim/world.hpp"

namespace {

using evite::ctl::HostController;
using evite::ctl::Status;

// the flag of a world option: --time-step for time_step
std::string flag_of(const evite::fields::Field& f) {
  std::string flag = std::string("--") + f.name;
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

// the usage, its WORLD flags from the world's field table
std::string usage() {
  std::string world;
  for (const evite::fields::Field& f : evite::fields::table_of<evite::sim::WorldOptions>())
    world += " " + flag_of(f) + (f.kind == evite::fields::Kind::Option ? " NAME" : " X");
  return std::string(
             "usage: evite-controller sim  --table FILE --arena ARENA --epochs E --steps T --seed S [--save-table OUT] "
             "[WORLD]\n"
             "       evite-controller loop --table FILE --seed S\n"
             "       evite-controller pil  --table FILE --arena ARENA --epochs E --seed S [--steps T] [--firmware ELF] ...\n"
             "       evite-controller defaults\n"
             "ARENA: an .arena file, or a name looked up in $EVITE_ARENAS, then the shipped arenas\n"
             "WORLD: any of") +
         world +
         "\n       the run's world options (its sim.* fields); one not given is the world's default\n"
         "loop: each stdin line holds 8 raw IR values in [0, 4095]; each output line the two wheel speeds (steps/s)\n";
}

// at most this many characters of bad input are quoted in a message
constexpr size_t kQuoteChars = 40;
// the IR sensors' raw range (Webots E-puckDistanceSensor.proto: 0 to 4095)
constexpr float kIrMin = 0.0f, kIrMax = 4095.0f;

[[noreturn]] void die(const std::string& msg, int code = 2) {
  std::fprintf(stderr, "evite-controller: %s\n", msg.c_str());
  std::exit(code);
}

std::string quoted(const std::string& s) { return "'" + evite::sim::printable(s, kQuoteChars) + "'"; }

std::map<std::string, std::string> parse_flags(int argc, char** argv, int first, const std::vector<std::string>& allowed) {
  std::map<std::string, std::string> out;
  for (int k = first; k < argc; ++k)
    if (std::strcmp(argv[k], "--help") == 0 || std::strcmp(argv[k], "-h") == 0) {
      std::fputs(usage().c_str(), stdout);
      std::exit(0);
    }
  for (int k = first; k < argc; ++k) {
    const std::string key = argv[k];
    bool ok = false;
    for (const auto& a : allowed) ok = ok || key == a;
    if (!ok) die("unknown argument " + quoted(key) + "\n" + usage());
    if (k + 1 >= argc) die("argument " + key + " needs a value");
    out[key] = argv[++k];
  }
  return out;
}

const std::string& need(const std::map<std::string, std::string>& f, const std::string& key) {
  auto it = f.find(key);
  if (it == f.end()) die("missing argument " + key + "\n" + usage());
  return it->second;
}

int integer(const std::string& key, const std::string& v, long long lo) {
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE || x < lo || x > INT_MAX)
    die("argument " + key + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(INT_MAX) + "], got " +
        quoted(v));
  return int(x);
}

uint64_t seed_of(const std::string& v) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || v[0] == '-' || *end != '\0' || errno == ERANGE)
    die("argument --seed must be an integer in [0, 2^64), got " + quoted(v));
  return x;
}

// a file's bytes; a directory or a read error is a user error naming the file
std::vector<char> read_file(const std::string& path, const char* what) {
  const std::string name = evite::sim::printable(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) die(name + ": cannot read the " + what + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) die(name + ": is a directory, not a " + what);
  std::ifstream f(path, std::ios::binary);
  if (!f) die(name + ": cannot read the " + what);
  try {
    return std::vector<char>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  } catch (const std::exception& e) {
    die(name + ": cannot read the " + what + ": " + e.what());
  }
}

// the table file, checked by the library's reader (it never trusts the bytes)
std::unique_ptr<HostController> load(const std::string& path, uint64_t seed) {
  const std::vector<char> bytes = read_file(path, "table file");
  auto c = std::make_unique<HostController>(evite::ctl::controller_seed(seed));
  const uint8_t* data = reinterpret_cast<const uint8_t*>(bytes.data());
  const evite::ctl::Outcome s = evite::ctl::load_table(c.get(), data, bytes.size());
  if (s.ok()) return c;
  std::string why = evite::ctl::status_name(s.status);
  evite::ctl::TableSizes needs;
  if (s == Status::TableTooLarge && evite::ctl::table_sizes(data, bytes.size(), &needs)) {
    const evite::ctl::TableExcess x = evite::ctl::first_excess(needs, evite::ctl::compiled_sizes<HostController>());
    why += std::string(": the table needs ") + x.name + " = " + std::to_string(x.needed) + " > " +
           std::to_string(x.compiled) + ", this build's capacity";
  } else if (s == Status::TableBadVersion) {
    const uint32_t v = evite::ctl::table::file_version(data, bytes.size());
    why += ": the file is format version " + std::to_string(v) + (v > evite::ctl::table::kVersion ? ", newer than" : ", not one") +
           " this build reads (versions " + std::to_string(evite::ctl::table::kVersion1) + " to " +
           std::to_string(evite::ctl::table::kVersion) + ")";
  } else if (s.field) {
    why += std::string(": ") + s.field;
  }
  die(evite::sim::printable(path) + ": table refused: " + why);
}

// every world option's flag
std::vector<std::string> world_flags() {
  std::vector<std::string> out;
  for (const evite::fields::Field& f : evite::fields::table_of<evite::sim::WorldOptions>()) out.push_back(flag_of(f));
  return out;
}

// the world options the flags give, each one not given at its default; a bad value names its flag
evite::sim::WorldOptions world_options(const std::map<std::string, std::string>& flags) {
  namespace fields = evite::fields;
  evite::sim::WorldOptions w;
  for (const fields::Field& f : fields::table_of<evite::sim::WorldOptions>()) {
    const std::string flag = flag_of(f);
    auto it = flags.find(flag);
    if (it == flags.end()) continue;
    const std::string& v = it->second;
    double x = 0;
    if (f.kind == fields::Kind::Option) {
      x = fields::option_code(f, v.c_str());
      if (x < 0) die("argument " + flag + " must be " + fields::range_text(f) + ", got " + quoted(v));
    } else {
      errno = 0;
      char* end = nullptr;
      x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
        die("argument " + flag + " must be a number " + fields::range_text(f) + ", got " + quoted(v));
    }
    fields::set(&w, f, x);
    if (fields::first_out_of_range(w)) die("argument " + flag + " must be " + fields::range_text(f) + ", got " + quoted(v));
  }
  return w;
}

bool is_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

// an .arena path, or a name looked up as the Python package does ($EVITE_ARENAS, then the shipped arenas)
std::string arena_path(const std::string& arg) {
  if (arg.find('/') != std::string::npos || (arg.size() > 6 && arg.compare(arg.size() - 6, 6, ".arena") == 0) || is_file(arg))
    return arg;
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("EVITE_ARENAS"); env && *env) dirs.push_back(env);
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    std::string dir(exe, size_t(n));
    dir = dir.substr(0, dir.rfind('/'));
    dirs.push_back(dir + "/../share/evite/arenas");
  }
  dirs.push_back(EVITE_SOURCE_ARENAS);
  std::string searched;
  for (const std::string& d : dirs) {
    const std::string f = d + "/" + arg + ".arena";
    if (is_file(f)) return f;
    searched += (searched.empty() ? "" : ", ") + d;
  }
  die("unknown arena " + quoted(arg) + ": not a file, and no " + evite::sim::printable(arg, kQuoteChars) + ".arena in " + searched);
}

int run_sim(int argc, char** argv) {
  std::vector<std::string> allowed = {"--table", "--arena", "--epochs", "--steps", "--seed", "--save-table"};
  for (const std::string& flag : world_flags()) allowed.push_back(flag);
  const auto f = parse_flags(argc, argv, 2, allowed);
  const uint64_t seed = seed_of(need(f, "--seed"));
  const evite::sim::WorldOptions options = world_options(f);
  const int epochs = integer("--epochs", need(f, "--epochs"), 1);
  const int steps = integer("--steps", need(f, "--steps"), 1);
  auto controller = load(need(f, "--table"), seed);
  evite::sim::Arena arena;
  try {
    arena = evite::sim::load_arena(arena_path(need(f, "--arena")));
  } catch (const evite::sim::ArenaError& e) {
    die(e.what());
  }
  evite::sim::WorldDef def;
  def.seed = seed;
  def.world = options;
  evite::sim::World world(arena, def);
  const int robot = world.add_robot();
  evite::sim::Coverage coverage(arena);
  evite::driver::EviteDriver<HostController> driver(*controller);
  std::printf("epoch,p1,p2,collisions\n");
  for (int e = 0; e < epochs; ++e) {
    const evite::sim::EpochStats s = evite::sim::run_epoch(world, robot, driver, steps, &coverage);
    if (driver.status() != Status::Ok) die(std::string("the controller failed: ") + evite::ctl::status_name(driver.status()), 1);
    std::printf("%d,%d,%d,%lld\n", e, s.p1, s.p2, static_cast<long long>(s.collisions));
  }
  auto out = f.find("--save-table");
  if (out != f.end()) {
    std::vector<uint8_t> buf(evite::ctl::table_bytes(*controller));
    size_t n = 0;
    const Status s = evite::ctl::save_table(*controller, buf.data(), buf.size(), &n);
    if (s != Status::Ok) die(std::string("cannot write the table: ") + evite::ctl::status_name(s), 1);
    const std::string tmp = out->second + ".tmp";
    std::ofstream o(tmp, std::ios::binary);
    o.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(n));
    o.close();
    if (!o || std::rename(tmp.c_str(), out->second.c_str()) != 0) die(out->second + ": cannot write the table file", 1);
  }
  return 0;
}

int run_loop(int argc, char** argv) {
  const auto f = parse_flags(argc, argv, 2, {"--table", "--seed"});
  auto controller = load(need(f, "--table"), seed_of(need(f, "--seed")));
  std::string line;
  long long number = 0;
  while (std::getline(std::cin, line)) {
    ++number;
    const std::string where = "stdin line " + std::to_string(number) + ": ";
    std::istringstream in(line);
    float ir[8];
    std::string tok;
    int k = 0;
    while (in >> tok) {
      if (k == 8) die(where + "more than 8 values (expected 8 raw IR values in [0, 4095])");
      errno = 0;
      char* end = nullptr;
      const float v = std::strtof(tok.c_str(), &end);
      if (tok.empty() || end != tok.c_str() + tok.size() || errno == ERANGE || !std::isfinite(v))
        die(where + quoted(tok) + " is not a finite number (expected a raw IR value in [0, 4095])");
      if (v < kIrMin || v > kIrMax) die(where + quoted(tok) + " is outside [0, 4095], the raw IR range");
      ir[k++] = v;
    }
    if (k == 0) continue;  // a blank line
    if (k != 8) die(where + "expected 8 IR values, got " + std::to_string(k) + " (raw values in [0, 4095])");
    float motor[2];
    const Status s = controller->step(ir, motor);
    if (s != Status::Ok) die("stdin line " + std::to_string(number) + ": " + evite::ctl::status_name(s));
    std::printf("%.9g %.9g\n", motor[0], motor[1]);
    std::fflush(stdout);
  }
  return 0;
}

// every world option's default, as `sim` runs it when its flag is not given
int run_defaults(int argc, char** argv) {
  parse_flags(argc, argv, 2, {});
  for (const evite::fields::Field& f : evite::fields::table_of<evite::sim::WorldOptions>())
    std::printf("%s = %s\n", f.name, evite::fields::value_text(f, f.def).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) die("missing command\n" + usage());
  const std::string cmd = argv[1];
  if (cmd == "sim") return run_sim(argc, argv);
  if (cmd == "loop") return run_loop(argc, argv);
  if (cmd == "pil") return evite::tools::run_pil(argc, argv);
  if (cmd == "defaults") return run_defaults(argc, argv);
  if (cmd == "--help" || cmd == "-h") {
    std::fputs(usage().c_str(), stdout);
    return 0;
  }
  die("unknown command " + quoted(cmd) + "\n" + usage());
}
