// CollisionWorld's construction: pieces from the scenario's obstacles, their chunks, the BVH over
// them (and FCL's manager), with the deadline read throughout (docs/collision.md).
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include "collision_world_impl.hpp"
#include "mortonplan/core/error.hpp"

namespace mortonplan {

std::vector<std::vector<std::size_t>> CollisionWorld::Impl::reserve_for(const Scenario& scenario,
                                                                        const Deadline& deadline) {
  // Room for every piece at once: growing the vector by doubling copies it into fresh memory in one
  // go, tens of milliseconds of page faults at 1e6 pieces, which no deadline check can interrupt.
  // The same for the primitives and their vertices. An occupancy set's runs of equal sets (below)
  // are found here once: the steps where a new set begins, per obstacle.
  std::size_t piece_total = 0, prim_total = 0, vert_total = 0, sets_seen = 0;
  const auto count_set = [&](const ShapeSet& set) {
    for (const Shape& sh : set) {
      ++prim_total;
      if (const auto* p = std::get_if<Polygon>(&sh)) vert_total += p->vertices.size();
      if (std::holds_alternative<Rectangle>(sh)) vert_total += 4;
    }
  };
  std::vector<std::vector<std::size_t>> run_starts(scenario.obstacles.size());
  for (std::size_t k = 0; k < scenario.obstacles.size(); ++k) {
    const Obstacle& o = scenario.obstacles[k];
    if ((++sets_seen & 4095u) == 0) deadline.check("the collision world build");
    if (o.motion != ObstacleMotion::OccupancySet) {
      piece_total += o.motion == ObstacleMotion::Static ? 1 : std::max<std::size_t>(o.poses.size(), 2) - 1;
      count_set(o.shape);
      continue;
    }
    for (std::size_t i = 0; i < o.occupancies.size(); ++i) {
      if ((++sets_seen & 4095u) == 0) deadline.check("the collision world build");
      if (i > 0 && o.occupancies[i] == o.occupancies[i - 1]) continue;
      run_starts[k].push_back(i);
      count_set(o.occupancies[i]);
    }
    piece_total += 2 * run_starts[k].size();  // a run and a change of set per new set, at most
  }
  pieces.reserve(piece_total);
  prims.reserve(prim_total);
  verts.reserve(vert_total);
  return run_starts;
}

void CollisionWorld::Impl::add_obstacle(const Obstacle& o, const std::vector<std::size_t>& run_starts,
                                        const Deadline& deadline) {
  // A piece costs about 0.3 us to build (measured: 1e5 pieces of ten 10 000-step trajectories in
  // 30 ms), so a check every 1024 pieces is about 0.3 ms apart and costs nothing measurable.
  const auto piece_done = [&] {
    if ((pieces.size() & 1023u) == 0) deadline.check("the collision world build");
  };
  Piece pc{};
  pc.id = o.id;
  switch (o.motion) {
    case ObstacleMotion::Static: {
      std::tie(pc.a0, pc.a1) = add_set(o.shape);
      pc.b0 = pc.b1 = pc.a1;
      pc.t0 = -kInf;
      pc.t1 = kInf;
      pc.tref = 0.0;
      pc.p0 = o.static_pose.position;
      pc.th0 = o.static_pose.orientation;
      finish_piece(pc);
      piece_done();
      break;
    }
    case ObstacleMotion::Trajectory: {
      if (o.poses.empty()) break;
      std::tie(pc.a0, pc.a1) = add_set(o.shape);
      pc.b0 = pc.b1 = pc.a1;
      const std::size_t n = o.poses.size();
      for (std::size_t i = 0; i + 1 < std::max<std::size_t>(n, 2); ++i) {
        const Pose& p = o.poses[i];
        const Pose& q = o.poses[std::min(i + 1, n - 1)];
        pc.t0 = pc.tref = static_cast<double>(o.first_step) + static_cast<double>(i);
        pc.t1 = n == 1 ? pc.t0 : pc.t0 + 1.0;
        pc.p0 = p.position;
        pc.dp = q.position - p.position;
        pc.th0 = p.orientation;
        pc.w = n == 1 ? 0.0 : wrap_angle(q.orientation - p.orientation);
        finish_piece(pc);
        piece_done();
      }
      break;
    }
    case ObstacleMotion::OccupancySet: {
      const std::size_t n = o.occupancies.size();
      if (n == 0) break;
      // Over [k, k+1] the obstacle occupies the union of its step-k and step-(k+1) sets. A run of
      // equal sets i..j (an interval occupancy, which the reader expands into one copy per step:
      // millions of them) is that one set over [i, j], exactly, so it is one piece; a change of set
      // is a piece over [j, j+1] holding both.
      pc.th0 = 0.0;
      const double first = static_cast<double>(o.first_step);
      auto put = [&](std::size_t from, std::size_t to, std::pair<std::uint32_t, std::uint32_t> a,
                     std::pair<std::uint32_t, std::uint32_t> b) {
        pc.t0 = pc.tref = first + static_cast<double>(from);
        pc.t1 = first + static_cast<double>(to);
        std::tie(pc.a0, pc.a1) = a;
        std::tie(pc.b0, pc.b1) = b;
        finish_piece(pc);
        piece_done();
      };
      const std::vector<std::size_t>& starts = run_starts;
      std::pair<std::uint32_t, std::uint32_t> current = add_set(o.occupancies[0]);
      if (n == 1) put(0, 0, current, {current.second, current.second});
      for (std::size_t r = 0; r < starts.size(); ++r) {
        const std::size_t i = starts[r], j = r + 1 < starts.size() ? starts[r + 1] - 1 : n - 1;  // the run i..j
        if (j > i) put(i, j, current, {current.second, current.second});
        if (j + 1 < n) {
          const auto next = add_set(o.occupancies[j + 1]);
          put(j, j + 1, current, next);
          current = next;
        }
      }
      break;
    }
  }
}

void CollisionWorld::Impl::index_pieces(CollisionBackend backend, const Deadline& deadline) {
  // Chunks in creation order (each obstacle's pieces are consecutive and in time order).
  std::vector<Aabb3> boxes;
  std::vector<std::uint32_t> first;
  for (std::uint32_t i = 0; i < pieces.size(); ++i) {
    if ((i & 4095u) == 4095u) deadline.check("the collision world build");
    if (first.empty() || i - first.back() == kChunkPieces || pieces[i].id != pieces[i - 1].id) {
      first.push_back(i);
      boxes.emplace_back();
    }
    boxes.back().expand(pieces[i].box);
  }
  first.push_back(static_cast<std::uint32_t>(pieces.size()));
  bvh = detail::Bvh(boxes, 1, &deadline);
  std::vector<Piece> sorted;
  sorted.reserve(pieces.size());
  chunk_first.reserve(first.size());
  for (std::uint32_t c : bvh.order()) {
    if ((chunk_first.size() & 1023u) == 1023u) deadline.check("the collision world build");  // 4096 pieces
    chunk_first.push_back(static_cast<std::uint32_t>(sorted.size()));
    for (std::uint32_t i = first[c]; i < first[c + 1]; ++i) sorted.push_back(pieces[i]);
  }
  chunk_first.push_back(static_cast<std::uint32_t>(sorted.size()));
  pieces = std::move(sorted);
  if (backend == CollisionBackend::Fcl) {
    boxes.clear();
    for (const Piece& pc : pieces) boxes.push_back(pc.box);
    fcl = detail::FclBroadPhase(boxes, deadline);  // checks the deadline, predicts FCL's uninterruptible part
    deadline.check("the collision world build");
  }
}

CollisionWorld::CollisionWorld(const Scenario& scenario, double radius, CollisionBackend backend,
                               const Deadline& deadline)
    : impl_(std::make_unique<Impl>()) {
  if (!(radius >= 0.0) || !std::isfinite(radius))
    throw InputError("collision world: vehicle radius " + std::to_string(radius) + ": expected a finite value >= 0");
  Impl& m = *impl_;
  m.radius = radius;
  m.rr = radius + kContactEps;
  m.backend = backend;
  const std::vector<std::vector<std::size_t>> runs = m.reserve_for(scenario, deadline);
  for (std::size_t k = 0; k < scenario.obstacles.size(); ++k) m.add_obstacle(scenario.obstacles[k], runs[k], deadline);
  m.index_pieces(backend, deadline);
}

CollisionWorld::~CollisionWorld() = default;

}  // namespace mortonplan
