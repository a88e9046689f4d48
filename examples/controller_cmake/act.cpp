// act: a table file learned by evite, and one line of 8 raw IR values per control step on stdin; prints the two
// wheel speeds (steps/s) the EvITE controller chooses at each step, as `evite-controller loop` does.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

#include "evite/controller/host.hpp"
#include "evite/controller/table_file.hpp"

int main(int argc, char** argv) {
  if (argc != 5 || std::strcmp(argv[1], "--table") != 0 || std::strcmp(argv[3], "--seed") != 0) {
    std::fprintf(stderr, "usage: act --table FILE --seed S < readings\n");
    return 2;
  }
  std::ifstream file(argv[2], std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  // the controller is seeded as evite seeds a run's controller from its seed
  auto controller = std::make_unique<evite::ctl::HostController>(evite::ctl::controller_seed(std::strtoull(argv[4], nullptr, 10)));
  const evite::ctl::Outcome loaded =
      evite::ctl::load_table(controller.get(), reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  if (!loaded.ok()) {
    std::fprintf(stderr, "act: %s: table refused: %s\n", argv[2], evite::ctl::status_name(loaded.status));
    return 2;
  }
  float ir[8], wheels[2];
  while (std::scanf("%f %f %f %f %f %f %f %f", &ir[0], &ir[1], &ir[2], &ir[3], &ir[4], &ir[5], &ir[6], &ir[7]) == 8) {
    const evite::ctl::Status s = controller->step(ir, wheels);
    if (s != evite::ctl::Status::Ok) {
      std::fprintf(stderr, "act: %s\n", evite::ctl::status_name(s));
      return 1;
    }
    std::printf("%.9g %.9g\n", wheels[0], wheels[1]);
  }
  return 0;
}
