#include "session.h"

#include "figures.h"
#include "output_files.h"
#include "preset_reader.h"
#include "render/plot.h"
#include "render/png.h"
#include "sim/curve_metrics.h"

#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace rockdem::workbench {

namespace fs = std::filesystem;

namespace {

constexpr int width = 1280, height = 960;
constexpr float panel = 330.0f;

const std::vector<std::string> commands = {"help", "load", "set", "reset", "step", "run", "pause", "view",
                                           "field", "magnify", "zoom", "pan", "snapshot", "quit"};

std::vector<std::string> words(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string s; in >> s;) w.push_back(s);
    return w;
}

double number(const std::string& text, const std::string& what) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !std::isfinite(v))
        throw std::runtime_error("expected " + what + " (a number), found \"" + text + "\"");
    return v;
}

render::DiskField field_of(const std::string& name) {
    render::DiskField field;
    if (render::parse_field(name, field)) return field;
    std::string known;
    for (const std::string& k : render::field_keys()) known += (known.empty() ? "" : ", ") + k;
    throw std::runtime_error("expected a field (" + known + "), found \"" + name + "\"");
}

}  // namespace

const char* Session::help_text() {
    return "commands:\n"
           "  load PRESET.json        load an assembly preset (and reset)\n"
           "  set PATH=VALUE          change a preset field, e.g. set material.tension.strength=6e6 (and reset)\n"
           "  reset                   back to the initial state\n"
           "  step N                  advance N steps\n"
           "  run strain S | run failure   advance to |strain| >= S, or until the test stops\n"
           "  pause                   mark the run paused (step/run resume it)\n"
           "  view workbench|packing|curve\n"
           "  field none|axial_stress|displacement|rotation|damage\n"
           "  magnify M               draw displacements × M\n"
           "  zoom F | pan DX DY      zoom the packing F × about its centre; pan by DX, DY mm\n"
           "  snapshot FILE.png       save the current frame there too\n"
           "  help, quit\n";
}

Session::Session(fs::path frames, std::ostream& out, std::ostream& err)
    : frames_(std::move(frames)), out_(out), err_(err), canvas_(width, height) {
    fs::create_directories(frames_);
}

Session::~Session() = default;

void Session::fail(const std::string& message) {
    ++errors_;
    err_ << "rockdem: line " << line_ << ": " << message << "\n";
}

void Session::load(const std::string& file) {
    auto s = std::make_unique<Scenario>(load_scenario(file, parse_assignments(overrides_, "set")));
    if (!s->specimen.is_assembly())
        throw std::runtime_error(file + ": the session runs assemblies; run a micromodel preset with `rockdem run`");
    file_ = file;
    scenario_ = std::move(s);
    reset();
}

void Session::reset() {
    if (!scenario_) throw std::runtime_error("no scenario loaded: load PRESET.json");
    test_.reset();
    built_ = std::make_unique<BuiltSpecimen>(build_specimen(*scenario_, 0));
    test_ = std::make_unique<sim::UniaxialTest>(built_->assembly, scenario_->material.contact, solver_choice(*scenario_),
                                                scenario_->test.uniaxial, built_->frame);
    paused_ = true;
    status_ = "ready";
}

void Session::advance(std::int64_t steps, double to_strain, bool to_failure) {
    if (!test_) throw std::runtime_error("no scenario loaded: load PRESET.json");
    paused_ = false;
    for (std::int64_t k = 0; (steps < 0 || k < steps) && !test_->stopped(); ++k) {
        if (to_strain > 0.0 && std::abs(test_->current().strain) >= to_strain) break;
        test_->step();
        if (!to_failure && steps < 0 && to_strain <= 0.0) break;
    }
    status_ = test_->stopped() ? "stopped: " + test_->so_far().stopped_because : "running";
}

