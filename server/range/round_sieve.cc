#include "server/range/round_sieve.h"

#include "server/range/ground_ceiling.h"

namespace sortie::range {

#if SORTIE_BALLISTICS_AVX2
// round_sieve_avx2.cc: the rounds [0, 4 * quads) four at a time.
void SieveQuadsAvx2(const SieveQuery& query, std::size_t quads, std::vector<std::uint32_t>& out);
#endif

namespace {

// kGrid false: a ceiling of one cell (flat terrain).
template <bool kGrid>
bool NeedsLook(const SieveQuery& q, std::size_t i) {
  const weapons::Ballistics::RoundState& r = q.end[i];
  const std::int64_t north = CellIndex(r.x), east = CellIndex(r.y);
  const std::size_t bit = FilterBit(CellKey(north, east));
  return (q.occupied[bit >> 6] >> (bit & 63) & 1u) != 0 ||
         r.z >= static_cast<double>(kGrid ? q.ground->DownAt(north, east) : q.ground->down_m[0]) ||
         static_cast<std::int64_t>(q.born[i]) <= q.expired_if_born_by;
}

void SievePortable(const SieveQuery& query, std::size_t first, std::vector<std::uint32_t>& out) {
  const bool grid = query.ground->down_m.size() > 1;
  for (std::size_t i = first; i < query.count; ++i)
    if (grid ? NeedsLook<true>(query, i) : NeedsLook<false>(query, i)) out.push_back(static_cast<std::uint32_t>(i));
}

}  // namespace

bool SieveKernelAvailable(SieveKernel kernel) {
  switch (kernel) {
    case SieveKernel::kPortable:
      return true;
    case SieveKernel::kAvx2:
#if SORTIE_BALLISTICS_AVX2
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

void SieveRounds(const SieveQuery& query, std::vector<std::uint32_t>& out) {
  static const SieveKernel fastest =
      SieveKernelAvailable(SieveKernel::kAvx2) ? SieveKernel::kAvx2 : SieveKernel::kPortable;
  SieveRounds(query, out, fastest);
}

void SieveRounds(const SieveQuery& query, std::vector<std::uint32_t>& out, SieveKernel kernel) {
  out.clear();
  std::size_t first = 0;
#if SORTIE_BALLISTICS_AVX2
  if (kernel == SieveKernel::kAvx2) {
    SieveQuadsAvx2(query, query.count / 4, out);
    first = query.count / 4 * 4;
  }
#else
  (void)kernel;
#endif
  SievePortable(query, first, out);
}

}  // namespace sortie::range
