// The `augur` Python module: a case, changed by parameter path, run in this
// process (app/case.hpp).
//
//   import augur
//   c = augur.Case("scenarios/perlite_screw.yaml")
//   c["screw.rpm"] = 50                      # any parameter path or alias (c.params() lists them)
//   r = c.run(end_s=0.5, threads=2)          # the GIL is released while it runs; Ctrl-C stops it
//   r.series["coupling_torque_Nm"]           # numpy arrays, one per channel (r.units: their units)
//   r.summary["machine"]["shaft_torque_Nm"]  # summary.json as a dict
//
// Errors in a value are augur.ScenarioError with the message of the command line.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "app/case.hpp"
#include "dem/model.hpp"

namespace py = pybind11;
using augur::app::Case;
using augur::app::Result;

namespace {

// summary.json's values as Python objects
py::object to_python(const augur::io::JsonValue& v) {
  using J = augur::io::JsonValue;
  if (std::holds_alternative<std::nullptr_t>(v.v)) return py::none();
  if (const bool* b = std::get_if<bool>(&v.v)) return py::bool_(*b);
  if (const std::int64_t* i = std::get_if<std::int64_t>(&v.v)) return py::int_(*i);
  if (const double* d = std::get_if<double>(&v.v)) return std::isfinite(*d) ? py::object(py::float_(*d)) : py::none();
  if (const std::string* s = std::get_if<std::string>(&v.v)) return py::str(*s);
  if (const J::Array* a = std::get_if<J::Array>(&v.v)) {
    py::list l;
    for (const J& x : *a) l.append(to_python(x));
    return l;
  }
  py::dict d;
  for (const auto& [k, x] : std::get<J::Object>(v.v)) d[py::str(k)] = to_python(x);
  return d;
}

// a parameter's value: a float when it is one number, else its text
py::object value_of(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (!text.empty() && end == text.c_str() + text.size() && errno == 0) return py::float_(x);
  if (text == "true" || text == "false") return py::bool_(text == "true");
  return py::str(text);
}

// a Python value as scenario text (numbers round-trip exactly)
std::string text_of(const py::object& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v.cast<double>());
    return b;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string s = "[";
    for (const py::handle& x : v) s += (s.size() > 1 ? ", " : "") + text_of(py::reinterpret_borrow<py::object>(x));
    return s + "]";
  }
  return py::str(v).cast<std::string>();
}

py::dict param_dict(const augur::app::ScenarioParam& p) {
  py::dict d;
  d["path"] = p.path;
  d["value"] = value_of(p.value);
  d["unit"] = p.unit;
  d["expected"] = p.expected;
  d["given"] = p.given;
  d["line"] = p.line;
  return d;
}

// The particles of a snapshot as numpy arrays (copies): id, material, radius_m, mass_kg, and
// (n, 3) position_m, velocity_m_s, angular_velocity_rad_s.
py::dict particles_of(const augur::dem::State& s) {
  const augur::dem::Particles& P = s.particles;
  const auto n = static_cast<py::ssize_t>(P.size());
  auto vec3 = [n](const std::vector<augur::Vec3>& v) {
    py::array_t<double> a({n, py::ssize_t{3}});
    auto m = a.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) {
      const augur::Vec3& x = v[static_cast<std::size_t>(i)];
      m(i, 0) = x.x, m(i, 1) = x.y, m(i, 2) = x.z;
    }
    return a;
  };
  py::dict d;
  d["time_s"] = s.time_s;
  d["step"] = s.step;
  d["id"] = py::array_t<std::int64_t>(n, P.id.data());
  d["material"] = py::array_t<std::int32_t>(n, P.material.data());
  d["radius_m"] = py::array_t<double>(n, P.radius.data());
  d["mass_kg"] = py::array_t<double>(n, P.mass.data());
  d["position_m"] = vec3(P.x);
  d["velocity_m_s"] = vec3(P.v);
  d["angular_velocity_rad_s"] = vec3(P.omega);
  return d;
}

