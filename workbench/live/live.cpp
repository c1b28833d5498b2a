#include "workbench/live/live.h"

#include "workbench/run/assembly_run.h"
#include "workbench/preset/preset_files.h"
#include "workbench/system/output_files.h"
#include "workbench/preset/parameters.h"
#include "workbench/preset/preset_reader.h"
#include "render/png.h"
#include "workbench/system/formatting.h"
#include "sim/lab/curve_metrics.h"
#include "workbench/studies/sweep.h"
#include "workbench/preset/scenario_reader.h"
#include "workbench/output/run_folder.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rockdem::workbench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr float panel_width = 390.0f;
constexpr auto publish_every = std::chrono::milliseconds(30);  // the simulation's news, at most this often
constexpr auto step_slice = std::chrono::milliseconds(15);     // steps between looks at its commands
constexpr auto move_grace = std::chrono::milliseconds(8);      // a lone pointer move waits this long for company
constexpr int jpeg_quality = 80;

// The keys ImGui 1.86 is told about, by the browser's KeyboardEvent.key, and their IO index.
const std::vector<std::pair<std::string, ImGuiKey>>& known_keys() {
    static const std::vector<std::pair<std::string, ImGuiKey>> keys = {
        {"Tab", ImGuiKey_Tab},       {"ArrowLeft", ImGuiKey_LeftArrow}, {"ArrowRight", ImGuiKey_RightArrow},
        {"ArrowUp", ImGuiKey_UpArrow}, {"ArrowDown", ImGuiKey_DownArrow}, {"Home", ImGuiKey_Home},
        {"End", ImGuiKey_End},       {"Delete", ImGuiKey_Delete},     {"Backspace", ImGuiKey_Backspace},
        {"Enter", ImGuiKey_Enter},   {"Escape", ImGuiKey_Escape},     {"a", ImGuiKey_A},
        {"c", ImGuiKey_C},           {"v", ImGuiKey_V},               {"x", ImGuiKey_X},
        {"z", ImGuiKey_Z}};
    return keys;
}

int key_index(const std::string& key) {
    const auto& keys = known_keys();
    for (std::size_t k = 0; k < keys.size(); ++k)
        if (keys[k].first == key) return int(k) + 1;
    return 0;
}

float finite_number(const json& e, const char* key, float low, float high) {
    const auto it = e.find(key);
    if (it == e.end() || !it->is_number()) throw std::invalid_argument(std::string("an event lacks the number \"") + key + "\"");
    const double v = it->get<double>();
    if (!std::isfinite(v) || v < low || v > high)
        throw std::invalid_argument(std::string("\"") + key + "\" " + format_number(v) + " is outside [" + format_number(low) + ", " +
                                    format_number(high) + "]");
    return float(v);
}

// A key's optional flag: absent is false, anything but true or false refused (a raw type error
// of the JSON library answered HTTP 500 with no reason).
bool flag(const json& e, const char* key) {
    const auto it = e.find(key);
    if (it == e.end()) return false;
    if (!it->is_boolean()) throw std::invalid_argument(std::string("\"") + key + "\" is " + it->dump() + ", expected true or false");
    return it->get<bool>();
}

std::string short_text(const json& e, const char* key) {
    const auto it = e.find(key);
    if (it == e.end() || !it->is_string()) throw std::invalid_argument(std::string("an event lacks the text \"") + key + "\"");
    std::string text = it->get<std::string>();
    if (text.size() > 32) throw std::invalid_argument(std::string("\"") + key + "\" is longer than 32 bytes");
    return text;
}

}  // namespace

