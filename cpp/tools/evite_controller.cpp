// evite-controller: runs a learned EvITE table file without Python.
//
//   evite-controller sim  --table FILE --arena ARENA_FILE --epochs E --steps T --seed S [--save-table OUT]
//   evite-controller loop --table FILE --seed S
//   evite-controller pil  --table FILE --arena ARENA_FILE --epochs E --seed S ... (pil.cpp)
//
// `sim` runs the controller in the simulator (tables keep learning across
// epochs) and prints `epoch,p1,p2,collisions` per epoch: for the same table,
// arena and seed, the numbers of evite's Python API. `loop` is a firmware-like
// loop: each stdin line holds 8 raw IR values, each stdout line the two wheel
// speeds (steps/s) the controller chose.
#include <cerrno>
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
#include "pil.hpp"
#include "sim/arena.hpp"
#include "sim/coverage.hpp"
#include "sim/evite_driver.hpp"
#include "sim/runner.hpp"
#include "sim/world.hpp"

namespace {

using evite::ctl::HostController;
using evite::ctl::Status;

constexpr const char* kUsage =
    "usage: evite-controller sim  --table FILE --arena ARENA_FILE --epochs E --steps T --seed S [--save-table OUT]\n"
    "       evite-controller loop --table FILE --seed S\n"
    "       evite-controller pil  --table FILE --arena ARENA_FILE --epochs E --seed S [--steps T] [--firmware ELF] ...\n";

[[noreturn]] void die(const std::string& msg, int code = 2) {
  std::fprintf(stderr, "evite-controller: %s\n", msg.c_str());
  std::exit(code);
}

std::map<std::string, std::string> parse_flags(int argc, char** argv, int first, const std::vector<std::string>& allowed) {
  std::map<std::string, std::string> out;
  for (int k = first; k < argc; ++k) {
    const std::string key = argv[k];
    bool ok = false;
    for (const auto& a : allowed) ok = ok || key == a;
    if (!ok) die("unknown argument '" + key + "'\n" + kUsage);
    if (k + 1 >= argc) die("argument " + key + " needs a value");
    out[key] = argv[++k];
  }
  return out;
}

const std::string& need(const std::map<std::string, std::string>& f, const std::string& key) {
  auto it = f.find(key);
  if (it == f.end()) die("missing argument " + key + "\n" + kUsage);
  return it->second;
}

long long integer(const std::string& key, const std::string& v, long long lo) {
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE || x < lo)
    die("argument " + key + " must be an integer >= " + std::to_string(lo) + ", got '" + v + "'");
  return x;
}

uint64_t seed_of(const std::string& v) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || v[0] == '-' || *end != '\0' || errno == ERANGE) die("argument --seed must be an integer >= 0, got '" + v + "'");
  return x;
}

// the table file, checked by the library's reader (it never trusts the bytes)
std::unique_ptr<HostController> load(const std::string& path, uint64_t seed) {
  std::ifstream f(path, std::ios::binary);
  if (!f) die(path + ": cannot read the table file");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto c = std::make_unique<HostController>(evite::ctl::controller_seed(seed));
  const Status s = c->load_table(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  if (s != Status::Ok) die(path + ": table refused: " + evite::ctl::status_name(s));
  return c;
}

int run_sim(int argc, char** argv) {
  const auto f = parse_flags(argc, argv, 2, {"--table", "--arena", "--epochs", "--steps", "--seed", "--save-table"});
  const uint64_t seed = seed_of(need(f, "--seed"));
  const int epochs = int(integer("--epochs", need(f, "--epochs"), 0));
  const int steps = int(integer("--steps", need(f, "--steps"), 0));
  auto controller = load(need(f, "--table"), seed);
  evite::sim::Arena arena;
  try {
    arena = evite::sim::load_arena(need(f, "--arena"));
  } catch (const evite::sim::ArenaError& e) {
    die(e.what());
  }
  evite::sim::WorldDef def;
  def.seed = seed;
  evite::sim::World world(arena, def);
  const int robot = world.add_robot();
  evite::sim::Coverage coverage(arena);
  evite::sim::EviteDriver<HostController> driver(*controller);
  std::printf("epoch,p1,p2,collisions\n");
  for (int e = 0; e < epochs; ++e) {
    const evite::sim::EpochStats s = evite::sim::run_epoch(world, robot, driver, steps, &coverage);
    if (driver.status() != Status::Ok) die(std::string("the controller failed: ") + evite::ctl::status_name(driver.status()), 1);
    std::printf("%d,%d,%d,%lld\n", e, s.p1, s.p2, static_cast<long long>(s.collisions));
  }
  auto out = f.find("--save-table");
  if (out != f.end()) {
    std::vector<uint8_t> buf(controller->table_bytes());
    size_t n = 0;
    const Status s = controller->save_table(buf.data(), buf.size(), &n);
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
    std::istringstream in(line);
    float ir[8];
    std::string tok;
    int k = 0;
    while (in >> tok) {
      if (k == 8) die("stdin line " + std::to_string(number) + ": more than 8 values");
      errno = 0;
      char* end = nullptr;
      const float v = std::strtof(tok.c_str(), &end);
      if (*end != '\0' || errno == ERANGE || !std::isfinite(v))
        die("stdin line " + std::to_string(number) + ": '" + tok + "' is not a finite number");
      ir[k++] = v;
    }
    if (k != 8) die("stdin line " + std::to_string(number) + ": expected 8 IR values, got " + std::to_string(k));
    float motor[2];
    const Status s = controller->step(ir, motor);
    if (s != Status::Ok) die("stdin line " + std::to_string(number) + ": " + evite::ctl::status_name(s));
    std::printf("%.9g %.9g\n", motor[0], motor[1]);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) die(std::string("missing command\n") + kUsage);
  const std::string cmd = argv[1];
  if (cmd == "sim") return run_sim(argc, argv);
  if (cmd == "loop") return run_loop(argc, argv);
  if (cmd == "pil") return evite::tools::run_pil(argc, argv);
  if (cmd == "--help" || cmd == "-h") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  die("unknown command '" + cmd + "'\n" + kUsage);
}
