// Whether a table file fits a controller build: the header's n_s, n_a, lam
// and mu are the capacities the table needs; a build compiled with smaller
// ones refuses it (Status::TableTooLarge). This says which size and which
// limit, for the firmware and evite-controller to report.
#pragma once

#include <cstddef>
#include <cstdint>

#include "evite/controller/table_file.hpp"
#include "evite/controller/table_format.hpp"

namespace evite::ctl {

/// The sizes a table needs, or the capacities a build was compiled with.
struct TableSizes {
  std::uint32_t n_s = 0;  ///< sensor clusters
  std::uint32_t n_a = 0;  ///< action clusters
  std::uint32_t lam = 0;  ///< S(i, j) window length
  std::uint32_t mu = 0;   ///< mu-window length
};

/// The first size of a table above a capacity (in the order n_s, n_a,
/// lam, mu): its name, what the table needs and what was compiled.
/// name is null when everything fits.
struct TableExcess {
  const char* name = nullptr;
  std::uint32_t needed = 0;
  std::uint32_t compiled = 0;
};

/// The capacities of a controller type.
template <class C>
constexpr TableSizes compiled_sizes() {
  return {static_cast<std::uint32_t>(C::kMaxSensorClusters), static_cast<std::uint32_t>(C::kMaxActionClusters),
          static_cast<std::uint32_t>(C::kLambda), static_cast<std::uint32_t>(C::kMu)};
}

/// The sizes a table file's header declares; false when data[0..n) is too
/// short to hold a header (the controller's reader says what else is wrong).
inline bool table_sizes(const std::uint8_t* data, std::size_t n, TableSizes* out) {
  using namespace table;
  if (!data || n < kHeaderBytes) return false;
  const ControllerParams p = header_params(data);
  out->n_s = load_u32(data + kOffNs);
  out->n_a = load_u32(data + kOffNa);
  out->lam = p.lam;
  out->mu = p.mu;
  return true;
}

/// The first size of `needed` above `compiled`.
constexpr TableExcess first_excess(const TableSizes& needed, const TableSizes& compiled) {
  if (needed.n_s > compiled.n_s) return {"n_s", needed.n_s, compiled.n_s};
  if (needed.n_a > compiled.n_a) return {"n_a", needed.n_a, compiled.n_a};
  if (needed.lam > compiled.lam) return {"lam", needed.lam, compiled.lam};
  if (needed.mu > compiled.mu) return {"mu", needed.mu, compiled.mu};
  return {};
}

}  // namespace evite::ctl
