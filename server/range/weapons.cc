#include "server/range/weapons.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "server/range/round_sieve.h"
#include "shared/geometry/bvh.h"

namespace sortie::range {
namespace {

// A round may gain speed falling: at most g times its time of flight (79 m/s over the
// F-16 gun's 8 s), drag only slows it. This bounds its step however long it flies.
constexpr double kGravitySpeedMarginMps = 100.0;

// Fibonacci hashing: the top `bits` bits of key * 2^64/phi, which depend on every bit of
// the key (the low bits of the product would depend on the key's low bits only, and so
// on the east index alone: a column of cells would share one slot).
std::size_t CellSlot(std::int64_t key, int bits) {
  return static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> (64 - bits));
}

// The angle (rad) between two rotations: how far a point on the object at unit
// distance from its origin moves through rotation over the step.
double RotationAngle(const math::Mat3& r0, const math::Mat3& r1) {
  const double cosine = 0.5 * ((r0.transpose() * r1).trace() - 1.0);
  return std::acos(std::clamp(cosine, -1.0, 1.0));
}

}  // namespace

WeaponsPhase::WeaponsPhase(const weapons::Ballistics& ballistics, const weapons::GunType& gun, double step_s)
    : ballistics_(ballistics),
      step_s_(step_s),
      max_age_steps_(static_cast<std::uint32_t>(std::lround(gun.max_time_of_flight_s / step_s))),
      safe_age_steps_(static_cast<std::uint32_t>(std::ceil(gun.self_hit_safe_distance_m / gun.muzzle_velocity_mps / step_s))),
      max_round_step_m_((kMaxRoundSpeedMps + kGravitySpeedMarginMps) * step_s) {}

bool WeaponsPhase::AddRound(std::uint32_t round_id, std::uint32_t shooter, const math::Vec3& p, const math::Vec3& v,
                            double fraction) {
  if (!p.allFinite() || !v.allFinite() || v.squaredNorm() > kMaxRoundSpeedMps * kMaxRoundSpeedMps) return false;
  if (!(fraction > 0.0 && fraction <= 1.0)) return false;
  state_.push_back({p.x(), p.y(), p.z(), v.x(), v.y(), v.z()});
  new_fraction_.push_back(fraction);
  id_.push_back(round_id);
  shooter_.push_back(shooter);
  born_.push_back(steps_);
  return true;
}

void WeaponsPhase::Clear() {
  state_.clear();
  new_fraction_.clear();
  settled_ = 0;
  for (auto* a : {&id_, &shooter_}) a->clear();
  born_.clear();
}

void WeaponsPhase::BuildGrid(const std::vector<Hittable>& hittables) {
  candidates_.clear();
  cell_build_.clear();
  const double max_travel = max_round_step_m_;
  for (const Hittable& h : hittables) {
    if (h.model.bvh == nullptr) continue;
    Candidate c;
    c.hittable = &h;
    c.radius_m = h.model.radius_m;
    // In the object's frame a round's segment is at most its own travel plus the
    // object's translation plus the arc its rotation sweeps at the segment's distance.
    const double translation = (h.position1 - h.position0).norm();
    const double rotation = RotationAngle(h.rotation0, h.rotation1) * (c.radius_m + max_travel);
    c.reach_m = c.radius_m + max_travel + translation + rotation;
    const auto index = static_cast<std::uint32_t>(candidates_.size());
    candidates_.push_back(c);
    const std::int64_t n0 = CellIndex(h.position1.x() - c.reach_m), n1 = CellIndex(h.position1.x() + c.reach_m);
    const std::int64_t e0 = CellIndex(h.position1.y() - c.reach_m), e1 = CellIndex(h.position1.y() + c.reach_m);
    for (std::int64_t n = n0; n <= n1; ++n)
      for (std::int64_t e = e0; e <= e1; ++e) cell_build_.emplace_back(CellKey(n, e), index);
  }
  std::sort(cell_build_.begin(), cell_build_.end());
  // The occupancy filter: one bit per cell, cells 32 km apart sharing a bit.
  occupied_.assign(kFilterWords, 0);
  for (const auto& [key, candidate] : cell_build_) {
    const std::size_t bit = FilterBit(key);
    occupied_[bit >> 6] |= std::uint64_t{1} << (bit & 63);
  }
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < cell_build_.size(); ++i)
    if (i == 0 || cell_build_[i].first != cell_build_[i - 1].first) ++distinct;
  // At most half full, so a probe sequence is short.
  const std::size_t size = std::bit_ceil(std::max<std::size_t>(16, 2 * distinct));
  cell_bits_ = std::countr_zero(size);
  cells_.assign(size, Cell{});
  cell_members_.resize(cell_build_.size());
  for (std::size_t i = 0; i < cell_build_.size();) {
    const std::int64_t key = cell_build_[i].first;
    std::size_t slot = CellSlot(key, cell_bits_);
    while (cells_[slot].count != 0) slot = (slot + 1) & (size - 1);
    Cell& cell = cells_[slot];
    cell.key = key;
    cell.first = static_cast<std::uint32_t>(i);
    for (; i < cell_build_.size() && cell_build_[i].first == key; ++i) {
      cell_members_[i] = cell_build_[i].second;
      ++cell.count;
    }
  }
}

