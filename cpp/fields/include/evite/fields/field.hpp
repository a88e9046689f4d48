// Field tables: a parameter struct described once. Each struct's fields are
// an X-macro list, one line per field,
//
//   F(name, type, default, range, unit, meaning[, table file header byte])
//
// from which come the struct itself (EVITE_FIELD_MEMBER), its defaults, its
// range check and a constexpr table of descriptors (EVITE_FIELD_TABLE), and
// through the list and the table the Python bindings' keyword arguments and
// dicts (cpp/bindings/fields.hpp) and the table file's header (the
// controller's, table_file.hpp). MuJoCo makes its bindings from one
// introspection table in the same way. The checks and the header compare and
// convert in each field's own type; the descriptors' doubles serve the host.
//
// Header-only and heap-free, <cstddef>, <cstdint> and <cstring> only: the
// controller includes it on the Cortex-M4 as the simulator does on the host.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace evite::fields {

/// How a field's value is stored in its struct.
enum class Kind : std::uint8_t {
  U32,     ///< std::uint32_t
  I32,     ///< int
  F32,     ///< float
  F64,     ///< double
  Option,  ///< an enum class over std::uint8_t whose codes 0..count-1 have names (option_name, option_count)
};

/// Largest value of an unbounded range.
inline constexpr double kUnbounded = 1.7976931348623157e308;

/// The closed range [lo, hi] of a number (open at lo when `above`), and a
/// rule the struct's own check adds (text, or null), such as a bound that
/// depends on another field or on a build's capacity.
struct Range {
  double lo = 0;
  double hi = kUnbounded;
  bool above = false;
  const char* rule = nullptr;
};
/// lo <= v <= hi.
constexpr Range within(double lo, double hi, const char* rule = nullptr) { return {lo, hi, false, rule}; }
/// v >= lo.
constexpr Range at_least(double lo, const char* rule = nullptr) { return {lo, kUnbounded, false, rule}; }
/// v > lo.
constexpr Range above(double lo) { return {lo, kUnbounded, true, nullptr}; }
/// An option's range: its codes (filled in from option_count).
inline constexpr Range kOptions{};

/// A table file header byte, or none.
struct Header {
  int byte = -1;
};

/// One field of a parameter struct.
struct Field {
  const char* name;   ///< the one name of the quantity: C++ member, Python keyword, dict key, header field
  Kind kind;
  std::size_t offset;  ///< offsetof(struct, member)
  double def;         ///< the default (an option's: its code)
  Range range;        ///< an option's: [0, option_count - 1]
  const char* unit;   ///< "" when it has none
  const char* doc;    ///< one line: what it means
  int option_count;   ///< options: how many codes
  const char* (*option_name)(int code);  ///< options: the name of a code
  Header header;      ///< where the table file's header holds it (controller parameters)

  /// Bytes of the value in the struct and in a table file's header (an option: one).
  constexpr std::size_t size() const { return kind == Kind::F64 ? 8 : (kind == Kind::Option ? 1 : 4); }
};

namespace detail {
template <class E>
const char* name_of_code(int code) {
  return option_name(static_cast<E>(code));
}
template <class T>
constexpr Kind kind_of() {
  if constexpr (std::is_enum_v<T>) {
    static_assert(std::is_same_v<std::underlying_type_t<T>, std::uint8_t>, "an option is an enum over std::uint8_t");
    return Kind::Option;
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return Kind::U32;
  } else if constexpr (std::is_same_v<T, int>) {
    return Kind::I32;
  } else if constexpr (std::is_same_v<T, float>) {
    return Kind::F32;
  } else {
    static_assert(std::is_same_v<T, double>, "a field is std::uint32_t, int, float, double or an option");
    return Kind::F64;
  }
}
}  // namespace detail

/// The descriptor of a member of type T (what EVITE_FIELD_TABLE writes for each line).
template <class T, class D>
constexpr Field describe(const char* name, std::size_t offset, D def, Range range, const char* unit, const char* doc,
                         Header header) {
  if constexpr (std::is_enum_v<T>) {
    const int count = option_count(T{});
    return {name,  detail::kind_of<T>(), offset, double(static_cast<int>(def)), {0, double(count - 1), false, range.rule},
            unit,  doc,                 count,  &detail::name_of_code<T>,       header};
  } else {
    // an integer's range stops where its type does
    if constexpr (std::is_same_v<T, std::uint32_t>) {
      if (range.lo < 0) range.lo = 0;
      if (range.hi > 4294967295.0) range.hi = 4294967295.0;
    } else if constexpr (std::is_same_v<T, int>) {
      if (range.lo < -2147483648.0) range.lo = -2147483648.0;
      if (range.hi > 2147483647.0) range.hi = 2147483647.0;
    }
    return {name, detail::kind_of<T>(), offset, double(T(def)), range, unit, doc, 0, nullptr, header};
  }
}

/// A struct's descriptors, in declaration order.
struct List {
  const Field* first;
  int count;
  constexpr const Field* begin() const { return first; }
  constexpr const Field* end() const { return first + count; }
};

/// The field table of struct S (found by argument-dependent lookup: EVITE_FIELD_TABLE declares it beside S).
template <class S>
constexpr List table_of() {
  return field_table(static_cast<const S*>(nullptr));
}

/// The descriptor of S called `name`, or null.
template <class S>
const Field* find(const char* name) {
  for (const Field& f : table_of<S>())
    if (std::strcmp(f.name, name) == 0) return &f;
  return nullptr;
}

