"""rockdem serve under hostile clients (issue 42), on loopback, bounded in time. While a normal
client asks GET /state every 100 ms on a new connection, the test sends in turn: malformed
requests, oversized and chunked bodies, header floods, slow (slowloris) and half-open
connections, 200 concurrent clients and random event streams from the page's own token. Every
request must be answered or closed within ANSWER_BOUND s, the normal client served within 1 s
throughout, the server's peak RSS under RSS_BOUND_MIB, and SIGTERM must end it within 2 s with
clients still connected. Prints the figures, the last line as JSON.
Last, a working session through the console (load a preset, run it to failure, snapshot,
reset), its presets gone through twice or more: the second pass's peak RSS must stay within
SESSION_GROWTH_MIB of the first's, so a long session's memory is bounded.
Usage: python3 check_serve_hostile.py ROCKDEM PORT OUT RSS_BOUND_MIB [PASSES [PRESET ...]]
(RSS_BOUND_MIB "none" under the sanitizers, whose allocator keeps freed memory resident in its
quarantine; PASSES 2 and three small presets unless given: more make the long-session figure)"""
import http.client
import json
import random
import signal
import socket
import subprocess
import sys
import threading
import time

rockdem, port, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
rss_bound_mib = None if sys.argv[4] == "none" else float(sys.argv[4])
session_passes = int(sys.argv[5]) if len(sys.argv) > 5 else 2
session_presets = sys.argv[6:] or ["kimachi-sandstone-regular-traction", "akiyoshi-marble-regular-compression", "kimachi-sandstone-random-traction"]
SESSION_GROWTH_MIB = 25.0
ANSWER_BOUND = 5.0     # s: the server's idle timeout is 2 s, a long-poll's patience 2 s
NORMAL_BOUND = 1.0     # s: the normal client's worst allowed wait
rng = random.Random(42)
failures = []
tried = {"requests": 0}
tried_lock = threading.Lock()


def count(n=1):
    with tried_lock:
        tried["requests"] += n


def rss_mib(pid):
    for line in open(f"/proc/{pid}/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS")


def exchange(raw, timeout=ANSWER_BOUND, what=None):
    """Sends raw bytes, reads until the server answers and closes or stops; the status and seconds."""
    started = time.monotonic()
    status = None
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
            try:
                s.sendall(raw)
                s.shutdown(socket.SHUT_WR)
            except OSError:
                pass  # the server refused and closed while we were sending
            reply = b""
            while time.monotonic() - started < timeout:
                chunk = s.recv(65536)
                if not chunk:
                    break
                reply += chunk
            else:
                raise socket.timeout()
            if reply.startswith(b"HTTP/1."):
                status = int(reply.split(b" ", 2)[1])
    except socket.timeout:
        failures.append(f"{what or raw[:60]!r}: no answer within {timeout} s")
    except OSError:
        pass  # reset: an answer of a kind
    count()
    return status, time.monotonic() - started


class Normal(threading.Thread):
    """The client that must be served throughout: GET /state on a new connection every 100 ms."""

    def __init__(self):
        super().__init__(daemon=True)
        self.stop, self.worst, self.served, self.slow = threading.Event(), 0.0, 0, []

    def run(self):
        while not self.stop.is_set():
            started = time.monotonic()
            try:
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
                c.request("GET", "/state")
                r = c.getresponse()
                r.read()
                c.close()
                ok = r.status == 200
            except OSError as e:
                ok = False
                self.slow.append(f"GET /state failed: {e}")
            took = time.monotonic() - started
            self.worst = max(self.worst, took)
            self.served += ok
            if not ok or took > NORMAL_BOUND:
                self.slow.append(f"GET /state: {'ok' if ok else 'failed'} in {took:.3f} s")
            self.stop.wait(0.1)