std::vector<InputEvent> parse_input_events(const std::string& body, int width, int height) {
    const json document = json::parse(body, nullptr, false);
    if (document.is_discarded()) throw std::invalid_argument("the body is not JSON");
    if (!document.is_object() || !document.contains("events") || !document["events"].is_array())
        throw std::invalid_argument("expected {\"events\": [...]}");
    const json& list = document["events"];
    if (list.size() > 512) throw std::invalid_argument("more than 512 events in one post");
    std::vector<InputEvent> events;
    for (const json& e : list) {
        if (!e.is_object()) throw std::invalid_argument("an event is not an object");
        const std::string type = short_text(e, "type");
        InputEvent ev;
        if (type == "move" || type == "down" || type == "up") {
            ev.kind = type == "move" ? InputEvent::Kind::move : type == "down" ? InputEvent::Kind::down : InputEvent::Kind::up;
            ev.x = finite_number(e, "x", 0.0f, float(width));
            ev.y = finite_number(e, "y", 0.0f, float(height));
            if (type != "move") ev.button = int(finite_number(e, "button", 0, 2));
        } else if (type == "wheel") {
            ev.kind = InputEvent::Kind::wheel;
            ev.wheel = finite_number(e, "delta", -100.0f, 100.0f);
        } else if (type == "key_down" || type == "key_up") {
            ev.kind = type == "key_down" ? InputEvent::Kind::key_down : InputEvent::Kind::key_up;
            ev.key = short_text(e, "key");
            ev.ctrl = flag(e, "ctrl");
            ev.shift = flag(e, "shift");
        } else if (type == "text") {
            ev.kind = InputEvent::Kind::text;
            ev.text = short_text(e, "text");
        } else {
            throw std::invalid_argument("unknown event type \"" + type + "\" (move, down, up, wheel, key_down, key_up, text)");
        }
        events.push_back(std::move(ev));
    }
    return events;
}

LiveWorkbench::LiveWorkbench(const std::string& preset, fs::path out, int width, int height)
    : width_(width), height_(height), out_(std::move(out)), canvas_(width, height) {
    for (const fs::path& file : preset_files(bundled_preset_dir()))
        if (load_scenario(file.string()).specimen.is_assembly()) presets_.push_back(file.string());
    const Scenario first = load_scenario(preset);  // a bad preset is refused before any thread starts
    if (!first.specimen.is_assembly())
        throw std::runtime_error(preset + ": the live workbench runs packings; run a micromodel preset with `rockdem run`");
    fs::create_directories(out_);
    commands_.push_back({SimCommand::Kind::load, preset});
    simulation_ = std::thread([this] { simulate(); });
    ui_ = std::thread([this] { draw(); });
}

LiveWorkbench::~LiveWorkbench() {
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
    }
    sim_wake_.notify_all();
    ui_wake_.notify_all();
    frame_ready_.notify_all();
    simulation_.join();
    ui_.join();
    if (writer_.joinable()) writer_.join();
}

void LiveWorkbench::command(SimCommand c) {
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        commands_.push_back(std::move(c));
    }
    sim_wake_.notify_all();
}

