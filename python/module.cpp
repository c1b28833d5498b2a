// The Python package's compiled half, `rockdem._rockdem` (pybind11): presets loaded and changed,
// runs with the same outputs as `rockdem run`, the micromodel's curve for optimisers, sweeps.
// Errors are Python exceptions with the command line's messages; runs release the GIL. (The
// package runs the program itself for its study, calibration and reproduction: python/rockdem/.)
#include "render/png.h"
#include "sim/model/assembly_fields.h"
#include "workbench/output/figures.h"
#include "workbench/run/micro_run.h"
#include "workbench/system/output_files.h"
#include "workbench/preset/parameters.h"
#include "workbench/preset/preset_files.h"
#include "workbench/preset/preset_reader.h"
#include "workbench/preset/scenario.h"
#include "workbench/preset/scenario_reader.h"
#include "workbench/studies/sweep.h"
#include "workbench/system/formatting.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <unistd.h>

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace rockdem::workbench;
namespace render = rockdem::render;

namespace {

// A Python value as JSON (dicts, lists, numbers, strings, booleans), through Python's json
// module: the preset's text is what the CLI reads. JSON has no NaN or infinity: one anywhere
// in the value is refused as the preset reader refuses a bad number, with where it came from.
nlohmann::json to_json(const py::handle& value, const std::string& file, const std::string& field) {
    const py::object dumps = py::module_::import("json").attr("dumps");
    try {
        return nlohmann::json::parse(dumps(value, py::arg("allow_nan") = false).cast<std::string>());
    } catch (const py::error_already_set& e) {
        if (!e.matches(PyExc_ValueError)) throw;
        throw PresetError(file, field, "expected finite numbers (JSON has no NaN or infinity), found " + py::repr(value).cast<std::string>());
    }
}
py::object to_python(const nlohmann::json& value) { return py::module_::import("json").attr("loads")(value.dump()); }

// A vector's values as a numpy array that owns them (no copy).
py::array_t<double> numpy_of(std::vector<double>&& values) {
    auto* owned = new std::vector<double>(std::move(values));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
    return py::array_t<double>({owned->size()}, {sizeof(double)}, owned->data(), free_when_done);
}

std::vector<Assignment> assignments_of(const py::dict& changes) {
    std::vector<Assignment> a;
    for (const auto& [path, value] : changes) {
        const std::string p = py::str(path);
        const nlohmann::json v = to_json(value, "set", p);
        a.push_back({p, v, "set " + p + "=" + v.dump()});
    }
    return a;
}

// One run's outputs in a folder of its own (what `rockdem run` writes), its summary and curve.
using Varied = std::vector<std::pair<std::string, nlohmann::json>>;  // a sweep member's values of its axes, in order

struct Result {
    Scenario scenario;
    Varied varied;
    RunSummary summary;
    fs::path folder;  // a temporary folder the run wrote into; write() copies it
    std::shared_ptr<void> remove_folder;  // the last copy of the Result removes it

