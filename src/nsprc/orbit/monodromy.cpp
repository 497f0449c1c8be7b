#include "nsprc/orbit/monodromy.h"

#include <stdexcept>

#include "nsprc/model/active_field.h"
#include "nsprc/sim/linear_flow.h"
#include "nsprc/sim/saltation.h"

namespace nsprc {

Matrix Monodromy(const HybridModel& model, const Trajectory& trajectory, const Accuracy& accuracy) {
  const int n = model.num_states();
  ActiveField active(model);
  LinearFlow flow(n, n, accuracy, [&active](const DiscreteState& d, const double* x, double* a) {
    active.Jacobian(d, x, a);
  });
  Matrix u = Matrix::Identity(n, n);
  const auto& segments = trajectory.segments;
  for (size_t s = 0; s < segments.size(); ++s) {
    if (!flow.Integrate(trajectory, static_cast<int>(s), segments[s].t_begin, segments[s].t_end,
                        u)) {
      throw std::runtime_error("monodromy: " + flow.message());
    }
    const size_t end_event =
        s + 1 < segments.size() ? segments[s + 1].first_event : trajectory.events.size();
    for (size_t e = segments[s].first_event; e < end_event; ++e) {
      u = SaltationMatrix(trajectory.events[e]) * u;
    }
  }
  return u;
}

}  // namespace nsprc