// The simulation thread: commands first, then steps in slices while running, publishing a copy
// of what it has at most every `publish_every` (and at once when something changed).
void LiveWorkbench::simulate() {
    std::string file;
    std::vector<std::string> overrides;
    std::shared_ptr<const Scenario> scenario;
    std::unique_ptr<BuiltSpecimen> built;
    std::unique_ptr<sim::UniaxialTest> test;
    enum class Mode { paused, to_failure, to_strain, steps } mode = Mode::paused;
    double target_strain = 0;
    std::int64_t steps_left = 0;
    std::string status = "loading", error;
    std::uint64_t version = 0;
    auto last_publish = std::chrono::steady_clock::now() - publish_every;
    const auto rebuild = [&](const std::string& preset, const std::vector<std::string>& with) {
        auto s = std::make_shared<const Scenario>(load_scenario(preset, parse_assignments(with, "set")));
        if (!s->specimen.is_assembly()) throw std::runtime_error(preset + ": the live workbench runs packings");
        require_laboratory_test(*s, "the live workbench");
        auto b = std::make_unique<BuiltSpecimen>(build_specimen(*s, 0));
        test.reset();
        built = std::move(b);
        scenario = std::move(s);
        file = preset;
        overrides = with;
        test = std::make_unique<sim::UniaxialTest>(built->assembly, contact_choice(*scenario, 0), solver_choice(*scenario),
                                                   scenario->test.uniaxial, built->frame);
        mode = Mode::paused;
        status = "ready";
    };
    for (;;) {
        std::deque<SimCommand> todo;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            sim_wake_.wait(lock, [&] { return stopping_ || !commands_.empty() || (mode != Mode::paused && test && !test->stopped()); });
            if (stopping_) return;
            todo.swap(commands_);
        }
        bool changed = !todo.empty();
        for (const SimCommand& c : todo) {
            try {
                error.clear();
                switch (c.kind) {
                    case SimCommand::Kind::load: rebuild(c.text, {}); break;
                    case SimCommand::Kind::set: {
                        std::vector<std::string> with = overrides;
                        with.push_back(c.text);
                        rebuild(file, with);  // the workbench keeps its last valid scenario on a refusal
                        break;
                    }
                    case SimCommand::Kind::reset: rebuild(file, overrides); break;
                    case SimCommand::Kind::run_failure: mode = Mode::to_failure; break;
                    case SimCommand::Kind::run_strain:
                        mode = Mode::to_strain;
                        target_strain = c.value;
                        break;
                    case SimCommand::Kind::step:
                        mode = Mode::steps;
                        steps_left = std::int64_t(c.value);
                        break;
                    case SimCommand::Kind::pause:
                        mode = Mode::paused;
                        if (status == "running") status = "paused";  // no slice runs to say so
                        break;
                }
            } catch (const std::exception& e) {
                error = e.what();
            }
        }
        if (test && mode != Mode::paused && !test->stopped()) {
            status = "running";
            const auto slice_end = std::chrono::steady_clock::now() + step_slice;
            while (mode != Mode::paused && !test->stopped() && std::chrono::steady_clock::now() < slice_end) {
                if (mode == Mode::to_strain && std::abs(test->current().strain) >= target_strain) {
                    mode = Mode::paused;
                    break;
                }
                test->step();
                if (mode == Mode::steps && --steps_left <= 0) mode = Mode::paused;
            }
            if (test->stopped()) status = "stopped: " + test->so_far().stopped_because;
            else if (mode == Mode::paused) status = "paused";
            changed = true;
        }
        const auto now = std::chrono::steady_clock::now();
        if (!changed || (now - last_publish < publish_every && mode != Mode::paused && test && !test->stopped())) continue;
        last_publish = now;
        auto view = std::make_shared<View>();
        view->scenario = scenario;
        view->overrides = overrides;
        if (test) {
            view->assembly = built->assembly;
            view->rows = test->so_far().rows;
            view->now = test->current();
            view->peak = test->so_far().peak;
            view->first_crack = test->so_far().first_crack;
            view->stopped = test->stopped();
        }
        view->running = mode != Mode::paused && test && !test->stopped();
        view->status = status;
        view->error = error;
        view->version = ++version;
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            view_ = std::move(view);
        }
        ui_wake_.notify_all();
    }
}

std::optional<std::uint64_t> LiveWorkbench::post(std::vector<InputEvent> events) {
    std::uint64_t first = 0;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (events_.size() + events.size() > max_waiting_events) return std::nullopt;
        first = events_posted_ + 1;
        events_posted_ += events.size();
        const auto now = std::chrono::steady_clock::now();
        for (InputEvent& e : events) {
            e.received = now;
            events_.push_back(std::move(e));
        }
    }
    ui_wake_.notify_all();
    return first;
}

void LiveWorkbench::on_new_frame(std::function<void()> notify) {
    const std::lock_guard<std::mutex> lock(mutex_);
    notify_new_frame_ = std::move(notify);
}

std::shared_ptr<const LiveFrame> LiveWorkbench::frame_after(std::uint64_t after, std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lock(mutex_);
    frame_ready_.wait_for(lock, wait, [&] { return stopping_ || (frame_ && frame_->id > after); });
    if (frame_) taken_ = std::max(taken_, frame_->id);
    ui_wake_.notify_all();  // the page is ready for the next one
    return frame_;
}

