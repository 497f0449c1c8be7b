#pragma once

// Python classes for the run records of the api: every record's status, report and files, and
// each analysis's results as numpy arrays.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <type_traits>

#include "nsprc/api/analyses.h"

namespace nsprc::python {

namespace py = pybind11;

inline py::array_t<double> ToArray(const Vector& v) { return py::array_t<double>(v.size(), v.data()); }
py::array_t<double> ToArray(const Matrix& m);
// Rows of equal length (one state vector per row) as an N x n array.
py::array_t<double> Rows(const std::vector<Vector>& rows, int columns);

// The classes shared by the records: RunRecord, Cycle, Iprc.
void BindRecords(py::module_& m);

// Each analysis's record class, named after its command ("iprc" -> IprcRun).
void BindCycleRun(py::module_& m);
void BindIprcRun(py::module_& m);

template <class Run>
void BindRecord(py::module_& m) {
  if constexpr (std::is_same_v<Run, CycleRun>) {
    BindCycleRun(m);
  } else if constexpr (std::is_same_v<Run, IprcRun>) {
    BindIprcRun(m);
  } else {
    const char* name = std::is_same_v<Run, SimulateRun>      ? "SimulateRun"
                       : std::is_same_v<Run, BruteForceRun>  ? "BruteForceRun"
                       : std::is_same_v<Run, CompareRun>     ? "CompareRun"
                       : std::is_same_v<Run, SensitivityRun> ? "SensitivityRun"
                       : std::is_same_v<Run, SweepRun>       ? "SweepRun"
                                                             : "BenchRun";
    py::class_<Run, RunRecord>(m, name);
  }
}

}  // namespace nsprc::python