def phase_malformed():
    garbage = [bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 400))) for _ in range(60)]
    lines = [b"\r\n\r\n", b"GET\r\n\r\n", b"GET / HTTP/9.9\r\n\r\n", b"GET /\r\n\r\n", b"BREW /state HTTP/1.1\r\nHost: x\r\n\r\n",
             b"GET /state HTTP/1.1\r\n\r\n", b"GET /%zz%00 HTTP/1.1\r\nHost: x\r\n\r\n", b"GET /" + b"a" * 100000 + b" HTTP/1.1\r\nHost: x\r\n\r\n",
             b"GET /state HTTP/1.1\r\nHost: x\r\nBad header line\r\n\r\n", b"GET /state HTTP/1.1\r\nHost: x\r\nX: a\0b\r\n\r\n",
             b"POST /events HTTP/1.1\r\nHost: x\r\nContent-Length: abc\r\n\r\n", b"POST /events HTTP/1.1\r\nHost: x\r\nContent-Length: -1\r\n\r\n",
             b"POST /events HTTP/1.1\r\nHost: x\r\nContent-Length: 99999999999999999999999\r\n\r\n",
             b"POST /events HTTP/1.1\r\nHost: x\r\nContent-Length: 10\r\nContent-Length: 20\r\n\r\n0123456789",
             b"POST /events?token=x HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\n{\"ev",
             b"GET /frame?after=-1&token= HTTP/1.1\r\nHost: x\r\n\r\n", b"GET /nowhere HTTP/1.1\r\nHost: x\r\n\r\n",
             b"DELETE /state HTTP/1.1\r\nHost: x\r\n\r\n", b"GET /../../etc/passwd HTTP/1.1\r\nHost: x\r\n\r\n",
             b"GET / HTTP/1.1\r\nHost: x\r\n\r\n" * 50]
    worst = 0.0
    for raw in garbage + lines:
        status, took = exchange(raw, what=raw[:40])
        worst = max(worst, took)
        if status is not None and status >= 500 and status != 505:  # 505: HTTP/9.9 not supported, an answer
            failures.append(f"{raw[:40]!r}: HTTP {status}")
    return f"malformed: {len(garbage) + len(lines)} requests, each answered or closed, the slowest in {worst:.3f} s"


def phase_bodies():
    status, took = exchange(b"POST /events HTTP/1.1\r\nHost: x\r\nContent-Length: 10000000\r\n\r\n" + b"x" * 200000, what="10 MB body")
    if status != 413:
        failures.append(f"a 10 MB Content-Length: HTTP {status}, expected 413")
    worst = took
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=ANSWER_BOUND)
    chunk = b"\0" * (1 << 20)
    started = time.monotonic()
    try:
        c.request("POST", "/events?token=x", body=(chunk for _ in range(100)), encode_chunked=True)
    except OSError:
        pass  # the server answered and closed while the body was still coming: its answer is waiting
    r = c.getresponse()
    body = r.read()
    count()
    worst = max(worst, time.monotonic() - started)
    if r.status != 411 or b"Content-Length" not in body:
        failures.append(f"a chunked 100 MB body: HTTP {r.status} {body!r}, expected 411 naming the Content-Length")
    return f"bodies: a 10 MB Content-Length → {status}, a chunked 100 MB body → {r.status}, the slower in {worst:.3f} s"


def phase_header_floods():
    many = b"GET /state HTTP/1.1\r\nHost: x\r\n" + b"".join(b"X-Flood-%d: %s\r\n" % (k, b"v" * 80) for k in range(10000)) + b"\r\n"
    one = b"GET /state HTTP/1.1\r\nHost: x\r\nX-Big: " + b"v" * (1 << 20) + b"\r\n\r\n"
    statuses, worst = [], 0.0
    for raw, what in [(many, "10,000 headers"), (one, "a 1 MB header")]:
        status, took = exchange(raw, what=what)
        statuses.append(status)
        worst = max(worst, took)
        if status is not None and status < 400:
            failures.append(f"{what}: HTTP {status}, expected a refusal")
    return f"header floods: 10,000 headers → {statuses[0]}, a 1 MB header → {statuses[1]}, the slower in {worst:.3f} s"


