#pragma once

// Python classes for the run records of the api: every record's status, report, options and
// files, and each analysis's results as numpy arrays. One file per analysis binds its record
// (records_NAME.cpp); this one declares them and the pieces they share.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <complex>
#include <string>
#include <vector>

#include "nsprc/api/analyses.h"

namespace nsprc::python {

namespace py = pybind11;

inline py::array_t<double> ToArray(const Vector& v) { return py::array_t<double>(v.size(), v.data()); }
py::array_t<double> ToArray(const Matrix& m);
py::array_t<double> ToArray(const std::vector<double>& v);
py::array_t<std::complex<double>> ToArray(const std::vector<std::complex<double>>& v);
// Rows of equal length (one state vector per row) as an N x n array.
py::array_t<double> Rows(const std::vector<Vector>& rows, int columns);
// The same field of every element as a 1-D array: Column(samples, [](auto& s) { return s.t; }).
template <class T, class Get>
auto Column(const std::vector<T>& items, Get get) {
  using Value = decltype(get(items.front()));
  py::array_t<Value> out(static_cast<py::ssize_t>(items.size()));
  auto view = out.mutable_unchecked();
  for (size_t i = 0; i < items.size(); ++i) view(i) = get(items[i]);
  return out;
}
// A list of strings, one per element.
template <class T, class Get>
py::list Strings(const std::vector<T>& items, Get get) {
  py::list out;
  for (const T& item : items) out.append(py::str(std::string(get(item))));
  return out;
}

// The events of a trajectory, one dict each: t, kind, name (of what was crossed, landed on or
// left), direction, x.
py::list Events(const HybridModel& model, const Trajectory& trajectory);
// Integration work: steps, rhs_evaluations, ... as a dict.
py::dict Counters(const SimulationCounters& counters);
// The options a run was given, from their field list, as a dict in list order.
py::dict OptionsDict(const OptionList& options);

// The classes shared by the records (RunRecord, Cycle, Iprc, BruteForceIprc): records.cpp.
void BindRecords(py::module_& m);

// Each analysis's record class, named after its command ("iprc" -> IprcRun): one specialisation
// per record, in records_NAME.cpp.
template <class Run>
py::class_<Run, RunRecord> BindRecord(py::module_& m);

// The part every record class shares: its options as given, from their field list.
template <class Run>
py::class_<Run, RunRecord> RecordClass(py::module_& m, const char* name, const char* doc) {
  py::class_<Run, RunRecord> record(m, name, doc);
  record.def_property_readonly(
      "options", [](const Run& r) { return OptionsDict(CollectOptions(r.options)); },
      "The options the run was given, every one of them (defaults included), by name");
  return record;
}

}  // namespace nsprc::python
