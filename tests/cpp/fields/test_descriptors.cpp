// Field tables: a struct described by one list gives its members and
// defaults, descriptors in list order, a range check in each field's own
// type, and values by descriptor; a struct made up here for every kind.
#include <cstdint>
#include <cstring>
#include <limits>

#include "check.hpp"
#include "evite/fields/field.hpp"
#include "evite/fields/text.hpp"

namespace demo {

enum class Shade : std::uint8_t { Light = 0, Dark = 1, Dusk = 2 };
constexpr const char* option_name(Shade s) { return s == Shade::Dark ? "dark" : (s == Shade::Dusk ? "dusk" : "light"); }
constexpr int option_count(Shade) { return 3; }

#define DEMO_FIELDS(F)                                                                        \
  F(count, std::uint32_t, 7, fields::within(1, 100), "items", "how many")                     \
  F(offset, int, -3, fields::at_least(-10), "", "where it starts")                            \
  F(weight, float, 0.25f, fields::within(0, 1), "", "a share")                                \
  F(scale, double, 2.0, fields::above(0), "m", "a length", 44)                                \
  F(shade, Shade, Shade::Dusk, fields::kOptions, "", "a choice")                              \
  F(limit, std::uint32_t, 5, fields::at_least(0, "<= count"), "items", "a bound on count")

namespace fields = evite::fields;
struct Demo {
  DEMO_FIELDS(EVITE_FIELD_MEMBER)
};
EVITE_FIELD_TABLE(Demo, DEMO_FIELDS)

}  // namespace demo

using demo::Demo;
using evite::fields::Field;
using evite::fields::Kind;

TEST_CASE("the list gives the members their defaults and the descriptors in order") {
  const Demo d;
  CHECK(d.count == 7u && d.offset == -3 && d.weight == 0.25f && d.scale == 2.0 && d.shade == demo::Shade::Dusk);
  const evite::fields::List l = evite::fields::table_of<Demo>();
  CHECK_EQ(l.count, 6);
  const char* names[] = {"count", "offset", "weight", "scale", "shade", "limit"};
  const Kind kinds[] = {Kind::U32, Kind::I32, Kind::F32, Kind::F64, Kind::Option, Kind::U32};
  int k = 0;
  for (const Field& f : l) {
    CHECK(std::strcmp(f.name, names[k]) == 0 && f.kind == kinds[k]);
    CHECK_EQ(evite::fields::get(&d, f), f.def);  // the descriptor's default is the member's
    ++k;
  }
  CHECK(evite::fields::find<Demo>("scale")->header.byte == 44 && evite::fields::find<Demo>("count")->header.byte == -1);
  CHECK(evite::fields::find<Demo>("nothing") == nullptr);
  const Field& shade = *evite::fields::find<Demo>("shade");
  CHECK(shade.option_count == 3 && std::strcmp(shade.option_name(1), "dark") == 0);
  CHECK(evite::fields::option_code(shade, "dusk") == 2 && evite::fields::option_code(shade, "dawn") == -1);
}

TEST_CASE("the range check names the first field out of range in the field's own type") {
  Demo d;
  CHECK(out_of_range(d) == nullptr);
  d.count = 0;
  d.weight = 2.0f;
  CHECK(std::strcmp(out_of_range(d), "count") == 0);  // list order
  d.count = 100;  // the closed bound
  CHECK(std::strcmp(out_of_range(d), "weight") == 0);
  d.weight = std::numeric_limits<float>::quiet_NaN();
  CHECK(std::strcmp(out_of_range(d), "weight") == 0);
  d.weight = 1.0f;
  d.offset = -11;
  CHECK(std::strcmp(out_of_range(d), "offset") == 0);
  d.offset = 2147483647;  // at_least: up to the type's own end
  d.scale = 0.0;  // above(0) is open
  CHECK(std::strcmp(out_of_range(d), "scale") == 0);
  d.scale = std::numeric_limits<double>::infinity();
  CHECK(std::strcmp(out_of_range(d), "scale") == 0);
  d.scale = 1e-300;
  d.shade = static_cast<demo::Shade>(3);
  CHECK(std::strcmp(out_of_range(d), "shade") == 0);
  d.shade = demo::Shade::Light;
  d.limit = 4294967295u;  // a rule beyond the range is the struct's own check, not this one
  CHECK(out_of_range(d) == nullptr);
  CHECK(evite::fields::first_out_of_range(d) == nullptr);
}

TEST_CASE("values are set and read by descriptor") {
  Demo d;
  for (const Field& f : evite::fields::table_of<Demo>()) evite::fields::set(&d, f, 1.0);
  CHECK(d.count == 1u && d.offset == 1 && d.weight == 1.0f && d.scale == 1.0 && d.shade == demo::Shade::Dark);
  evite::fields::set(&d, *evite::fields::find<Demo>("offset"), -7.0);
  CHECK_EQ(evite::fields::get(&d, *evite::fields::find<Demo>("offset")), -7.0);
}

TEST_CASE("a refusal says the name, the range and the value") {
  const Field& count = *evite::fields::find<Demo>("count");
  CHECK(evite::fields::refusal(count, 0) == "count must be >= 1 and <= 100, got 0");
  CHECK(evite::fields::refusal(*evite::fields::find<Demo>("weight"), 0.95f) == "weight must be >= 0 and <= 1, got 0.95");
  CHECK(evite::fields::refusal(*evite::fields::find<Demo>("scale"), -1) == "scale must be > 0, got -1");
  CHECK(evite::fields::refusal(*evite::fields::find<Demo>("shade"), 3) == "shade must be one of light, dark, dusk, got 3");
  CHECK(evite::fields::refusal(*evite::fields::find<Demo>("limit"), 9) == "limit must be >= 0 and <= count, got 9");
  CHECK(evite::fields::range_text(*evite::fields::find<Demo>("offset")) == ">= -10");
  Demo d;
  d.count = 101;
  CHECK_THROWS_WITH(evite::fields::check_ranges(d), "count must be >= 1 and <= 100, got 101");
}

TEST_MAIN()