def phase_slow_and_half_open():
    stop = threading.Event()

    def trickle():
        try:
            with socket.create_connection(("127.0.0.1", port)) as s:
                s.sendall(b"GET /state HTTP/1.1\r\nHost: x\r\n")
                k = 0
                while not stop.is_set():
                    s.sendall(b"X-Slow-%d: 1\r\n" % k)
                    k += 1
                    stop.wait(0.5)
        except OSError:
            pass  # the server let it go
    slow = [threading.Thread(target=trickle) for _ in range(64)]
    for t in slow:
        t.start()
    half_open = [socket.create_connection(("127.0.0.1", port)) for _ in range(300)]
    for s in half_open[::3]:
        s.sendall(b"GET /sta")  # a request line that never ends
    count(len(slow) + len(half_open))
    time.sleep(5)
    stop.set()
    for t in slow:
        t.join()
    for s in half_open:
        s.close()
    return "slowloris and half-open: 64 clients trickling a header every 0.5 s and 300 silent or half-sent connections, for 5 s"


def phase_concurrent():
    results, lock = [], threading.Lock()

    def client(k):
        for j in range(5):
            path = ["/state", "/frame?after=0&token=wrong", "/", "/nowhere"][(k + j) % 4]
            started = time.monotonic()
            try:
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=ANSWER_BOUND + 5)
                c.request("GET", path)
                r = c.getresponse()
                r.read()
                c.close()
                status = r.status
            except OSError as e:
                status = f"{type(e).__name__}"
            with lock:
                results.append((status, time.monotonic() - started))
    threads = [threading.Thread(target=client, args=(k,)) for k in range(200)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    count(len(results))
    worst = max(t for _, t in results)
    errors = [s for s, _ in results if not isinstance(s, int)]
    if worst > ANSWER_BOUND or errors:
        failures.append(f"200 concurrent clients: the slowest in {worst:.3f} s, {len(errors)} failed")
    return f"concurrent: 200 clients × 5 requests, the slowest answered in {worst:.3f} s, {len(errors)} failed"


KEYS = ["Enter", "Tab", "Backspace", "a", "z", "Escape", "ArrowLeft", "Delete"]


def random_event():
    """A page's event, now and then one the server must refuse (outside the frame, unknown, too long)."""
    if rng.random() < 0.01:
        return rng.choice([{"type": "bogus"}, {"type": "move", "x": -5, "y": 1}, {"type": "text", "text": "x" * 40},
                           {"type": "key_down", "key": "Tab", "ctrl": "yes"}, {"type": "wheel", "delta": "x"}])
    kind = rng.choice(["move", "down", "up", "wheel", "key_down", "key_up", "text"])
    e = {"type": kind}
    if kind in ("move", "down", "up"):
        e.update(x=rng.uniform(0, 1280), y=rng.uniform(0, 900))
        if kind != "move":
            e["button"] = rng.choice([0, 1, 2])
    elif kind == "wheel":
        e["delta"] = rng.choice([1, -1])
    elif kind in ("key_down", "key_up"):
        e.update(key=rng.choice(KEYS), ctrl=rng.random() < 0.2, shift=rng.random() < 0.3)
    elif kind == "text":
        e["text"] = rng.choice(["a", "1", "é", "\u2603", "0.5", "-"])
    return e


class Page(threading.Thread):
    """The page's frame long-poll, from the start to the end: it keeps the page's claim, so the
    hostile clients' GET / get the busy page."""

    def __init__(self, token):
        super().__init__(daemon=True)
        self.token, self.stop, self.frames, self.errors = token, threading.Event(), 0, []

    def run(self):
        shown = 0
        while not self.stop.is_set():
            try:
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=ANSWER_BOUND)
                c.request("GET", f"/frame?after={shown}&token={self.token}")
                r = c.getresponse()
                r.read()
                c.close()
            except OSError as e:
                self.errors.append(f"GET /frame: {e}")
                continue
            count()
            if r.status == 200:
                shown = int(r.getheader("X-Frame-Id"))
                self.frames += 1
            elif r.status != 204:
                self.errors.append(f"GET /frame: HTTP {r.status}")


