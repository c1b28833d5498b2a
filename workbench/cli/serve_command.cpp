// rockdem serve: the live workbench over HTTP (libmicrohttpd), for one browser page at a time
// (docs/serve.md). Frames go out by long-poll: the page asks for the frame after the one it
// shows and gets it as soon as it exists, so it never receives more than it can show and a slow
// page just gets a newer frame. Input comes back as small JSON posts.
#include "workbench/cli/commands.h"

#include "workbench/live/http_server.h"
#include "workbench/live/live.h"
#include "workbench/system/interrupt.h"
#include "workbench/system/output_files.h"
#include "workbench/preset/preset_reader.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

namespace rockdem::workbench {

namespace {

constexpr auto claim_lapse = std::chrono::seconds(5);     // a page not heard from this long lets another take over
constexpr auto frame_patience = std::chrono::seconds(2);  // a long-poll with no new frame by then: 204, ask again

// The page: the frame, and every pointer, wheel and key event sent back. Self-contained.
std::string page(const std::string& token, int width, int height) {
    std::string html = R"HTML(<!doctype html>
<html><head><meta charset="utf-8"><title>rockdem workbench</title>
<style>body{margin:0;background:#2b2b2b;font:13px sans-serif;color:#ccc}#frame{display:block;outline:none;cursor:default}
#bar{padding:4px 8px}</style></head>
<body><img id="frame" width="WIDTH" height="HEIGHT" tabindex="0" alt="the workbench" draggable="false">
<div id="bar">rockdem workbench · <span id="latency">click, drag, type: every panel is live</span></div>
<script>
"use strict";
const token = "TOKEN", W = WIDTH, H = HEIGHT, img = document.getElementById("frame");
let shown = 0, pending = [], sending = false, waiting = null, lastSeen = {event: 0, at: 0};
window.latencies = [];  // ms from an input to the first frame that shows it, as displayed
function nextFrame() {
  fetch("/frame?after=" + shown + "&token=" + token).then(r => {
    if (r.status === 409) { document.getElementById("latency").textContent = "another page drives this workbench now: reload to take it back"; return; }
    if (r.status !== 200) { setTimeout(nextFrame, 100); return; }
    const id = Number(r.headers.get("X-Frame-Id")), seen = Number(r.headers.get("X-Events-Seen"));
    return r.blob().then(b => {
      const url = URL.createObjectURL(b);
      img.onload = () => {
        URL.revokeObjectURL(url);
        lastSeen = {event: seen, at: performance.now()};
        if (waiting && seen >= waiting.event) {
          window.latencies.push(lastSeen.at - waiting.t0);
          document.getElementById("latency").textContent = "last input shown after " + Math.round(window.latencies.at(-1)) + " ms";
          waiting = null;
        }
        shown = id;
        nextFrame();
      };
      img.src = url;
    });
  }).catch(() => setTimeout(nextFrame, 500));
}
function send(e) { e.t0 = performance.now(); pending.push(e); flush(); }
function flush() {
  if (sending || pending.length === 0) return;
  sending = true;
  const batch = pending.splice(0, 512);  // the most a post may carry
  const first = batch.findIndex(e => e.type !== "move");
  const events = batch.map(({t0, ...e}) => e);
  let again = 0;  // ms: a busy server (429) or no network: the batch is sent again, first
  fetch("/events?token=" + token, {method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify({events})})
    .then(r => {
      if (r.status === 429) { pending = batch.concat(pending); again = 100; }
      return r.ok ? r.json() : null;
    })
    .then(j => {
      if (!j || first < 0 || waiting) return;
      const event = j.first_event + first, t0 = batch[first].t0;
      if (lastSeen.event >= event) window.latencies.push(lastSeen.at - t0);  // shown before this reply came
      else waiting = {event, t0};
    })
    .catch(() => { pending = batch.concat(pending); again = 500; })
    .finally(() => { sending = false; again ? setTimeout(flush, again) : flush(); });
}
function at(e) {
  const r = img.getBoundingClientRect();
  return {x: Math.min(W, Math.max(0, (e.clientX - r.left) * W / r.width)), y: Math.min(H, Math.max(0, (e.clientY - r.top) * H / r.height))};
}
const button = b => b === 2 ? 1 : b === 1 ? 2 : 0;
img.addEventListener("pointermove", e => send({type: "move", ...at(e)}));
img.addEventListener("pointerdown", e => { img.focus(); img.setPointerCapture(e.pointerId); send({type: "down", button: button(e.button), ...at(e)}); e.preventDefault(); });
img.addEventListener("pointerup", e => send({type: "up", button: button(e.button), ...at(e)}));
img.addEventListener("wheel", e => { send({type: "wheel", delta: e.deltaY < 0 ? 1 : -1}); e.preventDefault(); }, {passive: false});
img.addEventListener("contextmenu", e => e.preventDefault());
const keys = ["Tab", "ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown", "Home", "End", "Delete", "Backspace", "Enter", "Escape"];
img.addEventListener("keydown", e => {
  if (keys.includes(e.key) || ((e.ctrlKey || e.metaKey) && "acvxz".includes(e.key))) {
    send({type: "key_down", key: e.key, ctrl: e.ctrlKey || e.metaKey, shift: e.shiftKey});
    e.preventDefault();
  } else if (e.key.length === 1 && !e.ctrlKey && !e.metaKey) {
    send({type: "text", text: e.key});
    e.preventDefault();
  }
});
img.addEventListener("keyup", e => { if (keys.includes(e.key) || "acvxz".includes(e.key)) send({type: "key_up", key: e.key, ctrl: e.ctrlKey, shift: e.shiftKey}); });
nextFrame();
</script></body></html>
)HTML";
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"TOKEN", token}, {"WIDTH", std::to_string(width)}, {"HEIGHT", std::to_string(height)}})
        for (std::size_t at; (at = html.find(from)) != std::string::npos;) html.replace(at, from.size(), to);
    return html;
}

