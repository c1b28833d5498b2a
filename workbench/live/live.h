// The workbench, live (`rockdem serve`, docs/serve.md): the simulation steps on its own thread
// and publishes what it has every few tens of milliseconds; a UI thread draws the ImGui
// workbench (real widgets: preset, every parameter of the registry, run controls, the packing
// with zoom and pan, the live curve, the measures, a console line) offscreen whenever input
// arrived or the page has taken the last frame and there is news. Neither waits for the other.
#pragma once

#include "render/canvas.h"
#include "workbench/preset/scenario.h"
#include "workbench/live/session.h"

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace rockdem::workbench {

// One input of the page, in frame pixels.
struct InputEvent {
    enum class Kind { move, down, up, wheel, key_down, key_up, text };
    Kind kind = Kind::move;
    float x = 0, y = 0;  // move, down, up
    int button = 0;      // down, up: 0 left, 1 right, 2 middle
    float wheel = 0;     // wheel: > 0 away from the user (zoom in)
    std::string key;     // key_down, key_up: the browser's KeyboardEvent.key ("Enter", "Backspace", "a", …)
    bool ctrl = false, shift = false;
    std::string text;    // text: UTF-8 typed
    std::chrono::steady_clock::time_point received{};  // when the server took it
};

// A page's POST body: {"events": [{"type": "move", "x": 10, "y": 20}, …]}: at most 512 events,
// coordinates inside the frame, text and keys of at most 32 bytes. Anything else throws
// std::invalid_argument saying what is wrong.
std::vector<InputEvent> parse_input_events(const std::string& body, int width, int height);

struct LiveFrame {
    std::uint64_t id = 0;
    std::uint64_t events_seen = 0;  // every input event up to this number went into it
    double draw_ms = 0, encode_ms = 0;
    std::string jpeg;
    render::Image image;  // for "save snapshot"
};

class LiveWorkbench {
public:
    // `preset`: an assembly preset (the bundled ones are in the chooser); outputs go under `out`.
    LiveWorkbench(const std::string& preset, std::filesystem::path out, int width = 1280, int height = 900);
    ~LiveWorkbench();
    LiveWorkbench(const LiveWorkbench&) = delete;
    LiveWorkbench& operator=(const LiveWorkbench&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    // Queues input for the next frames; the number of its first event (events are numbered
    // from 1 in the order they come; a frame says up to which it has seen). Nothing when
    // `max_waiting_events` already wait: a press takes a frame of its own (about 30 ms), so a
    // client posting faster than frames are drawn would otherwise grow the queue without end.
    static constexpr std::size_t max_waiting_events = 512;
    std::optional<std::uint64_t> post(std::vector<InputEvent> events);
    // Called (on the drawing thread) after each new frame, for a server to answer its long-polls.
    void on_new_frame(std::function<void()> notify);
    // The newest frame once it is newer than `after`, or the newest at the end of `wait`.
    std::shared_ptr<const LiveFrame> frame_after(std::uint64_t after, std::chrono::milliseconds wait);
    // What the panels show, and where the named widgets are (for scripts and the browser test).
    nlohmann::json state();
    // A line of the session's command set, as the console runs it; the reply shown under it.
    std::string console(const std::string& line);

private:
    struct SimCommand {
        enum class Kind { load, set, reset, run_failure, run_strain, step, pause } kind = Kind::pause;
        std::string text = {};
        double value = 0;
    };
    // What the simulation thread last published: copies, so the UI reads it without a lock.
    struct View {
        std::shared_ptr<const Scenario> scenario;
        std::vector<std::string> overrides;
        sim::Assembly assembly;
        std::vector<sim::MacroRow> rows;
        sim::MacroRow now;
        sim::MacroRow peak;
        sim::FirstCrack first_crack;
        std::string status, error;
        bool running = false, stopped = false;
        std::uint64_t version = 0;
    };

    void simulate();  // the simulation thread
    void draw();      // the UI thread
    void command(SimCommand c);
    render::Image render_frame(const View& view, std::vector<InputEvent>& events);
    void widgets(const View& view);
    void parameter_widgets(const Scenario& scenario);
    void write_outputs(const View& view);
    void remember(const std::string& name);  // the last item's rectangle under `name`
    std::shared_ptr<const LiveFrame> latest_frame();  // the PNG is encoded outside the lock

    const int width_, height_;
    const std::filesystem::path out_;
    std::vector<std::string> presets_;  // bundled assembly presets by file

    std::mutex mutex_;  // everything below
    std::condition_variable sim_wake_, ui_wake_, frame_ready_;
    std::deque<SimCommand> commands_;
    std::shared_ptr<const View> view_;
    std::deque<InputEvent> events_;
    std::uint64_t events_posted_ = 0, events_taken_ = 0;
    std::deque<double> draw_ms_;   // the last frames' drawing and encoding times, for state()
    std::deque<double> input_ms_;  // the last inputs' times from arrival to their frame's being ready
    std::shared_ptr<const LiveFrame> frame_;
    std::function<void()> notify_new_frame_;
    std::uint64_t taken_ = 0;  // the newest frame a page has taken
    bool stopping_ = false;
    std::map<std::string, std::array<float, 4>> rects_;
    RunView drawn_view_;  // the packing view as last drawn (zoom, pan, field), for state()
    std::string console_reply_, outputs_status_;

    // The UI thread's own.
    render::Canvas canvas_;
    RunView run_view_;
    std::uint64_t drawn_version_ = 0;
    std::string editing_;        // the parameter whose widget is being dragged or typed in
    double editing_value_ = 0;   // its value there, until it is let go
    std::array<char, 256> console_line_{};
    int step_count_ = 100;
    double strain_target_ = 1e-3;
    bool dragging_ = false;
    std::map<std::string, std::array<float, 4>> drawn_rects_;
    std::thread writer_;
    std::atomic<bool> writing_{false};

    std::thread simulation_, ui_;
};

}  // namespace rockdem::workbench
