#include "nsprc/orbit/cycle_clearances.h"

#include <algorithm>
#include <cmath>

#include "nsprc/sim/state_error.h"

namespace nsprc {
namespace {

// |g| / |grad g| and its threshold (see Clearance) for surface or wall `index` at x.
struct Distance {
  double distance = INFINITY;
  double threshold = 0.0;
  double beyond = 0.0;  // how far on the other side of the surface than the segment's, or of the wall
};

class ClearanceFinder {
 public:
  ClearanceFinder(const HybridModel& model, const Accuracy& accuracy, const Trajectory& trajectory)
      : model_(model),
        accuracy_(accuracy),
        atol_(StateAbsoluteTolerances(model.spec(), accuracy)),
        trajectory_(trajectory),
        x_(model.num_states()),
        grad_(model.num_states()) {}

  // The smallest distance over the period: each dense-output piece sampled at five points, the
  // best one refined by golden-section search over it and its neighbours in the segment.
  Clearance Find(Clearance::Kind kind, int index) {
    Clearance best;
    best.kind = kind;
    best.index = index;
    best.distance = INFINITY;
    int best_segment = -1, best_piece = -1;
    const DenseOutput& dense = trajectory_.dense;
    for (size_t s = 0; s < trajectory_.segments.size(); ++s) {
      const Segment& seg = trajectory_.segments[s];
      for (int p = seg.first_piece; p < seg.end_piece; ++p) {
        for (int k = 0; k <= 4; ++k) {
          const double t = dense.t_begin(p) + (dense.t_end(p) - dense.t_begin(p)) * k / 4;
          const Distance at = At(kind, index, seg, p, t);
          best.beyond = std::max(best.beyond, at.beyond);
          const double d = at.distance;
          if (d < best.distance) {
            best.distance = d;
            best.t = t;
            best_segment = static_cast<int>(s);
            best_piece = p;
          }
        }
      }
    }
    if (best_segment < 0) return best;
    const Segment& seg = trajectory_.segments[best_segment];
    double a = dense.t_begin(std::max(best_piece - 1, seg.first_piece));
    double b = dense.t_end(std::min(best_piece + 1, seg.end_piece - 1));
    const double ratio = (std::sqrt(5.0) - 1) / 2;
    auto f = [&](double t) {
      return At(kind, index, seg, dense.FindPiece(t, seg.first_piece, seg.end_piece), t).distance;
    };
    double c = b - ratio * (b - a), d = a + ratio * (b - a);
    double fc = f(c), fd = f(d);
    for (int i = 0; i < 100 && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++i) {
      if (fc < fd) {
        b = d, d = c, fd = fc;
        c = b - ratio * (b - a), fc = f(c);
      } else {
        a = c, c = d, fc = fd;
        d = a + ratio * (b - a), fd = f(d);
      }
    }
    const double t = fc < fd ? c : d;
    if (std::min(fc, fd) < best.distance) {
      best.distance = std::min(fc, fd);
      best.t = t;
    }
    const int piece = dense.FindPiece(best.t, seg.first_piece, seg.end_piece);
    best.threshold = At(kind, index, seg, piece, best.t).threshold;
    return best;
  }

 private:
  Distance At(Clearance::Kind kind, int index, const Segment& seg, int piece, double t) {
    trajectory_.dense.Evaluate(piece, t, x_.data());
    double g = 0;
    if (kind == Clearance::Kind::kSurface) {
      g = model_.Surface(index, seg.discrete, x_.data());
      model_.SurfaceGradient(index, seg.discrete, x_.data(), grad_.data());
    } else {
      g = model_.Wall(index, seg.discrete, x_.data());
      model_.WallGradient(index, seg.discrete, x_.data(), grad_.data());
    }
    const double norm = grad_.norm();
    Distance out;
    if (!(norm > 0)) return out;
    out.distance = std::abs(g) / norm;
    const double side = kind == Clearance::Kind::kSurface ? seg.discrete.side[index] : 1.0;
    out.beyond = std::max(-side * g / norm, 0.0);
    double uncertainty = 0;
    for (int i = 0; i < x_.size(); ++i) {
      uncertainty += std::abs(grad_[i]) * (accuracy_.rtol * std::abs(x_[i]) + atol_[i]);
    }
    out.threshold = accuracy_.GrazingMargin() * uncertainty / norm;
    return out;
  }

  const HybridModel& model_;
  const Accuracy& accuracy_;
  const std::vector<double> atol_;
  const Trajectory& trajectory_;
  Vector x_, grad_;
};

}  // namespace

std::vector<Clearance> FindClearances(const HybridModel& model, const Accuracy& accuracy,
                                      const Trajectory& trajectory) {
  std::vector<bool> surface_met(model.num_surfaces(), false), wall_met(model.num_walls(), false);
  const std::vector<double> tolerances = StateAbsoluteTolerances(model.spec(), accuracy);
  const Vector atol = Eigen::Map<const Vector>(tolerances.data(), model.num_states());
  Vector grad(model.num_states());
  for (const Event& e : trajectory.events) {
    (e.AtSurface() ? surface_met : wall_met)[e.index] = true;
    if (!e.IsReset()) continue;
    // A reset that puts the state on a surface it then leaves (its image on the surface, the
    // field across it): met there, as at a crossing, not grazed.
    for (int k = 0; k < model.num_surfaces(); ++k) {
      model.SurfaceGradient(k, e.after, e.x.data(), grad.data());
      const double uncertainty = ErrorAcross(grad, e.x, accuracy.rtol, atol);
      const double g = model.Surface(k, e.after, e.x.data());
      if (std::abs(g) <= accuracy.GrazingMargin() * uncertainty &&
          std::abs(grad.dot(e.field_after)) > accuracy.GrazingMargin() * uncertainty) {
        surface_met[k] = true;
      }
    }
  }
  for (const Segment& seg : trajectory.segments) {
    for (int j = 0; j < model.num_walls(); ++j) {
      if (seg.discrete.Sliding(j)) wall_met[j] = true;
    }
  }
  ClearanceFinder finder(model, accuracy, trajectory);
  std::vector<Clearance> out;
  for (int k = 0; k < model.num_surfaces(); ++k) {
    if (!surface_met[k]) out.push_back(finder.Find(Clearance::Kind::kSurface, k));
  }
  for (int j = 0; j < model.num_walls(); ++j) {
    if (!wall_met[j]) out.push_back(finder.Find(Clearance::Kind::kWall, j));
  }
  return out;
}

}  // namespace nsprc