const char* busy_page =
    "<!doctype html><html><head><meta charset=\"utf-8\"><title>rockdem workbench: busy</title></head><body>"
    "<h1>Busy</h1><p>Another page drives this workbench: one page at a time. Close it, or wait five seconds after it closes, "
    "then reload.</p></body></html>";

// Which page drives the workbench: the one that last loaded / while it keeps polling.
class Claim {
public:
    // A new token when no page holds the workbench (or the last one went quiet); else empty.
    std::string take() {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (!token_.empty() && std::chrono::steady_clock::now() - seen_ < claim_lapse) return {};
        std::random_device device;
        char text[33];
        std::snprintf(text, sizeof text, "%08x%08x%08x%08x", device(), device(), device(), device());
        token_ = text;
        seen_ = std::chrono::steady_clock::now();
        return token_;
    }
    bool holds(const std::string& token) {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (token.empty() || token != token_) return false;
        seen_ = std::chrono::steady_clock::now();
        return true;
    }

private:
    std::mutex mutex_;
    std::string token_;
    std::chrono::steady_clock::time_point seen_;
};


HttpReply frame_reply(const LiveFrame& frame) {
    return {200, "image/jpeg", frame.jpeg,
            {{"X-Frame-Id", std::to_string(frame.id)}, {"X-Events-Seen", std::to_string(frame.events_seen)}, {"Cache-Control", "no-store"}}};
}

void serve_routes(HttpServer& server, LiveWorkbench& workbench, Claim& claim) {
    using Answer = std::optional<HttpReply>;
    server.route("GET", "/", [&](const HttpRequest&, bool) -> Answer {
        const std::string token = claim.take();
        if (token.empty()) return HttpReply{409, "text/html; charset=utf-8", busy_page, {}};
        return HttpReply{200, "text/html; charset=utf-8", page(token, workbench.width(), workbench.height()), {}};
    });
    // The frame after the page's, when it exists: the route waits (the connection suspended, no
    // thread held) until the workbench draws one or its patience runs out.
    server.route("GET", "/frame", [&](const HttpRequest& req, bool last_chance) -> Answer {
        if (!claim.holds(req.query_value("token"))) return error_reply(409, "another page drives this workbench");
        std::uint64_t after = 0;
        try {
            after = std::stoull(req.query_value("after"));
        } catch (const std::exception&) {
            return error_reply(400, "expected after=N, the id of the frame shown");
        }
        const std::shared_ptr<const LiveFrame> frame = workbench.frame_after(after, std::chrono::milliseconds(0));
        if (frame && frame->id > after) return frame_reply(*frame);
        if (last_chance) return HttpReply{204, "text/plain", "", {}};  // nothing new: ask again
        return std::nullopt;
    }, frame_patience);
    server.route("POST", "/events", [&](const HttpRequest& req, bool) -> Answer {
        if (!claim.holds(req.query_value("token"))) return error_reply(409, "another page drives this workbench");
        try {
            const std::optional<std::uint64_t> first = workbench.post(parse_input_events(req.body, workbench.width(), workbench.height()));
            if (!first)
                return error_reply(429, std::to_string(LiveWorkbench::max_waiting_events) + " events already wait to be drawn: send again after the next frame");
            return HttpReply{200, "application/json", nlohmann::json{{"first_event", *first}}.dump(), {}};
        } catch (const std::invalid_argument& e) {
            return error_reply(400, e.what());
        }
    });
    // What the panels show, read-only for anyone (scripts, the browser test).
    server.route("GET", "/state", [&](const HttpRequest&, bool) -> Answer {
        return HttpReply{200, "application/json", workbench.state().dump() + "\n", {{"Cache-Control", "no-store"}}};
    });
}

}  // namespace

int serve_command(const ServeOptions& options) {
    const std::string preset = options.preset.empty() ? bundled_preset_dir() + "/kimachi-sandstone-regular-traction.json" : options.preset;
    if (options.bind != "127.0.0.1" && options.bind != "localhost" && options.bind != "::1")
        std::cerr << "rockdem: warning: serving on " << options.bind << ": anyone who can reach this port drives the workbench and "
                  << "its outputs folder; loopback and an SSH tunnel are safer (docs/serve.md)\n";
    // The first SIGINT or SIGTERM stops the server and a run writing outputs at its next step;
    // a second one exits at once (docs/architecture.md, "Interrupts").
    const InterruptHandlers interrupts;
    HttpServer server(options.bind, options.port, HttpLimits{});  // a port in use is refused before the workbench starts
    std::chrono::steady_clock::time_point stopping;
    {
        LiveWorkbench workbench(preset, options.out);
        Claim claim;
        serve_routes(server, workbench, claim);
        workbench.on_new_frame([&server] { server.wake(); });
        server.start();
        std::cout << "rockdem workbench: http://" << (options.bind == "::1" ? "[::1]" : options.bind) << ":" << options.port
                  << "/ (one page at a time; outputs in " << options.out << "; Ctrl-C ends it)" << std::endl;
        while (!interrupt_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        stopping = std::chrono::steady_clock::now();
        server.stop();  // before the workbench its routes read goes
    }
    std::cerr << "rockdem: interrupted: the workbench stopped in "
              << std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - stopping).count() << " ms\n";
    return 0;
}

}  // namespace rockdem::workbench