// The UI thread: a frame whenever input waits, or the page has taken the last frame and the
// simulation has news; otherwise asleep. So frames are never queued: news the page could not
// take yet is folded into the next frame.
void LiveWorkbench::draw() {
    for (;;) {
        std::shared_ptr<const View> view;
        std::vector<InputEvent> events;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            ui_wake_.wait(lock, [&] {
                const bool news = view_ && view_->version != drawn_version_ && (!frame_ || taken_ >= frame_->id);
                return stopping_ || !events_.empty() || news || (view_ && !frame_);
            });
            if (stopping_) return;
            // A pointer move is often followed at once by a press (a click, a drag's start): wait a
            // moment for it, so the press does not queue behind a frame drawn for the move alone.
            const auto only_moves = [&] {
                return !events_.empty() && std::all_of(events_.begin(), events_.end(), [](const InputEvent& e) { return e.kind == InputEvent::Kind::move; });
            };
            if (only_moves()) ui_wake_.wait_for(lock, move_grace, [&] { return stopping_ || !only_moves(); });
            view = view_;
            // Input up to the first button or key change: a press and its release need frames of
            // their own, or ImGui sees neither.
            while (!events_.empty()) {
                events.push_back(events_.front());
                events_.pop_front();
                ++events_taken_;
                const InputEvent::Kind k = events.back().kind;
                if (k != InputEvent::Kind::move && k != InputEvent::Kind::wheel && k != InputEvent::Kind::text) break;
            }
        }
        if (!view) continue;
        drawn_version_ = view->version;
        std::function<void()> notify;
        auto frame = std::make_shared<LiveFrame>();
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            frame->events_seen = events_taken_;
        }
        const auto start = std::chrono::steady_clock::now();
        frame->image = render_frame(*view, events);
        const auto drawn = std::chrono::steady_clock::now();
        frame->jpeg = render::encode_jpeg(frame->image, jpeg_quality);
        frame->draw_ms = std::chrono::duration<double, std::milli>(drawn - start).count();
        frame->encode_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - drawn).count();
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            draw_ms_.push_back(frame->draw_ms + frame->encode_ms);
            if (draw_ms_.size() > 100) draw_ms_.pop_front();
            const auto first_input = std::find_if(events.begin(), events.end(), [](const InputEvent& e) { return e.kind != InputEvent::Kind::move; });
            if (first_input != events.end()) {
                input_ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - first_input->received).count());
                if (input_ms_.size() > 100) input_ms_.pop_front();
            }
            frame->id = (frame_ ? frame_->id : 0) + 1;
            frame_ = std::move(frame);
            rects_ = drawn_rects_;
            drawn_view_ = run_view_;
            notify = notify_new_frame_;
        }
        frame_ready_.notify_all();
        if (notify) notify();
    }
}

render::Image LiveWorkbench::render_frame(const View& view, std::vector<InputEvent>& events) {
    ImDrawList* list = canvas_.begin([&](ImGuiIO& io) {
        for (std::size_t k = 0; k < known_keys().size(); ++k) io.KeyMap[known_keys()[k].second] = int(k) + 1;
        for (const InputEvent& e : events) {
            switch (e.kind) {
                case InputEvent::Kind::move: io.MousePos = ImVec2(e.x, e.y); break;
                case InputEvent::Kind::down:
                case InputEvent::Kind::up:
                    io.MousePos = ImVec2(e.x, e.y);
                    io.MouseDown[e.button] = e.kind == InputEvent::Kind::down;
                    break;
                case InputEvent::Kind::wheel: io.MouseWheel += e.wheel; break;
                case InputEvent::Kind::key_down:
                case InputEvent::Kind::key_up:
                    if (const int k = key_index(e.key)) io.KeysDown[k] = e.kind == InputEvent::Kind::key_down;
                    io.KeyCtrl = e.ctrl;
                    io.KeyShift = e.shift;
                    break;
                case InputEvent::Kind::text: io.AddInputCharactersUTF8(e.text.c_str()); break;
            }
        }
    });
    drawn_rects_.clear();
    widgets(view);
    if (view.scenario && view.assembly.size() > 0) {
        std::vector<render::Level> levels;
        if (const auto t = view.scenario->targets.find("peak_stress_pa"); t != view.scenario->targets.end())
            levels.push_back({t->second / 1e6, "laboratory peak"});
        const RunViewLayout layout = draw_run_views(canvas_, list, panel_width, *view.scenario, view.assembly, view.rows, view.now, run_view_, levels);
        // Zoom with the wheel and pan by dragging, on the packing (not over a panel).
        const ImGuiIO& io = ImGui::GetIO();
        const bool over = io.MousePos.x >= layout.packing_from.x && io.MousePos.x < layout.packing_to.x && io.MousePos.y >= layout.packing_from.y &&
                          io.MousePos.y < layout.packing_to.y && !io.WantCaptureMouse && run_view_.view != "curve";
        if (over && io.MouseWheel != 0.0f) run_view_.zoom = std::clamp(run_view_.zoom * std::pow(1.25, double(io.MouseWheel)), 1.0, 1000.0);
        // A drag's last moves may come in the frame of its release: pan by them first.
        if (dragging_) {
            run_view_.pan_x -= double(io.MouseDelta.x) * layout.metres_per_pixel;
            run_view_.pan_y += double(io.MouseDelta.y) * layout.metres_per_pixel;
        }
        if (over && io.MouseClicked[0]) dragging_ = true;
        if (!io.MouseDown[0]) dragging_ = false;
        drawn_rects_["packing"] = {layout.packing_from.x, layout.packing_from.y, layout.packing_to.x, layout.packing_to.y};
    }
    return canvas_.finish(IM_COL32(246, 246, 246, 255));
}