def phase_event_streams(token):
    statuses = {}
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=ANSWER_BOUND)
    worst, ended = 0.0, time.monotonic() + 8
    while time.monotonic() < ended:
        if rng.random() < 0.2:  # a flood: the most a post may carry, every one a frame of its own
            events = [{"type": "key_down", "key": "Tab", "ctrl": False, "shift": False}] * 512
        else:
            events = [random_event() for _ in range(rng.randint(1, 40))]
        body = json.dumps({"events": events}) if rng.random() < 0.95 else json.dumps({"events": events})[:-3]
        started = time.monotonic()
        c.request("POST", f"/events?token={token}", body=body, headers={"Content-Type": "application/json"})
        r = c.getresponse()
        r.read()
        count()
        worst = max(worst, time.monotonic() - started)
        statuses[r.status] = statuses.get(r.status, 0) + 1
        if r.status not in (200, 400, 429):
            failures.append(f"an event post: HTTP {r.status}")
    return f"event streams: {sum(statuses.values())} posts for 8 s, statuses {dict(sorted(statuses.items()))}, the slowest in {worst:.3f} s"


def post_events(token, events):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=ANSWER_BOUND)
    for _ in range(100):
        c.request("POST", f"/events?token={token}", body=json.dumps({"events": events}), headers={"Content-Type": "application/json"})
        r = c.getresponse()
        r.read()
        count()
        if r.status != 429:
            break
        time.sleep(0.05)  # the backlog of the event streams is still being drawn
    if r.status != 200:
        failures.append(f"an event post of the session: HTTP {r.status}")


def state():
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=ANSWER_BOUND)
    c.request("GET", "/state")
    count()
    return json.loads(c.getresponse().read())


def type_into_console(token, line):
    """Clicks the console, types the line and Enter, as the page would; the console's reply."""
    x0, y0, x1, y1 = state()["widgets"]["console"]
    at = {"x": (x0 + x1) / 2, "y": (y0 + y1) / 2}
    keys = lambda key, ctrl: [{"type": kind, "key": key, "ctrl": ctrl, "shift": False} for kind in ("key_down", "key_up")]
    post_events(token, [{"type": "down", "button": 0, **at}, {"type": "up", "button": 0, **at}] + keys("a", True) + keys("Backspace", False)
                + [{"type": "text", "text": line[k:k + 32]} for k in range(0, len(line), 32)]
                + keys("Enter", False))
    ended = time.monotonic() + ANSWER_BOUND
    while time.monotonic() < ended:
        reply = state()["console"]
        if reply and reply != type_into_console.last:
            type_into_console.last = reply
            return reply
        time.sleep(0.05)
    failures.append(f"the console did not answer {line!r}")
    return ""


type_into_console.last = None


def phase_session(token):
    ended = time.monotonic() + 30
    while state().get("events_waiting", 0) > 0 and time.monotonic() < ended:
        time.sleep(0.1)  # the event streams' backlog drawn first
    # Their keys and buttons pressed and never let go (an Escape held ends every edit) let go.
    post_events(token, [{"type": "key_up", "key": key, "ctrl": False, "shift": False} for key in KEYS]
                + [{"type": "up", "button": b, "x": 1, "y": 1} for b in (0, 1, 2)])
    type_into_console(token, "zoom 1")  # the whole packing again, after their wheels and drags
    passes = []
    for k in range(session_passes):
        peak_of_pass = 0.0
        for preset in session_presets:
            for line in [f"load {preset}", "run failure"]:
                type_into_console(token, line)
            ended = time.monotonic() + 4
            while time.monotonic() < ended and not state().get("stopped"):
                time.sleep(0.1)
            for line in [f"snapshot session-{k}.png", "reset"]:
                type_into_console(token, line)
            peak_of_pass = max(peak_of_pass, rss_mib(server.pid))
        passes.append(peak_of_pass)
    growth = passes[-1] - passes[0]
    if rss_bound_mib is not None and growth > SESSION_GROWTH_MIB:
        failures.append(f"a session's RSS grew by {growth:.1f} MiB from its first pass over {len(session_presets)} presets to its last")
    return (f"session: {session_passes} passes of load, run to failure, snapshot, reset over {len(session_presets)} presets; "
            f"each pass's peak RSS {', '.join(f'{p:.0f}' for p in passes)} MiB (growth {growth:+.1f} MiB)")