const WeaponsPhase::Cell* WeaponsPhase::FindCell(std::int64_t key) const {
  // Most rounds are in an empty cell: one bit in an L1-resident filter says so without
  // touching the table.
  const std::size_t bit = FilterBit(key);
  if ((occupied_[bit >> 6] & (std::uint64_t{1} << (bit & 63))) == 0) return nullptr;
  const std::size_t mask = cells_.size() - 1;
  for (std::size_t slot = CellSlot(key, cell_bits_);; slot = (slot + 1) & mask) {
    const Cell& cell = cells_[slot];
    if (cell.count == 0) return nullptr;
    if (cell.key == key) return &cell;
  }
}

// Inlined into Step's loop over the sieved rounds.
[[gnu::always_inline]] inline void WeaponsPhase::Collide(std::size_t i, double fraction,
                                                         const environment::Terrain& terrain, WeaponsStepResult& out) {
  // The earliest thing along the segment from state_[i] to next_[i] wins; a round the
  // sieve passed for its age alone, in an empty cell above the ground, only expires.
  // Steps flown, this one included (read, not written: one stream less per round).
  const std::uint32_t age = static_cast<std::uint32_t>(steps_ - born_[i]);
  const weapons::Ballistics::RoundState& from = state_[i];
  const weapons::Ballistics::RoundState& to = next_[i];
  const double z1 = to.z;
  const std::int64_t north = CellIndex(to.x), east = CellIndex(to.y);
  const Cell* cell = FindCell(CellKey(north, east));
  const math::Vec3 p0(from.x, from.y, from.z);
  const math::Vec3 p1(to.x, to.y, z1);
  // The ground: only a step that ends below the highest ground of its cell can meet it
  // (most rounds here are near a target and above the ground: the cell's ceiling spares
  // them the terrain query), and it meets it if it ends under the ground there (a step
  // is about a metre, far shorter than the terrain's grid spacing, so a step cannot
  // pass through a crest and out again with both ends above it by more than the
  // crest's curvature over a metre).
  double best_t = 2.0;
  const double ceiling_down_m = ground_.DownAt(north, east);
  if (z1 >= ceiling_down_m && -z1 <= terrain.HeightAt(to.x, to.y)) best_t = terrain.SegmentHit(p0, p1).value_or(1.0);
  if (cell == nullptr && best_t > 1.0) {
    if (age >= max_age_steps_) {
      out.expired.push_back({id_[i], shooter_[i]});
      retired_.push_back(static_cast<std::uint32_t>(i));
    }
    return;
  }

  // The earliest thing along the segment: t in [0, 1], the ground first.
  const Candidate* best = nullptr;
  math::Vec3 best_local = math::Vec3::Zero();

  for (std::uint32_t k = cell ? cell->first : 0, end = cell ? cell->first + cell->count : 0; k < end; ++k) {
    const Candidate& c = candidates_[cell_members_[k]];
    const Hittable& h = *c.hittable;
    if (h.entity == shooter_[i] && age <= safe_age_steps_) continue;
    const math::Vec3 from_end = p1 - h.position1;
    if (from_end.squaredNorm() > c.reach_m * c.reach_m) continue;
    // The segment in the object's frame: its start at the object's pose when the
    // round's step began (a new round starts part-way through the step).
    // (Its rotation is taken at the step's start: the difference over a part of a
    // millisecond is far below a millimetre at an aircraft's rates.)
    const math::Vec3 start_position = h.position1 + fraction * (h.position0 - h.position1);
    const math::Vec3 l0 = h.rotation0.transpose() * (p0 - start_position);
    const math::Vec3 l1 = h.rotation1.transpose() * from_end;
    // A mesh inside its bounding sphere can only be met if the segment reaches the sphere.
    if (l1.norm() > c.radius_m + (l1 - l0).norm()) continue;
    if (const auto hit = h.model.bvh->FirstHit(l0, l1); hit && hit->t < best_t) {
      best_t = hit->t;
      best = &c;
      best_local = hit->point;
    }
  }

  if (best_t <= 1.0) {
    const math::Vec3 v0(from.vx, from.vy, from.vz), v1(to.vx, to.vy, to.vz);
    const math::Vec3 point = p0 + best_t * (p1 - p0);
    const math::Vec3 velocity = v0 + best_t * (v1 - v0);
    if (best != nullptr)
      out.hits.push_back({id_[i], shooter_[i], best->hittable->entity, best_local, point, velocity});
    else
      out.impacts.push_back({id_[i], shooter_[i], point, velocity});
    retired_.push_back(static_cast<std::uint32_t>(i));
  } else if (age >= max_age_steps_) {
    out.expired.push_back({id_[i], shooter_[i]});
    retired_.push_back(static_cast<std::uint32_t>(i));
  }
}