std::shared_ptr<const LiveFrame> LiveWorkbench::latest_frame() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return frame_;
}

void LiveWorkbench::remember(const std::string& name) {
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    drawn_rects_[name] = {a.x, a.y, b.x, b.y};
}

void LiveWorkbench::widgets(const View& view) {
    const auto window = [](const char* title, float y, float h) {
        ImGui::SetNextWindowPos(ImVec2(6, y), ImGuiCond_Always);
        ImGui::SetNextWindowSize(ImVec2(panel_width - 12, h), ImGuiCond_Always);
        ImGui::Begin(title, nullptr, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
    };
    const float h = float(height_);
    window("Run", 6, 0.24f * h);
    if (ImGui::Button("Run")) command({SimCommand::Kind::run_failure});
    remember("Run");
    ImGui::SameLine();
    if (ImGui::Button("Pause")) command({SimCommand::Kind::pause});
    remember("Pause");
    ImGui::SameLine();
    if (ImGui::Button("Reset")) command({SimCommand::Kind::reset});
    remember("Reset");
    ImGui::SameLine();
    if (ImGui::Button("Step")) command({SimCommand::Kind::step, "", double(step_count_)});
    remember("Step");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    ImGui::InputInt("##steps", &step_count_, 0);
    step_count_ = std::clamp(step_count_, 1, 1000000000);
    if (ImGui::Button("Run to strain")) command({SimCommand::Kind::run_strain, "", strain_target_});
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    ImGui::InputDouble("##strain", &strain_target_, 0, 0, "%.4g");
    strain_target_ = std::clamp(strain_target_, 1e-7, 1.0);
    ImGui::TextWrapped("%s%s%s", view.status.c_str(), view.error.empty() ? "" : ": ", view.error.c_str());
    remember("status");
    int field = int(run_view_.style.field);
    const std::vector<std::string>& fields = render::field_keys();
    ImGui::SetNextItemWidth(170);
    if (ImGui::BeginCombo("field", fields[std::size_t(field)].c_str())) {
        for (std::size_t k = 0; k < fields.size(); ++k)
            if (ImGui::Selectable(fields[k].c_str(), int(k) == field)) render::parse_field(fields[k], run_view_.style.field);
        ImGui::EndCombo();
    }
    float magnification = float(run_view_.style.magnification);
    ImGui::SetNextItemWidth(170);
    if (ImGui::SliderFloat("magnify", &magnification, 1.0f, 1000.0f, "%.0f x", ImGuiSliderFlags_Logarithmic))
        run_view_.style.magnification = magnification;
    if (ImGui::Button("Save snapshot")) {
        if (const std::shared_ptr<const LiveFrame> frame = latest_frame()) {
            char name[40];
            std::snprintf(name, sizeof name, "snapshot_%05llu.png", static_cast<unsigned long long>(frame->id));
            std::string said = "saved " + (out_ / name).string();
            try {
                write_file_atomically(out_ / name, render::encode_png(frame->image));
            } catch (const std::exception& e) {  // a full disk: said on the panel, the session goes on
                said = std::string("save snapshot failed: ") + e.what();
            }
            const std::lock_guard<std::mutex> lock(mutex_);
            outputs_status_ = said;
        }
    }
    remember("Save snapshot");
    ImGui::SameLine();
    if (ImGui::Button("Write outputs")) write_outputs(view);
    remember("Write outputs");
    ImGui::SameLine();
    if (ImGui::Button("Whole packing")) run_view_.zoom = 1.0, run_view_.pan_x = run_view_.pan_y = 0.0;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (!outputs_status_.empty()) ImGui::TextWrapped("%s", outputs_status_.c_str());
    }
    ImGui::End();

    window("Measures", 0.24f * h + 10, 0.2f * h);
    if (view.scenario) {
        const LoadingCurve curve = in_loading_sense(view.rows, loading_sign(*view.scenario));
        const sim::CurveMetrics m = sim::measure_curve(curve.strain, curve.stress);
        ImGui::Text("step %lld, strain %.4f permille, stress %.4f MPa", static_cast<long long>(view.now.step), view.now.strain * 1e3,
                    view.now.stress / 1e6);
        ImGui::Text("peak %.4f MPa at %.4f permille", std::abs(view.peak.stress) / 1e6, std::abs(view.peak.strain) * 1e3);
        remember("peak");
        if (const auto t = view.scenario->targets.find("peak_stress_pa"); t != view.scenario->targets.end())
            ImGui::Text("laboratory peak %.4g MPa", t->second / 1e6);
        if (m.young_modulus) ImGui::Text("E (10-40 %% of peak) %.4g GPa", *m.young_modulus / 1e9);
        ImGui::Text("yielded %lld  softened %lld", static_cast<long long>(view.now.yielded), static_cast<long long>(view.now.softened));
        ImGui::Text("broken: tension %lld, shear %lld", static_cast<long long>(view.now.broken_tension),
                    static_cast<long long>(view.now.broken_shear));
        if (view.first_crack.step >= 0) ImGui::Text("first crack at %.4f permille", std::abs(view.first_crack.strain) * 1e3);
    }
    ImGui::End();

    window("Preset and parameters", 0.44f * h + 14, 0.41f * h);
    if (view.scenario) {
        const Scenario& s = *view.scenario;
        const std::string current = fs::path(s.file).stem().string();
        ImGui::SetNextItemWidth(-1);
        if (ImGui::BeginCombo("##preset", current.c_str())) {
            for (const std::string& p : presets_)
                if (ImGui::Selectable(fs::path(p).stem().string().c_str(), p == s.file)) command({SimCommand::Kind::load, p});
            ImGui::EndCombo();
        }
        remember("preset");
        ImGui::TextWrapped("%s, %s; %zu disks", s.material.rock.c_str(), kind_name(s.test.kind).c_str(), view.assembly.size());
        for (const std::string& o : view.overrides) ImGui::TextWrapped("set %s", o.c_str());
        ImGui::BeginChild("parameters");
        parameter_widgets(s);
        ImGui::EndChild();
    }
    ImGui::End();

    window("Console", 0.85f * h + 18, 0.15f * h - 24);
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputTextWithHint("##console", "help, set PATH=VALUE, step N, run failure, field damage, zoom 2 …", console_line_.data(),
                                 console_line_.size(), ImGuiInputTextFlags_EnterReturnsTrue)) {
        const std::string reply = console(console_line_.data());
        console_line_.fill('\0');
        ImGui::SetKeyboardFocusHere(-1);
        const std::lock_guard<std::mutex> lock(mutex_);
        console_reply_ = reply;
    }
    remember("console");
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        ImGui::TextWrapped("%s", console_reply_.c_str());
    }
    ImGui::End();
}

