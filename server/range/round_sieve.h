// The weapons phase's first cut: of all rounds in flight, the few whose step this tick
// could end something. A round needs a closer look when its step ends in a horizontal
// cell some target may reach (an occupancy filter of one bit per cell says so), at or
// below the highest ground of its cell, or when it has flown its maximum time. Everything else, nearly
// every round of a stream far from the targets, costs only this sieve.
//
// The cells and the filter are defined here, for the broad phase that fills the filter
// (WeaponsPhase) and the sieve that reads it. Two kernels, equal by construction and by
// test: a portable one and, where the processor has it, AVX2 four rounds at a time.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shared/weapons/ballistics.h"

namespace sortie::range {
struct GroundCeiling;
}

namespace sortie::range {

// Wide enough that a target's reach (a few metres to tens of metres) touches one to
// four cells, small enough that a round in a stream far from every target finds its
// cell empty.
inline constexpr double kCellSizeM = 128.0;
inline constexpr double kPerCell = 1.0 / kCellSizeM;
// Cell coordinates are clamped to this (a round 137,000 km away shares a cell with
// others that far: harmless, and the integer conversions stay defined, in 32 bits for
// the AVX2 kernel).
inline constexpr double kMaxCellIndex = 1 << 30;

// The cell (floor of metres / kCellSizeM) a coordinate lies in.
inline std::int64_t CellIndex(double metres) {
  // floor() by truncation and a correction: the baseline x86-64 target has no rounding
  // instruction, and a libm call per coordinate per round costs more than the rest of
  // the look-up. (NaN cannot reach here: rounds are finite when added and stay so.)
  const double cells = std::clamp(metres * kPerCell, -kMaxCellIndex, kMaxCellIndex);
  const auto truncated = static_cast<std::int64_t>(cells);
  return truncated - (static_cast<double>(truncated) > cells ? 1 : 0);
}

inline std::int64_t CellKey(std::int64_t north, std::int64_t east) {
  return static_cast<std::int64_t>((static_cast<std::uint64_t>(north) << 32) ^
                                   (static_cast<std::uint64_t>(east) & 0xffffffffu));
}

// The occupancy filter: 2^16 bits (8 KB, in L1), indexed by the low 8 bits of the north
// and east cell indices (cells 32 km apart share a bit).
inline constexpr std::size_t kFilterWords = (1u << 16) / 64;

inline std::size_t FilterBit(std::int64_t key) {
  const auto k = static_cast<std::uint64_t>(key);
  return static_cast<std::size_t>(((k >> 32) & 0xffu) << 8 | (k & 0xffu));
}

// What the sieve asks of each round.
struct SieveQuery {
  const weapons::Ballistics::RoundState* end = nullptr;  // each round's state at the step's end
  const std::uint64_t* born = nullptr;                   // the step count each was added at
  std::size_t count = 0;
  const std::uint64_t* occupied = nullptr;  // kFilterWords words
  // The ground's highest point per cell (ground_ceiling.h): a round at or below its
  // cell's ceiling needs a look.
  const GroundCeiling* ground = nullptr;
  // A round born at or before this has flown its maximum time (-1: none has).
  std::int64_t expired_if_born_by = -1;
};

enum class SieveKernel { kPortable, kAvx2 };

// Whether this processor can run `kernel`.
bool SieveKernelAvailable(SieveKernel kernel);

// Appends the indices, ascending, of the rounds that need a closer look to `out` (which
// it clears first), with the fastest available kernel or the one named (pre: available).
void SieveRounds(const SieveQuery& query, std::vector<std::uint32_t>& out);
void SieveRounds(const SieveQuery& query, std::vector<std::uint32_t>& out, SieveKernel kernel);

}  // namespace sortie::range