bool Session::execute(const std::string& raw) {
    ++line_;
    const std::string line = raw.substr(0, raw.find('#'));  // '#' starts a comment
    const std::vector<std::string> w = words(line);
    if (w.empty()) return true;
    const std::string& command = w[0];
    try {
        if (command == "quit" || command == "exit") return false;
        if (command == "help") {
            out_ << help_text();
        } else if (command == "load") {
            if (w.size() != 2) throw std::runtime_error("usage: load PRESET.json");
            load(w[1]);
        } else if (command == "set") {
            if (w.size() != 2 || w[1].find('=') == std::string::npos) throw std::runtime_error("usage: set PATH=VALUE");
            if (file_.empty()) throw std::runtime_error("no scenario loaded: load PRESET.json");
            overrides_.push_back(w[1]);
            try {
                load(file_);
            } catch (...) {
                overrides_.pop_back();  // the session keeps its last valid scenario
                throw;
            }
        } else if (command == "reset") {
            reset();
        } else if (command == "step") {
            if (w.size() != 2) throw std::runtime_error("usage: step N");
            const double n = number(w[1], "a number of steps");
            if (n < 1 || n > 1e9 || n != std::floor(n)) throw std::runtime_error("expected a whole number of steps in [1, 1e9], found " + w[1]);
            advance(std::int64_t(n), 0.0, false);
        } else if (command == "run") {
            if (w.size() == 2 && w[1] == "failure") advance(-1, 0.0, true);
            else if (w.size() == 3 && w[1] == "strain") {
                const double s = number(w[2], "a strain");
                if (s <= 0.0) throw std::runtime_error("expected a strain > 0, found " + w[2]);
                advance(-1, s, true);
            } else throw std::runtime_error("usage: run strain S | run failure");
        } else if (command == "pause") {
            paused_ = true;
            status_ = "paused";
        } else if (command == "view") {
            if (w.size() != 2 || (w[1] != "workbench" && w[1] != "packing" && w[1] != "curve"))
                throw std::runtime_error("usage: view workbench|packing|curve");
            view_ = w[1];
        } else if (command == "field") {
            if (w.size() != 2) throw std::runtime_error("usage: field none|axial_stress|displacement|rotation|damage");
            style_.field = field_of(w[1]);
        } else if (command == "magnify") {
            if (w.size() != 2) throw std::runtime_error("usage: magnify M");
            const double m = number(w[1], "a magnification");
            if (m < 1.0 || m > 1e6) throw std::runtime_error("expected a magnification in [1, 1e6], found " + w[1]);
            style_.magnification = m;
        } else if (command == "zoom") {
            if (w.size() != 2) throw std::runtime_error("usage: zoom F");
            const double z = number(w[1], "a zoom factor");
            if (z < 1.0 || z > 1000.0) throw std::runtime_error("expected a zoom factor in [1, 1000], found " + w[1]);
            zoom_ = z;
            if (z == 1.0) pan_x_ = pan_y_ = 0.0;
        } else if (command == "pan") {
            if (w.size() != 3) throw std::runtime_error("usage: pan DX DY (mm)");
            pan_x_ += number(w[1], "DX in mm") * 1e-3;
            pan_y_ += number(w[2], "DY in mm") * 1e-3;
        } else if (command == "snapshot") {
            if (w.size() != 2) throw std::runtime_error("usage: snapshot FILE.png");
            write_file_atomically(w[1], render::encode_png(render()));
            out_ << "snapshot: " << w[1] << "\n";
        } else {
            const std::string near = nearest_name(command, commands);
            throw std::runtime_error("unknown command \"" + command + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                     "; help lists them");
        }
    } catch (const std::exception& e) {
        fail(e.what());
    }
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", frame_++);
    last_frame_ = frames_ / name;
    write_file_atomically(last_frame_, render::encode_png(render()));
    out_ << last_frame_.string() << "\n";
    return true;
}