void LiveWorkbench::parameter_widgets(const Scenario& scenario) {
    std::string block;
    bool open = false;
    for (const Parameter& p : parameters()) {
        const std::string head = p.path.substr(0, p.path.find('.'));
        if (head != "material" && head != "specimen" && head != "test" && head != "solver") continue;
        if (head != block) {
            block = head;
            open = ImGui::CollapsingHeader(head.c_str(), head == "material" ? ImGuiTreeNodeFlags_DefaultOpen : 0);
        }
        if (!open) continue;
        const std::string label = p.path.substr(head.size() + 1) + (p.range.unit[0] ? std::string(" (") + p.range.unit + ")" : "");
        const auto changed = [&](const json& value) { command({SimCommand::Kind::set, p.path + "=" + value.dump()}); };
        ImGui::PushID(p.path.c_str());
        if ((p.type == ParameterType::number || p.type == ParameterType::integer) && p.value) {
            const std::optional<double> held = p.value(scenario);
            if (!held) {
                ImGui::PopID();
                continue;
            }
            // While a widget is edited its value is the widget's; otherwise the scenario's.
            double value = editing_ == p.path ? editing_value_ : *held;
            const double low = std::isfinite(p.range.min) ? p.range.min : -1e300, high = std::isfinite(p.range.max) ? p.range.max : 1e300;
            const float speed = float(std::max(std::abs(*held), 1e-12) * 0.005);
            ImGui::SetNextItemWidth(150);
            if (p.type == ParameterType::integer) {
                int v = int(value);
                ImGui::DragInt(label.c_str(), &v, 0.2f, int(std::max(low, -1e9)), int(std::min(high, 1e9)));
                value = v;
            } else {
                ImGui::DragScalar(label.c_str(), ImGuiDataType_Double, &value, speed, &low, &high, "%.6g", ImGuiSliderFlags_AlwaysClamp);
            }
            remember(p.path);
            if (ImGui::IsItemActive()) {
                editing_ = p.path;
                editing_value_ = value;
            } else if (editing_ == p.path) {
                editing_.clear();
            }
            if (ImGui::IsItemDeactivatedAfterEdit() && value != *held && p.range.contains(value))
                changed(p.type == ParameterType::integer ? json(std::llround(value)) : json(value));
        } else if (p.type == ParameterType::choice && p.word) {
            // The scenario's word, also where the preset leaves the field to its default.
            const std::string word = p.word(scenario);
            ImGui::SetNextItemWidth(150);
            if (ImGui::BeginCombo(label.c_str(), word.c_str())) {
                for (const std::string& c : p.choices)
                    if (ImGui::Selectable(c.c_str(), c == word) && c != word) changed(c);
                ImGui::EndCombo();
            }
            remember(p.path);
        } else if (p.type == ParameterType::boolean && p.truth) {
            bool value = p.truth(scenario);
            if (ImGui::Checkbox(label.c_str(), &value)) changed(value);
            remember(p.path);
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: %s", p.path.c_str(), p.help.c_str());
        ImGui::PopID();
    }
}

void LiveWorkbench::write_outputs(const View& view) {
    if (!view.scenario) return;
    if (writing_) return;  // one at a time; the panel says where it is writing
    if (writer_.joinable()) writer_.join();
    writing_ = true;
    // The current settings run as `rockdem run` runs them, into a folder of its own.
    const Scenario scenario = *view.scenario;
    fs::path folder;
    try {
        folder = output_folder((out_ / scenario.name).string(), scenario.name, false);
    } catch (const std::exception& e) {  // every folder name taken, a full disk: said on the panel, the session goes on
        const std::lock_guard<std::mutex> lock(mutex_);
        outputs_status_ = std::string("write outputs failed: ") + e.what();
        writing_ = false;
        return;
    }
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        outputs_status_ = "writing outputs into " + folder.string() + " …";
    }
    writer_ = std::thread([this, scenario, folder] {
        std::string said;
        try {
            run_into(scenario, folder, true);
            said = "outputs: " + (folder / "report.html").string();
        } catch (const std::exception& e) {
            said = std::string("write outputs failed: ") + e.what();
        }
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            outputs_status_ = said;
        }
        writing_ = false;
        ui_wake_.notify_all();
    });
}