    py::dict curve() const {
        // curve.csv's columns, numbers as float arrays, the rest (control) as lists of str.
        std::ifstream in(folder / "curve.csv");
        std::string header, line;
        std::getline(in, header);
        std::vector<std::string> names;
        std::stringstream h(header);
        for (std::string name; std::getline(h, name, ',');) names.push_back(name);
        std::vector<std::vector<std::string>> text(names.size());
        while (std::getline(in, line)) {
            std::stringstream cells(line);
            std::size_t k = 0;
            for (std::string cell; std::getline(cells, cell, ',') && k < names.size(); ++k) text[k].push_back(cell);
        }
        py::dict columns;
        for (std::size_t k = 0; k < names.size(); ++k) {
            std::vector<double> numbers;
            bool numeric = true;
            for (const std::string& cell : text[k]) {
                char* end = nullptr;
                const double v = std::strtod(cell.c_str(), &end);
                if (end == cell.c_str() || *end != '\0') {
                    numeric = false;
                    break;
                }
                numbers.push_back(v);
            }
            columns[py::str(names[k])] = numeric ? py::object(numpy_of(std::move(numbers))) : py::object(py::cast(text[k]));
        }
        return columns;
    }
    py::dict metrics() const {
        std::ifstream in(folder / "result.json");
        return to_python(nlohmann::json::parse(in)).cast<py::dict>();
    }
    void write(const std::string& destination) const {
        const fs::path to = prepare_output_folder(destination, true);
        fs::copy(folder, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    }
};

fs::path temporary_run_folder() {
    static std::atomic<int> runs{0};
    return fs::temp_directory_path() / ("rockdem-python-" + std::to_string(::getpid()) + "-" + std::to_string(runs++));
}

Result run(const Scenario& scenario, const RunControl& control = {}) {
    Result r{scenario, {}, {}, prepare_output_folder(temporary_run_folder(), true), nullptr};
    r.remove_folder = std::shared_ptr<void>(nullptr, [folder = r.folder](void*) {
        std::error_code ignored;
        fs::remove_all(folder, ignored);
    });
    r.summary = run_into(scenario, r.folder, true, control).summary;
    return r;
}

// A run with `progress` (a callable or None) called with each recorded row of configuration 0
// as a dict. An exception the callable raises is raised once the run has ended (the run is not
// cut short), and the callable is not called again.
Result run_reporting(const Scenario& scenario, const py::object& progress) {
    RunControl control;
    std::exception_ptr failure;
    if (!progress.is_none())
        control.on_row = [&](const rockdem::sim::MacroRow& row) {
            const py::gil_scoped_acquire gil;
            if (failure) return;
            try {
                py::dict d;
                d["step"] = row.step, d["time_s"] = row.time, d["strain"] = row.strain, d["stress_pa"] = row.stress;
                d["broken"] = row.broken_tension + row.broken_shear;
                progress(d);
            } catch (...) {
                failure = std::current_exception();
            }
        };
    Result r;
    {
        const py::gil_scoped_release release;
        r = run(scenario, control);
    }
    if (failure) std::rethrow_exception(failure);
    return r;
}

// A packing test driven from Python step by step (configuration 0), its state as arrays.
class Simulation {
public:
    explicit Simulation(const Scenario& s) : scenario_(s) {
        if (!s.specimen.is_assembly()) throw PresetError(s.file, "specimen.kind", "expected a packing for a Simulation, found \"micromodel\"");
        require_laboratory_test(s, "a Simulation");
        built_ = std::make_unique<BuiltSpecimen>(build_specimen(s, 0));
        test_ = std::make_unique<rockdem::sim::UniaxialTest>(built_->assembly, contact_choice(s, 0), solver_choice(s), s.test.uniaxial,
                                                            built_->frame, [this](const rockdem::sim::MacroRow& row, const rockdem::sim::Assembly&) { rows_.push_back(row); });
    }
    // Up to n steps; false once the test has stopped (max_strain, max_steps, the stop fraction).
    bool step(long long n) {
        if (n < 0) throw std::invalid_argument("step(n): expected n ≥ 0 steps, found " + std::to_string(n));
        for (long long k = 0; k < n; ++k)
            if (!step_heeding_ctrl_c(k)) return false;
        return !test_->stopped();
    }
    bool run_to_strain(double strain) {
        if (!std::isfinite(strain) || strain < 0.0)
            throw std::invalid_argument("run_to_strain(strain): expected a finite strain magnitude ≥ 0, found " + format_number(strain));
        // Held or unloading grips never take |strain| up to it: it would step to test.max_steps.
        if (grip_factor_ <= 0.0 && std::abs(test_->current().strain) < strain)
            throw std::invalid_argument("run_to_strain(" + format_number(strain) + "): the grips move at " + format_number(grip_factor_) +
                                        " × the strain rate (set_grip_speed), so |strain| does not grow to it; step(n) steps them as they are");
        for (long long k = 0; std::abs(test_->current().strain) < strain; ++k)
            if (!step_heeding_ctrl_c(k)) return false;
        return !test_->stopped();
    }
    void set_grip_speed(double factor) {
        test_->set_grip_speed_factor(factor);
        grip_factor_ = factor;
    }
    py::dict now() const {
        const rockdem::sim::MacroRow& r = test_->current();
        py::dict d;
        d["step"] = r.step, d["time_s"] = r.time, d["strain"] = r.strain, d["stress_pa"] = r.stress;
        d["broken_tension"] = r.broken_tension, d["broken_shear"] = r.broken_shear;
        d["stopped_because"] = test_->so_far().stopped_because;
        return d;
    }
    // The recorded rows so far, as curve.csv's numeric columns.
    py::dict rows() const {
        std::vector<double> step, strain, stress;
        for (const rockdem::sim::MacroRow& r : rows_) {
            step.push_back(double(r.step));
            strain.push_back(r.strain);
            stress.push_back(r.stress);
        }
        py::dict d;
        d["step"] = numpy_of(std::move(step)), d["strain"] = numpy_of(std::move(strain)), d["stress_pa"] = numpy_of(std::move(stress));
        return d;
    }
    const rockdem::sim::Assembly& assembly() const { return built_->assembly; }
    void frame(const std::string& path) const {
        render::Canvas canvas(scenario_.output.frame_width, scenario_.output.frame_height);
        render::PackingStyle style;
        style.magnification = scenario_.output.magnification;
        render::parse_field(scenario_.output.field, style.field);
        write_file_atomically(path, render::encode_png(render_frame(canvas, scenario_, rockdem::sim::ShownPacking(built_->assembly), rows_, test_->current(), style)));
    }

private:
    // One step; every 1024 a look for Ctrl-C (the GIL taken for it), which raises KeyboardInterrupt.
    bool step_heeding_ctrl_c(long long k) {
        if (k % 1024 == 1023) {
            const py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        }
        return test_->step();
    }

