#include "workbench/live/session.h"

#include "workbench/output/figures.h"
#include "workbench/system/output_files.h"
#include "workbench/preset/preset_reader.h"
#include "workbench/preset/parameters.h"
#include "render/plot.h"
#include "render/png.h"
#include "sim/lab/curve_metrics.h"
#include "workbench/preset/scenario_reader.h"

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
    require_laboratory_test(*scenario_, "the interactive session");
    built_ = std::make_unique<BuiltSpecimen>(build_specimen(*scenario_, 0));
    test_ = std::make_unique<sim::UniaxialTest>(built_->assembly, contact_choice(*scenario_, 0), solver_choice(*scenario_),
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

std::optional<SessionCommand> parse_session_command(const std::string& raw) {
    using Verb = SessionCommand::Verb;
    const std::string line = raw.substr(0, raw.find('#'));  // '#' starts a comment
    const std::vector<std::string> w = words(line);
    if (w.empty()) return std::nullopt;
    const std::string& command = w[0];
    SessionCommand c;
    const auto argument = [&](std::size_t n, const char* usage) {
        if (w.size() != n + 1) throw std::runtime_error(std::string("usage: ") + usage);
    };
    if (command == "quit" || command == "exit") {
        c.verb = Verb::quit;
    } else if (command == "help") {
        c.verb = Verb::help;
    } else if (command == "load") {
        argument(1, "load PRESET.json");
        c = {Verb::load, w[1]};
    } else if (command == "set") {
        if (w.size() != 2 || w[1].find('=') == std::string::npos) throw std::runtime_error("usage: set PATH=VALUE");
        c = {Verb::set, w[1]};
    } else if (command == "reset") {
        c.verb = Verb::reset;
    } else if (command == "step") {
        argument(1, "step N");
        c = {Verb::step, "", number(w[1], "a number of steps")};
        if (c.value < 1 || c.value > 1e9 || c.value != std::floor(c.value))
            throw std::runtime_error("expected a whole number of steps in [1, 1e9], found " + w[1]);
    } else if (command == "run") {
        if (w.size() == 2 && w[1] == "failure") {
            c.verb = Verb::run_failure;
        } else if (w.size() == 3 && w[1] == "strain") {
            c = {Verb::run_strain, "", number(w[2], "a strain")};
            if (c.value <= 0.0) throw std::runtime_error("expected a strain > 0, found " + w[2]);
        } else {
            throw std::runtime_error("usage: run strain S | run failure");
        }
    } else if (command == "pause") {
        c.verb = Verb::pause;
    } else if (command == "view") {
        if (w.size() != 2 || (w[1] != "workbench" && w[1] != "packing" && w[1] != "curve"))
            throw std::runtime_error("usage: view workbench|packing|curve");
        c = {Verb::view, w[1]};
    } else if (command == "field") {
        argument(1, "field none|axial_stress|displacement|rotation|damage");
        field_of(w[1]);
        c = {Verb::field, w[1]};
    } else if (command == "magnify") {
        argument(1, "magnify M");
        c = {Verb::magnify, "", number(w[1], "a magnification")};
        if (c.value < 1.0 || c.value > 1e6) throw std::runtime_error("expected a magnification in [1, 1e6], found " + w[1]);
    } else if (command == "zoom") {
        argument(1, "zoom F");
        c = {Verb::zoom, "", number(w[1], "a zoom factor")};
        if (c.value < 1.0 || c.value > 1000.0) throw std::runtime_error("expected a zoom factor in [1, 1000], found " + w[1]);
    } else if (command == "pan") {
        argument(2, "pan DX DY (mm)");
        c = {Verb::pan, "", number(w[1], "DX in mm"), number(w[2], "DY in mm")};
    } else if (command == "snapshot") {
        argument(1, "snapshot FILE.png");
        c = {Verb::snapshot, w[1]};
    } else {
        const std::string near = nearest_name(command, commands);
        throw std::runtime_error("unknown command \"" + command + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                 "; help lists them");
    }
    return c;
}

bool Session::execute(const std::string& raw) {
    using Verb = SessionCommand::Verb;
    ++line_;
    try {
        const std::optional<SessionCommand> parsed = parse_session_command(raw);
        if (!parsed) return true;
        const SessionCommand& c = *parsed;
        switch (c.verb) {
            case Verb::quit: return false;
            case Verb::help: out_ << help_text(); break;
            case Verb::load: load(c.text); break;
            case Verb::set:
                if (file_.empty()) throw std::runtime_error("no scenario loaded: load PRESET.json");
                overrides_.push_back(c.text);
                try {
                    load(file_);
                } catch (...) {
                    overrides_.pop_back();  // the session keeps its last valid scenario
                    throw;
                }
                break;
            case Verb::reset: reset(); break;
            case Verb::step: advance(std::int64_t(c.value), 0.0, false); break;
            case Verb::run_failure: advance(-1, 0.0, true); break;
            case Verb::run_strain: advance(-1, c.value, true); break;
            case Verb::pause:
                paused_ = true;
                status_ = "paused";
                break;
            case Verb::view: view_ = c.text; break;
            case Verb::field: style_.field = field_of(c.text); break;
            case Verb::magnify: style_.magnification = c.value; break;
            case Verb::zoom:
                zoom_ = c.value;
                if (zoom_ == 1.0) pan_x_ = pan_y_ = 0.0;
                break;
            case Verb::pan:
                pan_x_ += c.value * 1e-3;
                pan_y_ += c.value2 * 1e-3;
                break;
            case Verb::snapshot:
                write_file_atomically(c.text, render::encode_png(render()));
                out_ << "snapshot: " << c.text << "\n";
                break;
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

RunViewLayout draw_run_views(render::Canvas& canvas, ImDrawList* list, float left, const Scenario& scenario, const sim::Assembly& assembly,
                             std::vector<sim::MacroRow> rows, const sim::MacroRow& now, const RunView& view,
                             const std::vector<render::Level>& levels) {
    const auto [x0, x1, y0, y1] = sim::initial_extent(assembly.model.disks);
    const double cx = 0.5 * (x0 + x1) + view.pan_x, cy = 0.5 * (y0 + y1) + view.pan_y;
    const double hw = 0.5 * (x1 - x0) / view.zoom, hh = 0.5 * (y1 - y0) / view.zoom;
    render::PackingStyle style = view.style;
    if (view.zoom > 1.0 || view.pan_x != 0.0 || view.pan_y != 0.0) {
        style.view_x0 = cx - hw;
        style.view_x1 = cx + hw;
        style.view_y0 = cy - hh;
        style.view_y1 = cy + hh;
    }
    char title[160];
    std::snprintf(title, sizeof title, "step %lld  ·  ε %.3f ‰  ·  σ %.3f MPa", static_cast<long long>(now.step), now.strain * 1e3,
                  now.stress / 1e6);
    style.title = title;
    const float right = float(canvas.width()), height = float(canvas.height());
    RunViewLayout layout;
    layout.packing_from = ImVec2(left, 0);
    layout.packing_to = ImVec2(view.view == "packing" ? right : 0.66f * right, height);
    // The packing fills its box at the view's aspect: metres per pixel along the tighter side.
    layout.metres_per_pixel = std::max(2.0 * hw / (layout.packing_to.x - layout.packing_from.x), 2.0 * hh / height);
    if (view.view != "curve") render::draw_packing(canvas, list, layout.packing_from, layout.packing_to, sim::ShownPacking(assembly), style);
    if (view.view != "packing") {
        render::PlotSpec plot;
        plot.title = "stress–strain";
        plot.x_label = "strain (‰)";
        plot.y_label = "stress (MPa)";
        // In the loading sense, as the run's own frames draw it (a compression curve positive).
        const double sign = loading_sign(scenario);
        rows.push_back(now);
        plot.series.push_back(curve_series(rows, sign, scenario.name, render::Series{}.color));
        plot.markers.push_back({sign * now.strain * 1e3, sign * now.stress / 1e6, "now"});
        plot.levels = levels;
        const ImVec2 from(view.view == "curve" ? left : 0.66f * right, 0), to(right, view.view == "curve" ? height : 0.5f * height);
        render::draw_plot(list, canvas.fonts(), from, to, plot);
    }
    return layout;
}

render::Image Session::render() {
    ImDrawList* list = canvas_.begin();
    const auto window = [](const char* title, float y, float h) {
        ImGui::SetNextWindowPos(ImVec2(8, y), ImGuiCond_Always);
        ImGui::SetNextWindowSize(ImVec2(panel - 16, h), ImGuiCond_Always);
        ImGui::Begin(title, nullptr, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
    };
    window("Scenario", 8, 420);
    if (scenario_) {
        const Scenario& s = *scenario_;
        ImGui::TextWrapped("%s", s.name.c_str());
        ImGui::Separator();
        ImGui::Text("%s, %s", s.material.rock.c_str(), kind_name(s.test.kind).c_str());
        ImGui::Text("%s packing %d x %d, R %.3g mm", kind_name(s.specimen.kind).c_str(), s.specimen.columns, s.specimen.rows, s.specimen.radius * 1e3);
        ImGui::Text("%zu disks, %zu contacts", built_->assembly.size(), built_->assembly.state.contacts.size());
        ImGui::Separator();
        for (const ShownBlock& block : shown_law(s)) {
            std::string values = block.block.substr(block.block.rfind('.') + 1) + ":";
            for (const std::string& v : block.values) values += "  " + v;
            ImGui::TextWrapped("%s", values.c_str());
        }
        ImGui::Text("strain rate %.3g /s", s.test.uniaxial.strain_rate);
        for (const std::string& o : overrides_) ImGui::TextWrapped("set %s", o.c_str());
    } else {
        ImGui::TextWrapped("load PRESET.json to start");
    }
    ImGui::End();
    window("Run", 436, 220);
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
    window("Metrics", 664, 288);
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
        const RunView view{view_, zoom_, pan_x_, pan_y_, style_};
        draw_run_views(canvas_, list, panel, *scenario_, built_->assembly, test_->so_far().rows, test_->current(), view, {});
    }
    return canvas_.finish(IM_COL32(246, 246, 246, 255));
}

}  // namespace rockdem::workbench