void WeaponsPhase::Step(const std::vector<Hittable>& hittables, const environment::Terrain& terrain,
                        WeaponsStepResult& out) {
  out.Clear();
  ++steps_;
  BuildGrid(hittables);
  const std::size_t n = state_.size();

  // Pass 1, flight: every round one step (the part of it a new round flies), into the
  // end-of-step records. A tight loop with no branches on the data, four rounds per
  // instruction with AVX2 (Ballistics::StepMany: bit-identical to Step); each pass
  // below is one too, and together they run well ahead of one loop doing everything.
  next_.resize(n);
  // Rounds that have flown before take whole steps; only the new ones, at the end,
  // fly a part of this one.
  const std::size_t settled = settled_;
  ballistics_.StepMany(state_.data(), next_.data(), nullptr, step_s_, settled);
  ballistics_.StepMany(state_.data() + settled, next_.data() + settled, new_fraction_.data(), step_s_, n - settled);

  // Pass 2, the sieve: the few rounds whose step could end something (round_sieve.h);
  // for the ground, those below the highest point of the ground in their cell.
  if (ground_of_ != &terrain || ground_checksum_ != terrain.Checksum()) {
    ground_ = CeilingOf(terrain);
    ground_of_ = &terrain;
    ground_checksum_ = terrain.Checksum();
  }
  SieveQuery sieve;
  sieve.end = next_.data();
  sieve.born = born_.data();
  sieve.count = n;
  sieve.occupied = occupied_.data();
  sieve.ground = &ground_;
  sieve.expired_if_born_by = steps_ >= max_age_steps_ ? static_cast<std::int64_t>(steps_ - max_age_steps_) : -1;
  SieveRounds(sieve, attention_);

  // Pass 3, collision: those rounds' segments against the ground and whatever their
  // cells hold. Results come in round order.
  retired_.clear();
  for (const std::uint32_t i : attention_)
    Collide(i, i < settled ? 1.0 : new_fraction_[i - settled], terrain, out);

  // Pass 4: the end of the step becomes the state; retired rounds leave.
  state_.swap(next_);
  RemoveRetired();
  new_fraction_.clear();
  settled_ = state_.size();
}

void WeaponsPhase::RemoveRetired() {
  // Each is replaced by the last round, highest index first so that a moved round is
  // never one still to be removed: O(retired), and the same calls give the same order.
  for (auto it = retired_.rbegin(); it != retired_.rend(); ++it) {
    const std::size_t i = *it, last = state_.size() - 1;
    state_[i] = state_[last];
    state_.pop_back();
    for (auto* a : {&id_, &shooter_}) {
      (*a)[i] = (*a)[last];
      a->pop_back();
    }
    born_[i] = born_[last];
    born_.pop_back();
  }
}

}  // namespace sortie::range