// Runs c with the GIL released.  Python's SIGINT handler only flags the signal: the progress
// observer (every 0.1 s) takes the GIL back and lets Python look; a KeyboardInterrupt stops the
// run after its step (with its checkpoint when it writes a folder), and is raised once it returned.
Result run_case(const Case& c, std::optional<double> end_s, int threads, std::optional<std::string> out, bool overwrite,
                bool progress, bool quiet, py::object on_snapshot) {
  Case run = c;
  if (end_s) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", *end_s);
    run.set("time.end_s", b);
  }
  bool interrupted = false;
  augur::app::RunControl ctl;
  ctl.threads = threads;
  ctl.out_dir = out.value_or("");
  ctl.overwrite = overwrite;
  ctl.log = quiet ? nullptr : stderr;
  ctl.stop = [&interrupted] { return interrupted; };
  ctl.progress_interval_s = 0.1;
  // a snapshot observer that raises stops the run; its exception is raised once run() returned
  bool raised = false;
  if (!on_snapshot.is_none())
    ctl.on_snapshot = [&](const augur::dem::State& s) {
      if (raised) return;
      py::gil_scoped_acquire gil;
      try {
        on_snapshot(particles_of(s));
      } catch (py::error_already_set& e) {
        e.restore();  // kept as Python's error indicator until run() returns
        raised = interrupted = true;
      }
    };
  ctl.on_progress = [&](const augur::app::Progress& p) {
    py::gil_scoped_acquire gil;
    if (raised) return;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      interrupted = true;
    }
    if (progress)
      py::print(py::str("t = {:.4g} / {:.4g} s  {:.3g} particle-steps/s").format(p.time_s, p.end_s, p.particle_steps_per_s),
                py::arg("end") = p.last ? "\n" : "\r", py::arg("flush") = true);
  };
  Result r;
  {
    py::gil_scoped_release nogil;
    r = augur::app::run(run, ctl);
  }
  if (raised) throw py::error_already_set();
  if (interrupted) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return r;
}

}  // namespace

PYBIND11_MODULE(augur, m) {
  m.doc() = "Augur: coupled DEM / drive-train simulations of bulk-material machines, in process";
  py::register_exception<augur::app::ScenarioError>(m, "ScenarioError", PyExc_ValueError);

  py::class_<Case>(m, "Case", "A scenario after overrides: copy it, change it by parameter path, run it")
      .def(py::init([](const std::string& path, std::vector<std::string> set) { return Case::load(path, std::move(set)); }),
           py::arg("path"), py::arg("set") = std::vector<std::string>{}, "Reads a scenario file; set: ['key=value', ...] as --set")
      .def_static("from_checkpoint", &Case::from_checkpoint, py::arg("dir"),
                  "The scenario of a run folder, starting from its checkpoint (run with out=dir continues it)")
      .def_property_readonly("name", [](const Case& c) { return c.scenario().name; })
      .def_property_readonly("path", [](const Case& c) { return c.scenario().path; })
      .def_property_readonly("overrides", &Case::overrides)
      .def_property_readonly("yaml", [](const Case& c) { return c.scenario().text; }, "the scenario as it runs, as YAML")
      .def("copy", [](const Case& c) { return Case(c); })
      .def("__copy__", [](const Case& c) { return Case(c); })
      .def("__getitem__", [](const Case& c, const std::string& key) { return value_of(c.param(key).value); })
      .def("__setitem__", [](Case& c, const std::string& key, const py::object& v) { c.set(key, text_of(v)); })
      .def("params",
           [](const Case& c) {
             py::list l;
             for (const auto& p : c.params()) l.append(param_dict(p));
             return l;
           },
           "every parameter: path, value, unit, expected (bounds), given, line")
      .def("run", &run_case, py::arg("end_s") = py::none(), py::arg("threads") = 1, py::arg("out") = py::none(),
           py::arg("overwrite") = false, py::arg("progress") = false, py::arg("quiet") = false,
           py::arg("on_snapshot") = py::none(),
           "Runs the case (end_s replaces time.end_s; out: also write the run folder, overwrite: replace an earlier run "
           "there) and returns its Result.  on_snapshot(p) is called at every snapshot (output.snapshot_interval_s, the "
           "first state and the last) with a dict of numpy arrays: time_s, step, id, material, radius_m, mass_kg, and "
           "(n, 3) position_m, velocity_m_s, angular_velocity_rad_s; an exception it raises stops the run and is raised");

  py::class_<Result>(m, "Result", "What a run gave: summary and series")
      .def_property_readonly("status", [](const Result& r) { return std::string(augur::app::name(r.status())); })
      .def_property_readonly("exit_code", &Result::exit_code)
      .def_property_readonly("state_hash", [](const Result& r) { return r.summary.state_hash_hex(); })
      .def_property_readonly("summary", [](const Result& r) { return to_python(augur::app::to_json(r.summary)); })
      .def_property_readonly("series",
                             [](const Result& r) {
                               py::dict d;
                               for (const auto& ch : r.series.channels)
                                 d[py::str(ch.name)] = py::array_t<double>(static_cast<py::ssize_t>(ch.values.size()), ch.values.data());
                               return d;
                             })
      .def_property_readonly("units", [](const Result& r) {
        py::dict d;
        for (const auto& ch : r.series.channels) d[py::str(ch.name)] = ch.unit;
        return d;
      });
}
