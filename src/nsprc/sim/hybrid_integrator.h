#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "nsprc/model/active_field.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

class CvodeSolver;

// Event-driven integration of a hybrid model: each segment runs on CVODES with the discrete state
// frozen; every sign change of a switching surface, wall contact or liftoff function is located,
// resolved (sides flipped, sliding started or ended, the state projected onto a wall) and logged,
// and the integrator restarts. Callers drive it event by event with Advance().
// Whether a state perturbed off a reference on `side` of a surface stays on it: its g has that
// side's sign, or the reference's g has the other sign (rounding's) and the state is no further
// from the surface than the reference.
inline bool KeepsReferenceSide(int side, double g, double g_reference) {
  if ((g >= 0 ? 1 : -1) == side) return true;
  return (g_reference >= 0 ? 1 : -1) != side && std::abs(g) <= std::abs(g_reference);
}

class HybridIntegrator {
 public:
  enum class Progress { kEvent, kReached, kFailed };

  HybridIntegrator(const HybridModel& model, const SimulationOptions& options);
  ~HybridIntegrator();
  HybridIntegrator(const HybridIntegrator&) = delete;
  HybridIntegrator& operator=(const HybridIntegrator&) = delete;

  // Starts at (t0, x0) with the discrete state derived from x0: sides from the signs of g (a start
  // exactly on a surface takes the side the field moves into), sliding where x0 is on a wall and
  // pushed into it. `horizon` scales the chattering window. Throws InputError for a bad x0.
  void Start(double t0, const Vector& x0, double horizon);
  // Starts in a given discrete state (e.g. continuing a stored cycle).
  void Start(double t0, const Vector& x0, const DiscreteState& discrete, double horizon);
  // Starts at x0, a state perturbed off `reference` (a state of a stored run, in discrete state
  // `discrete` there). x0 keeps the reference's side of every surface where its g has that
  // side's sign, or where the reference's own g has the other sign (rounding's, at a tangency,
  // which a derived side would follow into a grazing crossing at once) and x0 is no further from
  // the surface (KeepsReferenceSide); it keeps Filippov sliding and a wall's contact where it is
  // no further from them than the reference. Elsewhere x0 takes the side its g gives and slides
  // along the walls it touches and is pushed into, as Start(t0, x0, horizon) does.
  void StartOff(double t0, const Vector& x0, const Vector& reference,
                const DiscreteState& discrete, double horizon);

  // Integrates until t_stop, or until the next event is handled, whichever is first. The events
  // handled (possibly several at one instant) are the last new_events() of trajectory().events.
  Progress Advance(double t_stop);

  double t() const { return t_; }
  const Vector& x() const { return x_; }
  const DiscreteState& discrete() const { return discrete_; }
  SimulationStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  int new_events() const { return new_events_; }
  const Trajectory& trajectory() const { return trajectory_; }
  Trajectory TakeTrajectory();
  // Status, final state, counters and the recorded trajectory (moved out) of the run since t_begin.
  SimulationResult TakeResult(double t_begin);
  SimulationCounters counters() const;
  // d x(t) / d x(t0) with every saltation matrix (only with SimulationOptions::variational).
  Matrix Variational() const;

 private:
  class System;

  void Restart();
  void ResolveStartSides();
  std::vector<int> RootDirections() const;
  void RecordStep(double t_previous);
  void OpenSegment();
  void CloseSegment();
  bool HandleRoots();                            // false if it failed
  bool ApplyEvent(EventKind kind, int index, int direction);  // logs one event
  bool ApplyReset(Event event);  // completes and logs a guard's reset
  // The sides and sliding walls of a state just reset: from the signs of g and c, and where the
  // state is on a surface (Accuracy::OnSurfaceMargin), from the way the field moves it; another
  // reset's guard the reset did not move keeps its side (the flow reached it: it fires next).
  void DiscreteAfterReset(int guard, const Vector& x_before, const DiscreteState& before);
  // |g| within `margin` times its uncertainty at the current state.
  bool NearSurface(int k, double g, double margin);
  double RateAcross(int k);  // grad g_k . F at the current state (uses work_, work2_)
  // Sliding on every wall the state touches (to the contact tolerance) and is pushed into.
  void SlideOnWallsInContact(DiscreteState& d, const Vector& x);
  // Onto the affine surface or wall whose function is `value` with gradient `normal` (exact).
  void ProjectAlong(const Vector& normal, double value);
  bool ResetsPileUp(int guard) const;
  // Filippov sliding along surface `index`, reached by a crossing attempt `e` whose other side's
  // field points back into the surface.
  bool StartSurfaceSliding(Event e);
  bool CheckSides();                             // fallback for crossings CVODES cannot see
  // A wall the last step went beyond and came back from (CVODES sees no sign change at the
  // step's ends): the wall and the time the state reached it, else wall -1.
  struct MissedLanding {
    int wall = -1;
    double t = 0.0;
  };
  MissedLanding FindMissedLanding(double t_previous);
  void RememberStepStart();
  bool CheckChattering();
  // Variational: read U- before the events of this instant, apply their saltation matrices after.
  void LoadVariational();
  void JumpVariational(int first_new_event);
  DiscreteState SlidingTheJumpLeaves(const DiscreteState& d);
  bool EndSlidingTheJumpsEnd(int first_new);
  // The instant's events from first_new on are complete: the sliding the jumps end is ended,
  // their saltation applied to U, and CVODES restarted after them. False if it failed.
  bool CloseInstant(int first_new);
  bool Commute(int guard, int other) const;
  bool SimultaneousResets(int first, int second);  // fails, naming them
  bool Fail(SimulationStatus status, std::string message);
  Event BeginEvent(EventKind kind, int index, int direction);
  // True if the rate normal . field is within `margin` times its uncertainty at the integration
  // accuracy.
  bool IsGrazing(const Vector& normal, const Vector& field, const DiscreteState& d, bool free,
                 double margin);

  const HybridModel& model_;
  SimulationOptions options_;
  ActiveField active_;
  std::unique_ptr<System> system_;
  std::unique_ptr<CvodeSolver> solver_;

  double t_ = 0.0;
  double horizon_ = 1.0;
  Vector x_;
  DiscreteState discrete_;
  SimulationStatus status_ = SimulationStatus::kOk;
  std::string message_;
  int new_events_ = 0;
  Trajectory trajectory_;
  std::vector<double> taylor_;  // workspace for dense-output coefficients
  Vector work_, work2_;
  // The state and each wall's c where the step being taken began (FindMissedLanding).
  Vector step_start_x_;
  std::vector<double> step_start_c_;
  Vector atol_;  // per state (StateAbsoluteTolerances)
  // Root slot of the second exit function of each surface that allows sliding (-1: none): while
  // sliding along surface k, slot k holds n.F- (falls to 0: the state leaves into g < 0) and this
  // one n.F+ (rises to 0: it leaves into g > 0).
  std::vector<int> exit_slot_;
  int num_roots_ = 0;
  Matrix jacobian_;
  Matrix variational_;       // U at the last restart (identity at the start)
  bool at_restart_ = true;   // no step taken since the last restart
  double min_step_ = 0.0;     // Accuracy::MinStep of the horizon
  int short_steps_ = 0;       // steps in a row shorter than that
  long non_finite_before_short_ = 0;  // System::non_finite_fields before them
  long steps_at_start_ = 0;  // the solver's step count when this run started (it is reused)
};

}  // namespace nsprc
