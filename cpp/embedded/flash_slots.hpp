// Where the firmware finds its table files: two slots in flash beside the
// program, as a robot keeps them after an upload (slot A is read at boot,
// slot B by the "load" command). The linker scripts reserve the same
// addresses (epuck2.ld, netduinoplus2.ld); the firmware checks that they agree.
#pragma once

#include <cstdint>

namespace evite::embedded {

/// STM32F407 flash sectors 5-7 (3 x 128 KB): the table read at boot.
inline constexpr std::uint32_t kTableSlotA = 0x08020000u;
/// Sectors 8-10 (3 x 128 KB): an update, read on request.
inline constexpr std::uint32_t kTableSlotB = 0x08080000u;
/// Bytes of each slot.
inline constexpr std::uint32_t kTableSlotBytes = 384u * 1024u;

}  // namespace evite::embedded