std::string LiveWorkbench::console(const std::string& line) {
    using Verb = SessionCommand::Verb;
    try {
        const std::optional<SessionCommand> parsed = parse_session_command(line);
        if (!parsed) return "";
        const SessionCommand& c = *parsed;
        switch (c.verb) {
            case Verb::help: return Session::help_text();
            case Verb::quit: return "the page ends the session: close it";
            case Verb::load: {
                // Only the bundled presets, by name: the page reads no other file.
                const std::string name = fs::path(c.text).stem().string();
                for (const std::string& p : presets_)
                    if (fs::path(p).stem() == name) {
                        command({SimCommand::Kind::load, p});
                        return "loading " + name;
                    }
                return "no bundled packing preset named \"" + name + "\" (the chooser lists them)";
            }
            case Verb::set: command({SimCommand::Kind::set, c.text}); return "set " + c.text + " (and reset)";
            case Verb::reset: command({SimCommand::Kind::reset}); return "reset";
            case Verb::step: command({SimCommand::Kind::step, "", c.value}); return "stepping";
            case Verb::run_failure: command({SimCommand::Kind::run_failure}); return "running to failure";
            case Verb::run_strain: command({SimCommand::Kind::run_strain, "", c.value}); return "running to the strain";
            case Verb::pause: command({SimCommand::Kind::pause}); return "paused";
            case Verb::view: run_view_.view = c.text; return "view " + c.text;
            case Verb::field: render::parse_field(c.text, run_view_.style.field); return "field " + c.text;
            case Verb::magnify: run_view_.style.magnification = c.value; return "magnify";
            case Verb::zoom:
                run_view_.zoom = c.value;
                if (c.value == 1.0) run_view_.pan_x = run_view_.pan_y = 0.0;
                return "zoom";
            case Verb::pan:
                run_view_.pan_x += c.value * 1e-3;
                run_view_.pan_y += c.value2 * 1e-3;
                return "pan";
            case Verb::snapshot: {
                // A plain file name, written into the output folder and nowhere else.
                const fs::path name(c.text);
                if (name.filename() != name || name.extension() != ".png" || c.text.find("..") != std::string::npos)
                    return "snapshot takes a file name like view.png: it goes into " + out_.string();
                const std::shared_ptr<const LiveFrame> frame = latest_frame();
                if (!frame) return "no frame yet";
                write_file_atomically(out_ / name, render::encode_png(frame->image));
                return "snapshot: " + (out_ / name).string();
            }
        }
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

json LiveWorkbench::state() {
    std::shared_ptr<const View> view;
    json out;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        view = view_;
        out["frame"] = frame_ ? frame_->id : 0;
        if (frame_) out["last_frame_ms"] = {{"draw", frame_->draw_ms}, {"jpeg", frame_->encode_ms}, {"bytes", frame_->jpeg.size()}};
        const auto median = [](const std::deque<double>& values) {
            std::vector<double> v(values.begin(), values.end());
            std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
            return v.empty() ? 0.0 : v[v.size() / 2];
        };
        out["median_frame_ms"] = median(draw_ms_);           // drawing and encoding, the last 100 frames
        out["median_input_to_frame_ms"] = median(input_ms_);  // a press, a key: from arrival to its frame's being ready
        json widgets = json::object();
        for (const auto& [name, r] : rects_) widgets[name] = {r[0], r[1], r[2], r[3]};
        out["widgets"] = widgets;
        out["console"] = console_reply_;
        out["events_waiting"] = events_.size();
        out["view"] = {{"view", drawn_view_.view}, {"zoom", drawn_view_.zoom}, {"pan_m", {drawn_view_.pan_x, drawn_view_.pan_y}},
                       {"field", render::field_keys()[std::size_t(drawn_view_.style.field)]}, {"magnification", drawn_view_.style.magnification}};
        out["outputs"] = outputs_status_;
    }
    if (!view) return out;
    out["simulation_updates"] = view->version;  // against "frame": how many updates were folded, not queued
    out["status"] = view->status;
    out["error"] = view->error;
    out["running"] = view->running;
    out["stopped"] = view->stopped;
    out["step"] = view->now.step;
    out["strain"] = view->now.strain;
    out["stress_pa"] = view->now.stress;
    out["peak_stress_pa"] = std::abs(view->peak.stress);
    out["peak_strain"] = std::abs(view->peak.strain);
    out["rows"] = view->rows.size();
    out["overrides"] = view->overrides;
    if (view->scenario) {
        out["preset"] = view->scenario->file;
        out["name"] = view->scenario->name;
        out["document"] = view->scenario->document;
    }
    return out;
}

}  // namespace rockdem::workbench
