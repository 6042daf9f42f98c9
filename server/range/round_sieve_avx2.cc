// The round sieve four rounds at a time, for processors with AVX2 (chosen at run time).
// The same test as the portable kernel lane by lane: the cell is floor(metres /
// kCellSizeM) clamped (exact as a 32-bit integer), the filter bit its low 8 bits north
// and east, the ground ceiling the cell clamped onto the ceiling's grid, the age
// compared as there.
#include "server/range/round_sieve.h"

#if SORTIE_BALLISTICS_AVX2
#include <bit>

#include <immintrin.h>

#include "server/range/ground_ceiling.h"

namespace sortie::range {
namespace {

// Four coordinates' cell indices (no lambda: it would not inherit the target).
[[gnu::target("avx2"), gnu::always_inline]] inline __m128i CellIndex4(__m256d metres, __m256d per_cell, __m256d lowest,
                                                                      __m256d highest) {
  const __m256d cells = _mm256_min_pd(_mm256_max_pd(_mm256_mul_pd(metres, per_cell), lowest), highest);
  return _mm256_cvttpd_epi32(_mm256_floor_pd(cells));
}

// Cell indices relative to `first`, clamped to [0, last].
[[gnu::target("avx2"), gnu::always_inline]] inline __m128i OnGrid(__m128i cell, __m128i first, __m128i last) {
  return _mm_min_epi32(_mm_max_epi32(_mm_sub_epi32(cell, first), _mm_setzero_si128()), last);
}

// kGrid false: a ceiling of one cell (flat terrain), compared without the gather.
template <bool kGrid>
[[gnu::target("avx2")]] void SieveQuads(const SieveQuery& q, std::size_t quads, std::vector<std::uint32_t>& out) {
  const __m256d per_cell = _mm256_set1_pd(kPerCell);
  const __m256d lowest = _mm256_set1_pd(-kMaxCellIndex), highest = _mm256_set1_pd(kMaxCellIndex);
  const GroundCeiling& ground = *q.ground;
  const __m128i north0 = _mm_set1_epi32(ground.north0), east0 = _mm_set1_epi32(ground.east0);
  const __m128i last_row = _mm_set1_epi32(ground.rows - 1), last_col = _mm_set1_epi32(ground.cols - 1);
  const __m128i cols = _mm_set1_epi32(ground.cols);
  const float* ceiling = ground.down_m.data();
  const __m128i low_byte = _mm_set1_epi32(0xff), low_six = _mm_set1_epi32(63);
  const __m256i one = _mm256_set1_epi64x(1), born_limit = _mm256_set1_epi64x(q.expired_if_born_by);
  const auto* words = reinterpret_cast<const long long*>(q.occupied);
  for (std::size_t quad = 0; quad < quads; ++quad) {
    const weapons::Ballistics::RoundState* r = q.end + 4 * quad;
    const __m256d x = _mm256_set_pd(r[3].x, r[2].x, r[1].x, r[0].x);
    const __m256d y = _mm256_set_pd(r[3].y, r[2].y, r[1].y, r[0].y);
    const __m256d z = _mm256_set_pd(r[3].z, r[2].z, r[1].z, r[0].z);
    const __m128i north = CellIndex4(x, per_cell, lowest, highest), east = CellIndex4(y, per_cell, lowest, highest);
    const __m128i bit = _mm_or_si128(_mm_slli_epi32(_mm_and_si128(north, low_byte), 8),
                                     _mm_and_si128(east, low_byte));
    const __m256i word = _mm256_i32gather_epi64(words, _mm_srli_epi32(bit, 6), 8);
    const __m256i set = _mm256_and_si256(_mm256_srlv_epi64(word, _mm256_cvtepi32_epi64(_mm_and_si128(bit, low_six))), one);
    const int in_occupied_cell = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpeq_epi64(set, one)));
    __m256d ground_down = _mm256_set1_pd(static_cast<double>(ceiling[0]));
    if constexpr (kGrid) {
      const __m128i cell =
          _mm_add_epi32(_mm_mullo_epi32(OnGrid(north, north0, last_row), cols), OnGrid(east, east0, last_col));
      ground_down = _mm256_cvtps_pd(_mm_i32gather_ps(ceiling, cell, 4));
    }
    const int at_ground = _mm256_movemask_pd(_mm256_cmp_pd(z, ground_down, _CMP_GE_OQ));
    const __m256i born = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q.born + 4 * quad));
    const int expired = ~_mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(born, born_limit))) & 0xf;
    for (auto mask = static_cast<unsigned>(in_occupied_cell | at_ground | expired); mask != 0; mask &= mask - 1)
      out.push_back(static_cast<std::uint32_t>(4 * quad + static_cast<std::size_t>(std::countr_zero(mask))));
  }
}

}  // namespace

[[gnu::target("avx2")]] void SieveQuadsAvx2(const SieveQuery& q, std::size_t quads, std::vector<std::uint32_t>& out) {
  if (q.ground->down_m.size() == 1)
    SieveQuads<false>(q, quads, out);
  else
    SieveQuads<true>(q, quads, out);
}

}  // namespace sortie::range

#endif  // SORTIE_BALLISTICS_AVX2
