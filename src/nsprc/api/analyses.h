#pragma once

// Every analysis, listed once: its command name, what it does, its options and its call. The CLI
// makes a subcommand of each, and rerun finds the one a summary.json names. A new analysis is its
// own <name>_run.h/.cpp, one line here, and its source in CMakeLists.txt.

#include "nsprc/api/bench_run.h"
#include "nsprc/api/bruteforce_run.h"
#include "nsprc/api/compare_run.h"
#include "nsprc/api/coupling_run.h"
#include "nsprc/api/cycle_run.h"
#include "nsprc/api/iprc_run.h"
#include "nsprc/api/sensitivity_run.h"
#include "nsprc/api/simulate_run.h"
#include "nsprc/api/sweep_run.h"

namespace nsprc {

template <class Options, class Run>
struct Analysis {
  using OptionsType = Options;
  using RunType = Run;
  const char* name;
  const char* description;
  Run (*run)(const HybridModel& model, const Options& options, const RunContext& context);
  // What a progress bar counts ("phases"), or nullptr for a run too short to need one.
  const char* progress_unit = nullptr;
  const char* default_model = nullptr;  // the model if none is named (nullptr: required)
  bool repeatable = true;  // from its summary.json by rerun (not: a measurement of speed)
};

// Throws InputError when the options contradict what the request sets on the model (a parameter
// both swept and set); a front end that takes a ModelRequest calls it before loading the model.
template <class Options>
void CheckModelRequest(const Options& options, const ModelRequest& request) {
  if constexpr (requires { options.CheckRequest(request); }) options.CheckRequest(request);
}

template <class Visitor>
void VisitAnalyses(Visitor&& visit) {
  visit(Analysis<SimulateRunOptions, SimulateRun>{
      "simulate", "Integrate a model from its initial state; write trajectory, events and a plot",
      &RunSimulate});
  visit(Analysis<CycleRunOptions, CycleRun>{
      "cycle",
      "Find the stable limit cycle from the model's initial state: period, Floquet multipliers, "
      "one period's trajectory, events and a plot",
      &RunCycle});
  visit(Analysis<IprcRunOptions, IprcRun>{
      "iprc",
      "Infinitesimal phase response curve of the model's limit cycle by the adjoint method, "
      "with jumps at switching surfaces and sliding on hard walls; writes iprc.csv and a plot",
      &RunIprc});
  visit(Analysis<BruteForceRunOptions, BruteForceRun>{
      "bruteforce",
      "Direct iPRC for validation: at each phase, perturb each state, integrate until the phase "
      "shift settles, divide by the perturbation; writes bruteforce.csv and a plot",
      &RunBruteForce, "phases"});
  visit(Analysis<CompareRunOptions, CompareRun>{
      "compare",
      "Adjoint and brute-force iPRCs on the same phases: agreement per state, the time of each "
      "method, and Fitzpatrick et al.'s Fig. 2 (adjoint lines, brute-force dots)",
      &RunCompare, "phases"});
  visit(Analysis<SensitivityRunOptions, SensitivityRun>{
      "sensitivity",
      "Static parameter sensitivity of the limit cycle: dT/dp by the adjoint method (with the "
      "terms of parameters that move a surface or a wall) and the infinitesimal shape response "
      "curve (iSRC) of each --param; --all tabulates dT/dp over every parameter",
      &RunSensitivity});
  visit(Analysis<SweepRunOptions, SweepRun>{
      "sweep",
      "Period, Floquet multipliers and adjoint iPRC over a grid of parameter values, in "
      "parallel; points without a stable cycle are recorded with their status; writes "
      "sweep.csv, one iPRC per point and a plot of the period against the parameter",
      &RunSweep, "points"});
  visit(Analysis<CouplingRunOptions, CouplingRun>{
      "coupling",
      "Phase interaction functions H(psi) of a network's coupling terms from each driven "
      "instance's iPRC and its driver's cycle, the drift of each pair's relative phase and "
      "the locked lags it predicts for weak coupling; --check measures them on the network; "
      "writes coupling.csv, locks.csv and a plot (the model must be a network file)",
      &RunCoupling, "steps"});
  visit(Analysis<BenchRunOptions, BenchRun>{
      "bench",
      "Time, on this machine: one period, the analytical iPRC end to end and the brute-force "
      "iPRC (Fitzpatrick et al.'s settings); writes bench.json",
      &RunBench, "phases", "sns-hip", false});
}

}  // namespace nsprc
