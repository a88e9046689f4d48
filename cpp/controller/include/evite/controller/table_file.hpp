// The table file reader and writer (docs/table-format.md). The writer reads
// a controller through its inspection accessors; the reader checks every
// byte of a file, then hands it to Controller::install_table as a Reader.
// The controller knows nothing of the file; table_format.hpp holds the
// constants, layout and byte helpers both directions share.
//
// Nothing allocates, throws or uses RTTI: it builds for the Cortex-M4 as the
// controller does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "evite/controller/clustering.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/status.hpp"
#include "evite/controller/table_format.hpp"
#include "evite/robot/ir.hpp"

namespace evite::ctl {

namespace table {

/// True when every alignment gap between the sections of a file laid out
/// by l (for these sizes) holds zeros only.
inline bool padding_is_zero(const std::uint8_t* data, const Layout& l, std::uint64_t n_s, std::uint64_t n_a,
                            std::uint64_t sensor_dim, std::uint64_t motor_dim, std::uint64_t lam,
                            std::uint64_t mu) {
  const std::uint64_t ends[8][2] = {
      {l.sensor_centres + 4 * n_s * sensor_dim, l.motor_centres},
      {l.motor_centres + 4 * n_a * motor_dim, l.box_lo},
      {l.box_lo + 4 * n_a * motor_dim, l.box_hi},
      {l.box_hi + 4 * n_a * motor_dim, l.window_sizes},
      {l.window_sizes + 4 * n_s * n_a, l.window_states},
      {l.window_states + 2 * n_s * n_a * lam, l.mu_sizes},
      {l.mu_sizes + 4 * n_s, l.mu_actions},
      {l.mu_actions + 2 * n_s * mu, l.crc},
  };
  for (const auto& gap : ends)
    for (std::uint64_t k = gap[0]; k < gap[1]; ++k)
      if (data[k] != 0) return false;
  return true;
}

/// True when each of `rows` windows (u32 sizes from byte `sizes`, rows of
/// `length` u16 entries from byte `entries`) holds at most `length` entries,
/// each below `bound`, and zeros after them.
inline bool windows_are_valid(const std::uint8_t* data, std::uint64_t sizes, std::uint64_t entries, std::uint64_t rows,
                              std::uint32_t length, std::uint32_t bound) {
  for (std::uint64_t r = 0; r < rows; ++r) {
    const std::uint32_t n = load_u32(data + sizes + 4 * r);
    if (n > length) return false;
    for (std::uint64_t a = 0; a < length; ++a) {
      const std::uint16_t v = load_u16(data + entries + 2 * (r * length + a));
      if (a < n ? v >= bound : v != 0) return false;
    }
  }
  return true;
}

// the parameters' header bytes: each after the file's own fields and inside the header, none shared, of a
// kind the header stores (u32, f32, or a u8 option code)
constexpr bool params_fit_the_header() {
  const fields::List list = fields::table_of<ControllerParams>();
  for (const fields::Field& f : list) {
    if (f.kind != fields::Kind::U32 && f.kind != fields::Kind::F32 && f.kind != fields::Kind::Option) return false;
    const int lo = f.header.byte, hi = f.header.byte + static_cast<int>(f.size());
    if (lo < static_cast<int>(kOffParams) || hi > static_cast<int>(kHeaderBytes)) return false;
    for (const fields::Field& g : list)
      if (&g != &f && g.header.byte < hi && g.header.byte + static_cast<int>(g.size()) > lo) return false;
  }
  return true;
}
static_assert(params_fit_the_header(), "EVITE_CONTROLLER_PARAMS: a header byte is missing, shared or outside the header");
static_assert(kHeaderBytes - kOffParams == kParamsRoom, "a controller keeps its parameters in the header's room");

// one parameter in a header, in its own type: a u32, an f32, or an option's code in one byte
inline void load_param(const std::uint8_t* at, std::uint32_t* v) { *v = load_u32(at); }
inline void load_param(const std::uint8_t* at, float* v) { *v = load_f32(at); }
template <class E>
void load_param(const std::uint8_t* at, E* v) {
  static_assert(std::is_enum_v<E>, "the header holds u32, f32 and option parameters");
  *v = static_cast<E>(at[0]);
}
inline void store_param(std::uint8_t* at, std::uint32_t v) { store_u32(at, v); }
inline void store_param(std::uint8_t* at, float v) { store_f32(at, v); }
template <class E>
void store_param(std::uint8_t* at, E v) {
  static_assert(std::is_enum_v<E>, "the header holds u32, f32 and option parameters");
  at[0] = static_cast<std::uint8_t>(v);
}
// whether a parameter is an option set to other than its default (code 0)
template <class T>
constexpr bool option_set(T v) {
  if constexpr (std::is_enum_v<T>) return static_cast<int>(v) != 0;
  return false;
}

// what each line of EVITE_CONTROLLER_PARAMS does for the header (p the parameters, at the header)
#define EVITE_TABLE_LOAD_PARAM(name, type, def, range, unit, doc, byte) load_param(at + (byte), &p.name);
#define EVITE_TABLE_STORE_PARAM(name, type, def, range, unit, doc, byte) store_param(at + (byte), p.name);
#define EVITE_TABLE_OPTION_SET(name, type, def, range, unit, doc, byte) set = set || option_set(p.name);
#define EVITE_TABLE_PARAM_BYTE(name, type, def, range, unit, doc, byte) \
  if (b >= (byte) && b < (byte) + (std::is_enum_v<type> ? 1u : 4u)) return true;

/// Whether header byte b holds a parameter (the others after kOffParams are reserved, zero).
constexpr bool is_param_byte(std::uint32_t b) {
  EVITE_CONTROLLER_PARAMS(EVITE_TABLE_PARAM_BYTE)
  return false;
}

/// Whether any option of p is not its default (code 0): such tables are version 2, the others version 1.
inline bool options_set(const ControllerParams& p) {
  bool set = false;
  EVITE_CONTROLLER_PARAMS(EVITE_TABLE_OPTION_SET)
  return set;
}

/// The format version of p's table file (kVersion2 exactly when an option is set).
inline std::uint32_t version_of(const ControllerParams& p) { return options_set(p) ? kVersion2 : kVersion1; }

/// The controller parameters in a file's header (version 1 holds zeros where version 2 has the options: the defaults).
inline ControllerParams header_params(const std::uint8_t* at) {
  ControllerParams p;
  EVITE_CONTROLLER_PARAMS(EVITE_TABLE_LOAD_PARAM)
  return p;
}

/// Write p's parameters to a header (an option's code is 0 whenever the file is version 1).
inline void store_params(std::uint8_t* at, const ControllerParams& p) { EVITE_CONTROLLER_PARAMS(EVITE_TABLE_STORE_PARAM) }

#undef EVITE_TABLE_LOAD_PARAM
#undef EVITE_TABLE_STORE_PARAM
#undef EVITE_TABLE_OPTION_SET
#undef EVITE_TABLE_PARAM_BYTE

/// A table file that validate_table accepted, read where it lies: what
/// Controller::install_table takes (the names mirror the controller's own
/// accessors).
class Reader {
 public:
  explicit Reader(const std::uint8_t* data)
      : data_(data),
        params_(header_params(data)),
        n_s_(static_cast<int>(load_u32(data + kOffNs))),
        n_a_(static_cast<int>(load_u32(data + kOffNa))),
        l_(layout(load_u32(data + kOffNs), load_u32(data + kOffNa), load_u32(data + kOffSensorDim),
                  load_u32(data + kOffMotorDim), params_.lam, params_.mu)) {}

