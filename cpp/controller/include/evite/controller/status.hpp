// Status codes returned by every fallible controller call, and the one
// assert macro of the library with its replaceable handler.
#pragma once

#include <cstdint>

namespace evite::ctl {

/// The outcome of a controller call. Every failure has its own code; a call
/// that fails leaves the controller as it was before the call.
enum class Status : std::uint8_t {
  Ok = 0,
  BadParameter,          ///< a parameter is out of its documented range (the Outcome names it)
  CapacityExceeded,      ///< a size is above a compiled capacity (lam and mu: the Outcome names it)
  NonFinite,             ///< an input vector holds a NaN or an infinity
  NotConfigured,         ///< the controller has no clusters yet
  BufferTooSmall,        ///< the output buffer cannot hold the table file
  TableTruncated,        ///< the table file ends before its declared size
  TableBadMagic,         ///< the table file does not start with "EVITETBL"
  TableBadVersion,       ///< the table file has a format version this build does not know
  TableBadHeader,        ///< header fields are inconsistent (header size, file size, reserved, zero sizes,
                         ///< options set in version 1 or all at their defaults in version 2)
  TableBadPadding,       ///< an alignment gap between sections is not zero
  TableDimensionMismatch,///< sensor or motor dimension differs from the compiled one
  TableTooLarge,         ///< n_s, n_a, lambda or mu is above the compiled capacity
  TableSizeMismatch,     ///< the buffer is longer than the file size the header declares
  TableBadCrc,           ///< the CRC-32 does not match the contents
  TableBadParameter,     ///< a parameter in the header is out of its range (the Outcome names it)
  TableNonFiniteCentre,  ///< a sensor or motor centre holds a NaN or an infinity
  TableBadBox,           ///< a sampling box is non-finite or has lo > hi
  TableBadWindow,        ///< an S(i, j) window is longer than lambda, names an unknown state, or has non-zero padding
  TableBadMuWindow,      ///< a mu-window is longer than mu, names an unknown action, or has non-zero padding
};

/// A status and, when a parameter is at fault, the name of its field (the
/// field table's name, as Python and the table file spell it): what the
/// checks of parameters and of table files return, so that a caller can say
/// which field was refused. A Status converts to an Outcome naming no field.
struct Outcome {
  Status status = Status::Ok;
  const char* field = nullptr;  ///< the parameter at fault, or null
  constexpr Outcome() = default;
  constexpr Outcome(Status s, const char* f = nullptr) : status(s), field(f) {}  // implicit: a Status is an Outcome
  constexpr bool ok() const { return status == Status::Ok; }
};
constexpr bool operator==(const Outcome& o, Status s) { return o.status == s; }
constexpr bool operator!=(const Outcome& o, Status s) { return o.status != s; }

/// A short stable name for a status ("ok", "table_bad_crc", ...).
constexpr const char* status_name(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::BadParameter: return "bad_parameter";
    case Status::CapacityExceeded: return "capacity_exceeded";
    case Status::NonFinite: return "non_finite";
    case Status::NotConfigured: return "not_configured";
    case Status::BufferTooSmall: return "buffer_too_small";
    case Status::TableTruncated: return "table_truncated";
    case Status::TableBadMagic: return "table_bad_magic";
    case Status::TableBadVersion: return "table_bad_version";
    case Status::TableBadHeader: return "table_bad_header";
    case Status::TableBadPadding: return "table_bad_padding";
    case Status::TableDimensionMismatch: return "table_dimension_mismatch";
    case Status::TableTooLarge: return "table_too_large";
    case Status::TableSizeMismatch: return "table_size_mismatch";
    case Status::TableBadCrc: return "table_bad_crc";
    case Status::TableBadParameter: return "table_bad_parameter";
    case Status::TableNonFiniteCentre: return "table_non_finite_centre";
    case Status::TableBadBox: return "table_bad_box";
    case Status::TableBadWindow: return "table_bad_window";
    case Status::TableBadMuWindow: return "table_bad_mu_window";
  }
  return "unknown";
}

/// Signature of the assert handler: the failed expression, file and line.
/// A handler must not return (reset the board, trap, or abort).
using AssertHandler = void (*)(const char* expr, const char* file, int line);

namespace detail {
[[noreturn]] inline void default_assert_handler(const char*, const char*, int) { __builtin_trap(); }
inline AssertHandler assert_handler = &default_assert_handler;
}  // namespace detail

/// Replace the assert handler (for all controllers in the program); returns
/// the previous one. Asserts guard internal invariants only: inputs are
/// checked and answered with a Status.
inline AssertHandler set_assert_handler(AssertHandler h) {
  AssertHandler old = detail::assert_handler;
  detail::assert_handler = h ? h : &detail::default_assert_handler;
  return old;
}

[[noreturn]] inline void assert_failed(const char* expr, const char* file, int line) {
  detail::assert_handler(expr, file, line);
  __builtin_trap();
}

}  // namespace evite::ctl

/// The library's single assert. Define EVITE_CTL_ASSERT before including to
/// compile it differently (for instance to nothing in a size-critical build).
#ifndef EVITE_CTL_ASSERT
#define EVITE_CTL_ASSERT(cond) \
  ((cond) ? static_cast<void>(0) : ::evite::ctl::assert_failed(#cond, __FILE__, __LINE__))
#endif
