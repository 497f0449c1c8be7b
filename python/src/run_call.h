#pragma once

// Runs an analysis from Python: the interpreter lock released while it computes, Ctrl-C polled
// on the calling thread and turned into a cancel the workers see at their next item, an optional
// progress callable called with (done, total), and the folder to write, if any.

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "nsprc/api/run_record.h"
#include "nsprc/prc/parallel_for.h"

namespace nsprc::python {

namespace py = pybind11;

// The pending Python exception (KeyboardInterrupt, or what a signal handler raised) with the
// interrupted run's record attached as its `record` attribute, so that what was done is not lost.
template <class Run>
[[noreturn]] void RaiseWithRecord(std::optional<Run>& record) {
  PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;
  PyErr_Fetch(&type, &value, &traceback);
  PyErr_NormalizeException(&type, &value, &traceback);
  if (record && value != nullptr) {
    py::object attached = py::cast(std::move(*record));
    PyObject_SetAttrString(value, "record", attached.ptr());
  }
  PyErr_Restore(type, value, traceback);
  throw py::error_already_set();
}

// `run(context)` with the context described above: an analysis's call, or sweep_merge's.
template <class Run, class Call>
Run CallWithContext(Call run, py::object progress, std::optional<OutputTarget> output) {
  std::atomic<bool> cancel{false};
  // An exception the progress callable raised (a KeyboardInterrupt of its own, any other): it
  // stops the run as Ctrl-C does, and is raised again with the record of what was done.
  std::unique_ptr<py::error_already_set> raised;
  RunContext context;
  context.output = std::move(output);
  context.interrupt_requested = [&cancel] { return cancel.load(); };
  context.cycle_found = [&](const HybridModel&, const LimitCycle&) {
    if (cancel) throw Interrupted();
  };
  context.progress = [&](int done, int total) {
    if (cancel) throw Interrupted();
    if (progress.is_none()) return;
    py::gil_scoped_acquire gil;
    try {
      progress(done, total);
    } catch (py::error_already_set& e) {
      if (!raised) raised = std::make_unique<py::error_already_set>(std::move(e));
      cancel = true;
      throw Interrupted();
    }
  };
  std::optional<Run> result;
  std::exception_ptr failure;
  bool signalled = false;
  {
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    py::gil_scoped_release release;
    // The run on its own thread, so that this one can poll for signals, which Python handles
    // on the main thread only.
    std::thread worker([&] {
      try {
        result.emplace(run(context));
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (signalled) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        // Runs Python's signal handlers: Ctrl-C sets KeyboardInterrupt, kept until we return.
        signalled = PyErr_CheckSignals() != 0;
      }
      if (signalled) cancel = true;
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (signalled) RaiseWithRecord(result);
  if (raised) {
    raised->restore();
    raised.reset();
    RaiseWithRecord(result);
  }
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

template <class Run, class Options>
Run CallAnalysis(Run (*run)(const HybridModel&, const Options&, const RunContext&),
                 const HybridModel& model, const Options& options, py::object progress,
                 std::optional<OutputTarget> output) {
  return CallWithContext<Run>(
      [&](const RunContext& context) { return run(model, options, context); },
      std::move(progress), std::move(output));
}

}  // namespace nsprc::python
