// The table file's constants, layout, byte order helpers and CRC-32 (the
// reader and writer are table_file.hpp's). docs/table-format.md describes the
// format; python/evite/tables.py, its Python writer, takes every number here
// from the binding (_core.TABLE_FORMAT, _core.table_layout).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace evite::ctl::table {

/// The eight bytes every table file starts with.
inline constexpr char kMagic[8] = {'E', 'V', 'I', 'T', 'E', 'T', 'B', 'L'};
/// Format version 1: the options of the controller are the defaults (raw
/// sensor space, Webots R2022 table, all_below babbling, redrawn motor
/// vector) and their bytes are zero. A file whose options are all the
/// defaults is always written as version 1, so that it has one encoding.
inline constexpr std::uint32_t kVersion1 = 1;
/// Format version 2: the options' bytes hold their codes (one u8 each) and
/// at least one of them is not the default.
inline constexpr std::uint32_t kVersion2 = 2;
/// The newest version this build reads and writes.
inline constexpr std::uint32_t kVersion = kVersion2;
/// Size of the fixed header in bytes.
inline constexpr std::uint32_t kHeaderBytes = 80;
/// Every payload section starts at a multiple of this many bytes.
inline constexpr std::uint32_t kAlign = 8;

/// Byte offsets of the header fields that describe the file itself
/// (little-endian u32). The controller's parameters follow from
/// kOffParams: each at the header byte its line of EVITE_CONTROLLER_PARAMS
/// gives (controller.hpp), a u32 or an f32, or a u8 for an option (version
/// 2; 0 in version 1); the bytes no parameter holds are reserved, zero.
enum HeaderOffset : std::uint32_t {
  kOffMagic = 0,
  kOffVersion = 8,
  kOffHeaderBytes = 12,
  kOffFileBytes = 16,
  kOffNs = 20,
  kOffNa = 24,
  kOffSensorDim = 28,
  kOffMotorDim = 32,
  kOffParams = 36,
};

constexpr std::uint64_t align_up(std::uint64_t x) { return (x + (kAlign - 1)) & ~static_cast<std::uint64_t>(kAlign - 1); }

/// Offsets of the payload sections, computed from the sizes in the header.
struct Layout {
  std::uint64_t sensor_centres;  ///< f32 [n_s][sensor_dim]
  std::uint64_t motor_centres;   ///< f32 [n_a][motor_dim]
  std::uint64_t box_lo;          ///< f32 [n_a][motor_dim]
  std::uint64_t box_hi;          ///< f32 [n_a][motor_dim]
  std::uint64_t window_sizes;    ///< u32 [n_s][n_a]
  std::uint64_t window_states;   ///< u16 [n_s][n_a][lam], oldest first, zero padded
  std::uint64_t mu_sizes;        ///< u32 [n_s]
  std::uint64_t mu_actions;      ///< u16 [n_s][mu], oldest first, zero padded
  std::uint64_t crc;             ///< u32 CRC-32 of bytes [0, crc)
  std::uint64_t file_bytes;      ///< crc + 4
};

/// The layout for the given sizes (64-bit arithmetic, no overflow for 32-bit sizes).
constexpr Layout layout(std::uint64_t n_s, std::uint64_t n_a, std::uint64_t sensor_dim, std::uint64_t motor_dim,
                        std::uint64_t lam, std::uint64_t mu) {
  Layout l{};
  std::uint64_t off = kHeaderBytes;
  l.sensor_centres = off;
  off = align_up(off + 4 * n_s * sensor_dim);
  l.motor_centres = off;
  off = align_up(off + 4 * n_a * motor_dim);
  l.box_lo = off;
  off = align_up(off + 4 * n_a * motor_dim);
  l.box_hi = off;
  off = align_up(off + 4 * n_a * motor_dim);
  l.window_sizes = off;
  off = align_up(off + 4 * n_s * n_a);
  l.window_states = off;
  off = align_up(off + 2 * n_s * n_a * lam);
  l.mu_sizes = off;
  off = align_up(off + 4 * n_s);
  l.mu_actions = off;
  off = align_up(off + 2 * n_s * mu);
  l.crc = off;
  l.file_bytes = off + 4;
  return l;
}

// little-endian loads and stores, byte by byte (any alignment, any host)
inline std::uint32_t load_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline std::uint16_t load_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline float load_f32(const std::uint8_t* p) {
  const std::uint32_t bits = load_u32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
/// A section of little-endian f32 values read as an array: s[k] is the k-th.
struct F32Section {
  const std::uint8_t* bytes;
  float operator[](std::size_t k) const { return load_f32(bytes + 4 * k); }
};
inline void store_u32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
  p[2] = static_cast<std::uint8_t>(v >> 16);
  p[3] = static_cast<std::uint8_t>(v >> 24);
}
inline void store_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void store_f32(std::uint8_t* p, float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  store_u32(p, bits);
}

/// The format version a file's header gives, or 0 when its n bytes are too few to hold one (what a refusal of
/// Status::TableBadVersion names beside the versions this build reads, kVersion1 to kVersion).
inline std::uint32_t file_version(const std::uint8_t* data, std::size_t n) {
  return data && n >= kOffVersion + 4 ? load_u32(data + kOffVersion) : 0;
}

/// CRC-32 as in IEEE 802.3 / zlib (reflected polynomial 0xEDB88320,
/// initial value and final xor 0xFFFFFFFF), four bits per table lookup.
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  constexpr std::uint32_t kNibble[16] = {
      0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
      0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu, 0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t k = 0; k < n; ++k) {
    crc ^= data[k];
    crc = (crc >> 4) ^ kNibble[crc & 0xFu];
    crc = (crc >> 4) ^ kNibble[crc & 0xFu];
  }
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace evite::ctl::table