  const ControllerParams& params() const { return params_; }
  int n_s() const { return n_s_; }
  int n_a() const { return n_a_; }
  F32Section sensor_centres() const { return {data_ + l_.sensor_centres}; }
  F32Section motor_centres() const { return {data_ + l_.motor_centres}; }
  F32Section box_lo() const { return {data_ + l_.box_lo}; }
  F32Section box_hi() const { return {data_ + l_.box_hi}; }
  /// |S(i, j)|, and its age-th oldest entry.
  int window_size(int i, int j) const { return static_cast<int>(load_u32(data_ + l_.window_sizes + 4 * row(i, j))); }
  int window_state(int i, int j, int age) const {
    return load_u16(data_ + l_.window_states + 2 * (row(i, j) * params_.lam + static_cast<std::uint64_t>(age)));
  }
  /// Entries in state i's mu-window, and its age-th oldest action.
  int mu_window_size(int i) const {
    return static_cast<int>(load_u32(data_ + l_.mu_sizes + 4 * static_cast<std::uint64_t>(i)));
  }
  int mu_window_action(int i, int age) const {
    return load_u16(data_ + l_.mu_actions +
                    2 * (static_cast<std::uint64_t>(i) * params_.mu + static_cast<std::uint64_t>(age)));
  }

 private:
  std::uint64_t row(int i, int j) const {
    return static_cast<std::uint64_t>(i) * static_cast<std::uint64_t>(n_a_) + static_cast<std::uint64_t>(j);
  }
  const std::uint8_t* data_;
  ControllerParams params_;
  int n_s_, n_a_;
  Layout l_;
};

}  // namespace table

/// Bytes of c's table file for its current sizes (0 when unconfigured).
template <class C>
std::size_t table_bytes(const C& c) {
  if (c.n_sensor_clusters() == 0) return 0;
  return static_cast<std::size_t>(table::layout(c.n_sensor_clusters(), c.n_action_clusters(), C::kSensorDim,
                                                C::kMotorDim, c.params().lam, c.params().mu)
                                      .file_bytes);
}

/// Write c's table file to out[0..capacity); the size goes to *written.
template <class C>
Status save_table(const C& c, std::uint8_t* out, std::size_t capacity, std::size_t* written) {
  using namespace table;
  constexpr int SDim = C::kSensorDim, MDim = C::kMotorDim;
  const int n_s = c.n_sensor_clusters(), n_a = c.n_action_clusters();
  const ControllerParams& p = c.params();
  if (n_s == 0) return Status::NotConfigured;
  const Layout l = layout(n_s, n_a, SDim, MDim, p.lam, p.mu);
  if (!out || capacity < l.file_bytes) return Status::BufferTooSmall;
  std::memset(out, 0, static_cast<std::size_t>(l.file_bytes));
  std::memcpy(out + kOffMagic, kMagic, sizeof kMagic);
  store_u32(out + kOffVersion, version_of(p));
  store_u32(out + kOffHeaderBytes, kHeaderBytes);
  store_u32(out + kOffFileBytes, static_cast<std::uint32_t>(l.file_bytes));
  store_u32(out + kOffNs, static_cast<std::uint32_t>(n_s));
  store_u32(out + kOffNa, static_cast<std::uint32_t>(n_a));
  store_u32(out + kOffSensorDim, SDim);
  store_u32(out + kOffMotorDim, MDim);
  store_params(out, p);
  // centres and boxes, row-major
  for (int i = 0; i < n_s; ++i)
    for (int d = 0; d < SDim; ++d) store_f32(out + l.sensor_centres + 4 * (i * SDim + d), c.sensor_centre(i)[d]);
  for (int j = 0; j < n_a; ++j)
    for (int d = 0; d < MDim; ++d) {
      const int k = j * MDim + d;
      store_f32(out + l.motor_centres + 4 * k, c.motor_centre(j)[d]);
      store_f32(out + l.box_lo + 4 * k, c.box_lo(j)[d]);
      store_f32(out + l.box_hi + 4 * k, c.box_hi(j)[d]);
    }
  // S windows, oldest entry first
  const std::size_t lam = p.lam;
  for (int i = 0; i < n_s; ++i)
    for (int j = 0; j < n_a; ++j) {
      const std::size_t r = static_cast<std::size_t>(i) * n_a + j;
      const int n = c.window_size(i, j);
      store_u32(out + l.window_sizes + 4 * r, static_cast<std::uint32_t>(n));
      for (int age = 0; age < n; ++age)
        store_u16(out + l.window_states + 2 * (r * lam + age), static_cast<std::uint16_t>(c.window_state(i, j, age)));
    }
  // mu-windows, oldest entry first
  for (int i = 0; i < n_s; ++i) {
    const int n = c.mu_window_size(i);
    store_u32(out + l.mu_sizes + 4 * static_cast<std::size_t>(i), static_cast<std::uint32_t>(n));
    for (int age = 0; age < n; ++age)
      store_u16(out + l.mu_actions + 2 * (static_cast<std::size_t>(i) * p.mu + age),
                static_cast<std::uint16_t>(c.mu_window_action(i, age)));
  }
  store_u32(out + l.crc, crc32(out, static_cast<std::size_t>(l.crc)));
  if (written) *written = static_cast<std::size_t>(l.file_bytes);
  return Status::Ok;
}

/// Check a table file in data[0..n) against the capacities of controller
/// type C without changing anything; the first problem found is returned
/// (see Status for the order of checks), naming the parameter when a
/// parameter is refused.
template <class C>
Outcome validate_table(const std::uint8_t* data, std::size_t n) {
  using namespace table;
  constexpr std::uint32_t SDim = C::kSensorDim, MDim = C::kMotorDim;
  if (!data || n < sizeof kMagic) return Status::TableTruncated;
  if (std::memcmp(data, kMagic, sizeof kMagic) != 0) return Status::TableBadMagic;
  if (n < kOffVersion + 4) return Status::TableTruncated;
  const std::uint32_t version = load_u32(data + kOffVersion);
  if (version != kVersion1 && version != kVersion2) return Status::TableBadVersion;
  if (n < kHeaderBytes) return Status::TableTruncated;
  if (load_u32(data + kOffHeaderBytes) != kHeaderBytes) return Status::TableBadHeader;
  ControllerParams p = header_params(data);
  const std::uint32_t n_s = load_u32(data + kOffNs), n_a = load_u32(data + kOffNa);
  const std::uint32_t lam = p.lam, mu = p.mu;
  if (load_u32(data + kOffSensorDim) != SDim || load_u32(data + kOffMotorDim) != MDim)
    return Status::TableDimensionMismatch;
  if (n_s == 0 || n_a == 0 || lam == 0 || mu == 0) return Status::TableBadHeader;
  if (n_s > static_cast<std::uint32_t>(C::kMaxSensorClusters) ||
      n_a > static_cast<std::uint32_t>(C::kMaxActionClusters) || lam > static_cast<std::uint32_t>(C::kLambda) ||
      mu > static_cast<std::uint32_t>(C::kMu))
    return Status::TableTooLarge;
  const Layout l = layout(n_s, n_a, SDim, MDim, lam, mu);
  if (load_u32(data + kOffFileBytes) != l.file_bytes) return Status::TableBadHeader;
  if (n < l.file_bytes) return Status::TableTruncated;
  if (n > l.file_bytes) return Status::TableSizeMismatch;
  if (load_u32(data + l.crc) != crc32(data, static_cast<std::size_t>(l.crc))) return Status::TableBadCrc;
  // the reserved bytes are zero; the options are zero in version 1 and not all zero in version 2 (that file is version 1)
  for (std::uint32_t b = kOffParams; b < kHeaderBytes; ++b)
    if (!is_param_byte(b) && data[b] != 0) return Status::TableBadHeader;
  if ((version == kVersion2) != options_set(p)) return Status::TableBadHeader;
  if (!padding_is_zero(data, l, n_s, n_a, SDim, MDim, lam, mu)) return Status::TableBadPadding;
  // parameters: a file holds its threshold itself (0, "equal to lam", is for configure)
  if (p.babble_threshold == 0) return {Status::TableBadParameter, "babble_threshold"};
  const Outcome checked = C::check_params(&p, n_a);
  if (!checked.ok()) return {Status::TableBadParameter, checked.field};
  // centres and boxes
  for (std::uint64_t k = 0; k < std::uint64_t{n_s} * SDim; ++k) {
    const float v = load_f32(data + l.sensor_centres + 4 * k);
    if (!all_finite(&v, 1)) return Status::TableNonFiniteCentre;
  }
  for (std::uint64_t k = 0; k < std::uint64_t{n_a} * MDim; ++k) {
    const float v = load_f32(data + l.motor_centres + 4 * k);
    if (!all_finite(&v, 1)) return Status::TableNonFiniteCentre;
  }
  for (std::uint64_t k = 0; k < std::uint64_t{n_a} * MDim; ++k) {
    const float lo = load_f32(data + l.box_lo + 4 * k), hi = load_f32(data + l.box_hi + 4 * k);
    if (!all_finite(&lo, 1) || !all_finite(&hi, 1) || !(lo <= hi)) return Status::TableBadBox;
  }
  // S windows: size <= lam, states < n_s, zero padding; mu-windows: size <= mu, actions < n_a, zero padding
  if (!windows_are_valid(data, l.window_sizes, l.window_states, std::uint64_t{n_s} * n_a, lam, n_s))
    return Status::TableBadWindow;
  if (!windows_are_valid(data, l.mu_sizes, l.mu_actions, n_s, mu, n_a)) return Status::TableBadMuWindow;
  return Status::Ok;
}

/// Load a table file from data[0..n) into *c: on success the
/// discretisation, parameters, windows and counts are replaced (counts and
/// entropies are recomputed from the windows) and mode counts restart at
/// zero; on any failure *c is unchanged.
template <class C>
Outcome load_table(C* c, const std::uint8_t* data, std::size_t n) {
  const Outcome s = validate_table<C>(data, n);
  if (!s.ok()) return s;
  c->install_table(table::Reader(data));
  return Status::Ok;
}

}  // namespace evite::ctl