    Scenario scenario_;
    std::unique_ptr<BuiltSpecimen> built_;
    std::unique_ptr<rockdem::sim::UniaxialTest> test_;
    std::vector<rockdem::sim::MacroRow> rows_;
    double grip_factor_ = 1.0;  // set_grip_speed's
};

// A view of one of the simulation's arrays (no copy), kept alive by the simulation.
py::array_t<double> view(const std::vector<double>& values, const py::object& owner) {
    return py::array_t<double>({values.size()}, {sizeof(double)}, values.data(), owner);
}

}  // namespace

PYBIND11_MODULE(_rockdem, m) {
    m.doc() = "rockdem's compiled half (the package rockdem is what to import)";
    static py::exception<PresetError> preset_error(m, "PresetError", PyExc_ValueError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const PresetError& e) {
            preset_error(e.what());
        }
    });

    py::class_<Scenario>(m, "Scenario", "A preset as read and checked (load() makes one)")
        .def_property_readonly("name", [](const Scenario& s) { return s.name; })
        .def_property_readonly("file", [](const Scenario& s) { return s.file; })
        .def_property_readonly("document", [](const Scenario& s) { return to_python(s.document); }, "the preset as a dict")
        .def("set", [](const Scenario& s, const py::dict& changes) { return assigned(s, assignments_of(changes)); },
             py::arg("changes"), "a copy with preset fields changed: {\"material.tension.b2\": -3e8}")
        .def("run", &run_reporting, py::arg("progress") = py::none(),
             "runs the preset (the GIL released) into a Result; progress(row) hears each recorded row of a packing test");

    py::class_<Result>(m, "Result", "A run: its curve, its measures and its outputs")
        .def_property_readonly("curve", &Result::curve, "curve.csv's columns (numpy arrays; control as str)")
        .def_property_readonly("metrics", &Result::metrics, "result.json as a dict")
        .def_property_readonly("folder", [](const Result& r) { return r.folder.string(); }, "where the run wrote its outputs")
        .def_property_readonly("scenario", [](const Result& r) { return r.scenario; }, "the preset that ran")
        .def_property_readonly("varied", [](const Result& r) {
                 py::dict d;
                 for (const auto& [path, value] : r.varied) d[py::str(path)] = to_python(value);
                 return d;
             }, "a sweep member's values of the sweep's paths ({} for a single run)")
        .def("write", &Result::write, py::arg("folder"), "the same outputs as `rockdem run --out FOLDER` (an existing folder is written over)");

    py::class_<Simulation>(m, "Simulation", "A packing test step by step: Simulation(scenario)")
        .def(py::init<const Scenario&>(), py::arg("scenario"))
        .def("step", &Simulation::step, py::arg("n") = 1, py::call_guard<py::gil_scoped_release>(),
             "n steps (the GIL released); False once the test has stopped")
        .def("run_to_strain", &Simulation::run_to_strain, py::arg("strain"), py::call_guard<py::gil_scoped_release>(),
             "steps until |strain| reaches this; False once the test has stopped")
        .def("set_grip_speed", &Simulation::set_grip_speed, py::arg("factor"),
             "custom loading: the grips at factor × the preset's strain rate from the next step (−1 unloads, 0 holds)")
        .def_property_readonly("now", &Simulation::now, "the current row: step, time_s, strain, stress_pa, broken contacts, stopped_because")
        .def_property_readonly("rows", &Simulation::rows, "the recorded rows so far: step, strain, stress_pa")
        .def_property_readonly("state", [](const py::object& self) {
                 const rockdem::sim::Assembly& a = self.cast<const Simulation&>().assembly();
                 py::dict d;
                 d["x_m"] = view(a.state.disks.x, self), d["y_m"] = view(a.state.disks.y, self), d["theta_rad"] = view(a.state.disks.theta, self);
                 d["vx_m_per_s"] = view(a.state.disks.vx, self), d["vy_m_per_s"] = view(a.state.disks.vy, self), d["radius_m"] = view(a.model.disks.radius, self);
                 std::vector<double> normal, tangential, state;
                 for (const rockdem::sim::ContactState& s : a.state.contacts.state) {
                     normal.push_back(s.normal_stress);
                     tangential.push_back(s.tangential_stress);
                     state.push_back(double(rockdem::sim::contact_view(s)));
                 }
                 d["contact_normal_stress_pa"] = numpy_of(std::move(normal));
                 d["contact_tangential_stress_pa"] = numpy_of(std::move(tangential));
                 d["contact_state"] = numpy_of(std::move(state));  // docs/paraview.md's state codes
                 return d;
             }, "disks (views of the live arrays) and contacts (copies): positions, velocities, radii, stresses, states")
        .def("frame", &Simulation::frame, py::arg("path"), "draws the packing beside the curve so far to a PNG");

    m.def("load", [](const py::object& preset, const py::dict& set) {
              const std::vector<Assignment> changes = assignments_of(set);
              if (py::isinstance<py::dict>(preset)) return read_preset("<dict>", to_json(preset, "<dict>", ""), changes);
              return load_scenario(py::str(preset), changes);
          }, py::arg("preset"), py::arg("set") = py::dict(),
          "a preset from a file path (or a dict), with fields changed: load(path, set={\"material.tension.b2\": -3e8})");

    m.def("micromodel", [](const Scenario& s) {
              if (s.specimen.is_assembly()) throw PresetError(s.file, "specimen.kind", "expected a micromodel preset, found \"" + kind_name(s.specimen.kind) + "\"");
              MicroRun run;
              {
                  py::gil_scoped_release release;
                  run = run_micro(s);
              }
              std::vector<double> strain, stress;
              for (const rockdem::sim::MicroRow& r : run.curves.front().rows) {
                  strain.push_back(r.strain);
                  stress.push_back(r.stress);
              }
              py::dict curve;
              curve["strain"] = numpy_of(std::move(strain));
              curve["stress_pa"] = numpy_of(std::move(stress));
              return curve;
          }, py::arg("scenario"), "the two-disk curve, every step: {\"strain\": array, \"stress_pa\": array} (tension positive), no files");

    m.def("sweep", [](const Scenario& base, const py::dict& vary) {
              std::vector<std::pair<std::string, std::vector<nlohmann::json>>> axes;
              for (const auto& [path, values] : vary) {
                  std::vector<nlohmann::json> v;
                  for (const py::handle& value : values) v.push_back(to_json(value, "vary", py::str(path)));
                  axes.emplace_back(py::str(path), std::move(v));
              }
              // Every member first (a bad value refused before any run), the last axis fastest,
              // each with its values of the axes.
              std::vector<std::pair<Scenario, Varied>> members{{base, {}}};
              for (const auto& [path, values] : axes) {
                  std::vector<std::pair<Scenario, Varied>> next;
                  for (const auto& [s, varied] : members)
                      for (const nlohmann::json& value : values) {
                          next.emplace_back(assigned(s, {{path, value, "vary " + path + "=" + value.dump()}}), varied);
                          next.back().second.emplace_back(path, value);
                      }
                  members = std::move(next);
              }
              std::vector<Result> results;
              py::gil_scoped_release release;
              for (const auto& [s, varied] : members) {
                  results.push_back(run(s));
                  results.back().varied = varied;
              }
              return results;
          }, py::arg("scenario"), py::arg("vary"), "runs the grid over vary={path: [values]} (the last path fastest): a list of Results");

    m.def("bundled_preset_dir", &bundled_preset_dir, "the folder of the bundled presets (ROCKDEM_PRESET_DIR where set)");
}
