#pragma once

// nsprc.Model (a hybrid model instance: states, parameters, choices, field) and nsprc.load.

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "nsprc/model/hybrid_model.h"

namespace nsprc::python {

namespace py = pybind11;

// A model by built-in name or file path, a JSON parameter file (or None), then the settings:
// parameter numbers and choice values by name. Throws InputError naming the problem.
std::shared_ptr<HybridModel> Load(const std::string& model, py::object parameter_file,
                                  const py::kwargs& settings);

void BindModel(py::module_& m);

}  // namespace nsprc::python