server = subprocess.Popen([rockdem, "serve", "--port", str(port), "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
peak = {"rss": 0.0}
sampling = threading.Event()


def sample_rss():
    while not sampling.is_set():
        try:
            peak["rss"] = max(peak["rss"], rss_mib(server.pid))
        except (OSError, RuntimeError):
            return
        sampling.wait(0.05)


try:
    for _ in range(100):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            break
        except OSError:
            time.sleep(0.1)
    else:
        sys.exit(f"the server did not listen on port {port}")
    page = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    page.request("GET", "/")
    html = page.getresponse().read().decode()
    token = html.split('const token = "', 1)[1].split('"', 1)[0]
    threading.Thread(target=sample_rss, daemon=True).start()
    normal, the_page = Normal(), Page(token)
    normal.start()
    the_page.start()
    started = time.monotonic()
    for phase in (phase_malformed, phase_bodies, phase_header_floods, phase_slow_and_half_open, phase_concurrent):
        print(phase(), flush=True)
    print(phase_event_streams(token), flush=True)
    print(phase_session(token), flush=True)
    # SIGTERM with clients connected: silent ones, and the page's long-poll waiting for a frame.
    connected = [socket.create_connection(("127.0.0.1", port)) for _ in range(50)]
    waiting = socket.create_connection(("127.0.0.1", port))
    waiting.sendall(f"GET /frame?after=999999999&token={token} HTTP/1.1\r\nHost: x\r\n\r\n".encode())
    time.sleep(0.3)
    normal.stop.set()
    the_page.stop.set()
    normal.join()
    the_page.join()
    sampling.set()
    server.send_signal(signal.SIGTERM)
    term = time.monotonic()
    try:
        server.wait(timeout=2)
    except subprocess.TimeoutExpired:
        failures.append("SIGTERM: still running after 2 s with clients connected")
    shutdown = time.monotonic() - term
    for s in connected + [waiting]:
        s.close()
    print(f"the normal client: served {normal.served} times, the slowest in {normal.worst:.3f} s; the page: {the_page.frames} frames")
    failures += the_page.errors[:10]
    for line in normal.slow[:10]:
        failures.append("the normal client: " + line)
    print(f"peak RSS {peak['rss']:.0f} MiB (bound {rss_bound_mib or 'none'}); SIGTERM: exit status {server.returncode} in {shutdown:.3f} s")
    if rss_bound_mib is not None and peak["rss"] > rss_bound_mib:
        failures.append(f"peak RSS {peak['rss']:.0f} MiB over the bound of {rss_bound_mib:.0f} MiB")
    if server.returncode != 0:
        failures.append(f"SIGTERM: exit status {server.returncode}, expected 0")
    print(json.dumps({"requests_tried": tried["requests"], "normal_served": normal.served, "normal_worst_s": round(normal.worst, 3),
                      "peak_rss_mib": round(peak["rss"], 1), "shutdown_s": round(shutdown, 3), "seconds": round(time.monotonic() - started, 1),
                      "failures": len(failures)}))
    if failures:
        sys.exit("\n".join(failures))
finally:
    if server.poll() is None:
        server.kill()