/// A field's value as a double (an option: its code).
inline double get(const void* s, const Field& f) {
  const unsigned char* p = static_cast<const unsigned char*>(s) + f.offset;
  switch (f.kind) {
    case Kind::U32: {
      std::uint32_t v;
      std::memcpy(&v, p, sizeof v);
      return double(v);
    }
    case Kind::I32: {
      int v;
      std::memcpy(&v, p, sizeof v);
      return double(v);
    }
    case Kind::F32: {
      float v;
      std::memcpy(&v, p, sizeof v);
      return double(v);
    }
    case Kind::F64: {
      double v;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
    case Kind::Option:
      return double(*p);
  }
  return 0;
}

/// Set a field from a double its type can hold (an option: its code); the struct's check says whether it is in range.
inline void set(void* s, const Field& f, double v) {
  unsigned char* p = static_cast<unsigned char*>(s) + f.offset;
  switch (f.kind) {
    case Kind::U32: {
      const std::uint32_t x = static_cast<std::uint32_t>(v);
      std::memcpy(p, &x, sizeof x);
      return;
    }
    case Kind::I32: {
      const int x = static_cast<int>(v);
      std::memcpy(p, &x, sizeof x);
      return;
    }
    case Kind::F32: {
      const float x = static_cast<float>(v);
      std::memcpy(p, &x, sizeof x);
      return;
    }
    case Kind::F64:
      std::memcpy(p, &v, sizeof v);
      return;
    case Kind::Option:
      *p = static_cast<unsigned char>(v);
      return;
  }
}

/// A range in a field's own type, so that a check compares in that type (on the Cortex-M4, no double arithmetic).
template <class T>
struct Bounds {
  T lo, hi;
  bool above;
};
/// An option's range: its codes, 0 .. option_count - 1.
struct OptionBounds {};

/// The range r in type T (an integer's stops where T does; an option's are its codes), computed at compile time
/// where EVITE_FIELD_RANGE_CHECK uses it.
template <class T>
constexpr auto bounds_of(Range r) {
  if constexpr (std::is_enum_v<T>) {
    return OptionBounds{};
  } else {
    const double least = std::is_floating_point_v<T> ? -static_cast<double>(std::numeric_limits<T>::max())
                                                      : static_cast<double>(std::numeric_limits<T>::min());
    const double most = static_cast<double>(std::numeric_limits<T>::max());
    return Bounds<T>{static_cast<T>(r.lo < least ? least : r.lo), static_cast<T>(r.hi > most ? most : r.hi), r.above};
  }
}
/// Whether v lies in b: finite for a float, then within it.
template <class T>
constexpr bool holds(Bounds<T> b, T v) {
  if constexpr (std::is_floating_point_v<T>)
    if (!(v == v) || v > std::numeric_limits<T>::max() || v < -std::numeric_limits<T>::max()) return false;
  return (b.above ? v > b.lo : v >= b.lo) && v <= b.hi;
}
/// Whether an option's code is one of its values.
template <class E>
constexpr bool holds(OptionBounds, E v) {
  return static_cast<int>(v) < option_count(E{});
}

/// The descriptor of the first field of s out of its range, or null (the rules a struct's own check adds are not
/// tested here): the check EVITE_FIELD_TABLE writes for S, field by field in each field's own type.
template <class S>
const Field* first_out_of_range(const S& s) {
  const char* name = out_of_range(s);
  return name ? find<S>(name) : nullptr;
}

/// The code whose name is `name`, or -1.
inline int option_code(const Field& f, const char* name) {
  for (int k = 0; k < f.option_count; ++k)
    if (std::strcmp(f.option_name(k), name) == 0) return k;
  return -1;
}

}  // namespace evite::fields

/// The member a line of a field list declares, with its default.
#define EVITE_FIELD_MEMBER(name, type, def, ...) type name = def;

/// One descriptor of a field list (used inside EVITE_FIELD_TABLE, where Owner is the struct).
#define EVITE_FIELD_DESCRIPTOR(name, type, def, range, unit, doc, ...) \
  ::evite::fields::describe<type>(#name, offsetof(Owner, name), def, range, unit, doc, ::evite::fields::Header{__VA_ARGS__}),

/// The range check of one field of s (used inside EVITE_FIELD_TABLE's out_of_range), in the field's own type.
#define EVITE_FIELD_RANGE_CHECK(name, type, def, range, ...)                       \
  {                                                                                \
    constexpr auto bounds = ::evite::fields::bounds_of<type>(range);              \
    if (!::evite::fields::holds(bounds, s.name)) return #name;                     \
  }

/// Declares beside Struct (in its namespace), whose fields are the X-macro list LIST: its table,
/// Struct##Fields::list, the field_table() that evite::fields::table_of<Struct>() finds, and
/// out_of_range(s), the name of the first field of s out of its range or null.
#define EVITE_FIELD_TABLE(Struct, LIST)                                                                         \
  struct Struct##Fields {                                                                                       \
    using Owner = Struct;                                                                                       \
    static_assert(std::is_standard_layout_v<Owner>, #Struct " is read and written by offset");                \
    static constexpr ::evite::fields::Field list[] = {LIST(EVITE_FIELD_DESCRIPTOR)};                           \
  };                                                                                                            \
  constexpr ::evite::fields::List field_table(const Struct*) {                                                  \
    return {Struct##Fields::list, static_cast<int>(sizeof Struct##Fields::list / sizeof Struct##Fields::list[0])}; \
  }                                                                                                             \
  inline const char* out_of_range(const Struct& s) {                                                            \
    LIST(EVITE_FIELD_RANGE_CHECK)                                                                               \
    return nullptr;                                                                                             \
  }