render::Image Session::render() {
    ImDrawList* list = canvas_.begin();
    const auto window = [](const char* title, float y, float h) {
        ImGui::SetNextWindowPos(ImVec2(8, y), ImGuiCond_Always);
        ImGui::SetNextWindowSize(ImVec2(panel - 16, h), ImGuiCond_Always);
        ImGui::Begin(title, nullptr, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
    };
    window("Scenario", 8, 330);
    if (scenario_) {
        const Scenario& s = *scenario_;
        const sim::ContactParams& p = s.material.contact;
        ImGui::TextWrapped("%s", s.name.c_str());
        ImGui::Separator();
        ImGui::Text("%s, %s", s.material.rock.c_str(), kind_name(s.test.kind).c_str());
        ImGui::Text("%s packing %d x %d, R %.3g mm", kind_name(s.specimen.kind).c_str(), s.specimen.columns, s.specimen.rows, s.specimen.radius * 1e3);
        ImGui::Text("%zu disks, %zu contacts", built_->assembly.disks.size(), built_->assembly.contacts.size());
        ImGui::Separator();
        ImGui::Text("E_n %.4g GPa   E_t %.4g GPa", p.normal_modulus / 1e9, p.tangential_modulus / 1e9);
        ImGui::Text("tension %.4g MPa, b4 %.4g", p.tension_strength / 1e6, p.tension.b4);
        ImGui::Text("compression %.4g MPa", p.compression_strength / 1e6);
        ImGui::Text("c %.3g MPa, eta %.3g", p.cohesion / 1e6, p.friction);
        ImGui::Text("g_n,crit %.3g mm  g_t,crit %.3g mm", p.normal_cutoff * 1e3, p.tangential_cutoff * 1e3);
        ImGui::Text("strain rate %.3g /s", s.test.uniaxial.strain_rate);
        for (const std::string& o : overrides_) ImGui::TextWrapped("set %s", o.c_str());
    } else {
        ImGui::TextWrapped("load PRESET.json to start");
    }
    ImGui::End();
    window("Run", 346, 250);
    ImGui::TextWrapped("%s%s", paused_ && test_ && !test_->stopped() ? "paused - " : "", status_.c_str());
    if (test_) {
        const sim::MacroRow& now = test_->current();
        ImGui::Separator();
        ImGui::Text("step %lld   time %.4g ms", static_cast<long long>(now.step), now.time * 1e3);
        ImGui::Text("strain %.4f permille", now.strain * 1e3);
        ImGui::Text("stress %.4f MPa", now.stress / 1e6);
    }
    ImGui::Separator();
    ImGui::TextWrapped("step N, run strain S, run failure, pause, reset, view, field, zoom, pan, snapshot, help");
    ImGui::End();
    window("Metrics", 604, 348);
    if (test_) {
        const sim::UniaxialResult& r = test_->so_far();
        const sim::MacroRow& now = test_->current();
        ImGui::Text("peak %.4f MPa at %.4f permille", r.peak.stress / 1e6, r.peak.strain * 1e3);
        const LoadingCurve curve = in_loading_sense(r.rows, loading_sign(*scenario_));
        const sim::CurveMetrics m = sim::measure_curve(curve.strain, curve.stress);
        if (m.young_modulus) ImGui::Text("E (10-40 %% of peak) %.4g GPa", *m.young_modulus / 1e9);
        ImGui::Text("yielded %lld  softened %lld", static_cast<long long>(now.yielded), static_cast<long long>(now.softened));
        ImGui::Text("broken: tension %lld, shear %lld", static_cast<long long>(now.broken_tension), static_cast<long long>(now.broken_shear));
        ImGui::Text("re-closed %lld", static_cast<long long>(now.reclosed));
        if (!r.rows.empty()) ImGui::Text("kinetic-energy ratio %.2g", r.rows.back().kinetic_ratio);
        if (r.first_crack.step >= 0) ImGui::Text("first crack at %.4f permille", r.first_crack.strain * 1e3);
    }
    ImGui::End();

    if (built_) {
        const sim::Disks& d = built_->assembly.disks;
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (std::size_t k = 0; k < d.size(); ++k) {
            x0 = std::min(x0, d.x0[k] - d.radius[k]);
            x1 = std::max(x1, d.x0[k] + d.radius[k]);
            y0 = std::min(y0, d.y0[k] - d.radius[k]);
            y1 = std::max(y1, d.y0[k] + d.radius[k]);
        }
        const double cx = 0.5 * (x0 + x1) + pan_x_, cy = 0.5 * (y0 + y1) + pan_y_;
        const double hw = 0.5 * (x1 - x0) / zoom_, hh = 0.5 * (y1 - y0) / zoom_;
        render::PackingStyle style = style_;
        if (zoom_ > 1.0 || pan_x_ != 0.0 || pan_y_ != 0.0) {
            style.view_x0 = cx - hw;
            style.view_x1 = cx + hw;
            style.view_y0 = cy - hh;
            style.view_y1 = cy + hh;
        }
        const sim::MacroRow& now = test_->current();
        char title[160];
        std::snprintf(title, sizeof title, "step %lld  ·  ε %.3f ‰  ·  σ %.3f MPa", static_cast<long long>(now.step), now.strain * 1e3,
                      now.stress / 1e6);
        style.title = title;
        const float right = float(width);
        if (view_ != "curve")
            render::draw_packing(canvas_, list, ImVec2(panel, 0), ImVec2(view_ == "packing" ? right : 0.66f * right, float(height)),
                                 built_->assembly, style);
        if (view_ != "packing") {
            render::PlotSpec plot;
            plot.title = "stress–strain";
            plot.x_label = "strain (‰)";
            plot.y_label = "stress (MPa)";
            // In the loading sense, as the run's own frames draw it (a compression curve positive).
            const double sign = loading_sign(*scenario_);
            std::vector<sim::MacroRow> rows = test_->so_far().rows;
            rows.push_back(now);
            render::Series s = curve_series(rows, sign, scenario_->name, render::Series{}.color);
            plot.series.push_back(s);
            plot.markers.push_back({sign * now.strain * 1e3, sign * now.stress / 1e6, "now"});
            const ImVec2 from(view_ == "curve" ? panel : 0.66f * right, 0), to(right, view_ == "curve" ? float(height) : 0.5f * height);
            render::draw_plot(list, canvas_.fonts(), from, to, plot);
        }
    }
    return canvas_.finish(IM_COL32(246, 246, 246, 255));
}

int workbench_command(const WorkbenchOptions& options) {
    Session session(options.frames, std::cout, std::cerr);
    const bool from_script = !options.script.empty();
    std::ifstream script;
    if (from_script) {
        script.open(options.script);
        if (!script) throw std::runtime_error(options.script + ": cannot open the script");
    }
    std::istream& in = from_script ? static_cast<std::istream&>(script) : std::cin;
    if (!options.preset.empty()) session.execute("load " + options.preset);
    const bool prompt = !from_script && isatty(0);
    if (prompt) std::cout << "rockdem workbench: " << Session::help_text();
    for (std::string line;;) {
        if (prompt) std::cout << "rockdem> " << std::flush;
        if (!std::getline(in, line)) break;
        if (!session.execute(line)) break;
    }
    return session.errors() > 0 && from_script ? 1 : 0;
}

}  // namespace rockdem::workbench
