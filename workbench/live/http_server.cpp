#include "workbench/live/http_server.h"

#include <nlohmann/json.hpp>

#include <microhttpd.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rockdem::workbench {

using Clock = std::chrono::steady_clock;

std::string HttpRequest::query_value(const std::string& name) const {
    const auto found = query.find(name);
    return found == query.end() ? std::string() : found->second;
}

HttpReply error_reply(int status, const std::string& why) {
    return {status, "application/json", nlohmann::json{{"error", why}}.dump() + "\n", {}};
}

struct HttpServer::Pending {
    HttpRequest request;
    const Endpoint* endpoint = nullptr;
    Clock::time_point deadline{};
    bool started = false;      // the body is in and the route has been asked
    bool last_chance = false;  // set by the resumer when the route's patience ran out
};

namespace {

int listen_on(const std::string& address, int port) {
    const std::string where = address + ":" + std::to_string(port);
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    addrinfo* found = nullptr;
    if (const int failure = getaddrinfo(address.c_str(), std::to_string(port).c_str(), &hints, &found); failure != 0)
        throw std::runtime_error("cannot listen on " + where + ": " + gai_strerror(failure));
    std::string why = "no address";
    int listening = -1;
    for (const addrinfo* a = found; a && listening < 0; a = a->ai_next) {
        const int s = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
        if (s < 0) {
            why = std::strerror(errno);
            continue;
        }
        // SO_REUSEADDR alone (rebinding a port in TIME_WAIT): with SO_REUSEPORT, which cpp-httplib
        // set, a second server bound the same port beside the first and both served.
        const int yes = 1;
        setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
        if (bind(s, a->ai_addr, a->ai_addrlen) == 0 && listen(s, SOMAXCONN) == 0) {
            listening = s;
        } else {
            why = errno == EADDRINUSE ? "the port is in use (--port another)" : std::strerror(errno);
            close(s);
        }
    }
    freeaddrinfo(found);
    if (listening < 0) throw std::runtime_error("cannot listen on " + where + ": " + why);
    return listening;
}

// Room for every connection the limit lets in, beside the files a run writes.
unsigned connections_the_descriptors_allow(unsigned wanted) {
    constexpr rlim_t spare = 64;
    rlimit files{};
    if (getrlimit(RLIMIT_NOFILE, &files) != 0) return wanted;
    if (files.rlim_cur < wanted + spare && files.rlim_cur < files.rlim_max) {
        files.rlim_cur = std::min<rlim_t>(files.rlim_max, wanted + spare);
        setrlimit(RLIMIT_NOFILE, &files);
        getrlimit(RLIMIT_NOFILE, &files);
    }
    return files.rlim_cur > wanted + spare ? wanted : unsigned(std::max<rlim_t>(files.rlim_cur, 2 * spare) - spare);
}

MHD_Result queue(MHD_Connection* connection, const HttpReply& reply, bool close) {
    MHD_Response* response = MHD_create_response_from_buffer(reply.body.size(), const_cast<char*>(reply.body.data()), MHD_RESPMEM_MUST_COPY);
    if (!response) return MHD_NO;
    MHD_add_response_header(response, MHD_HTTP_HEADER_CONTENT_TYPE, reply.content_type.c_str());
    for (const auto& [name, value] : reply.headers) MHD_add_response_header(response, name.c_str(), value.c_str());
    if (close) MHD_add_response_header(response, MHD_HTTP_HEADER_CONNECTION, "close");
    const MHD_Result queued = MHD_queue_response(connection, unsigned(reply.status), response);
    MHD_destroy_response(response);
    return queued;
}

MHD_Result add_query_value(void* request, MHD_ValueKind, const char* key, const char* value) {
    static_cast<HttpRequest*>(request)->query[key] = value ? value : "";
    return MHD_YES;
}

}  // namespace

struct HttpServerCallbacks {
    static MHD_Result on_request(void* server_cls, MHD_Connection* connection, const char* url, const char* method,
                                 const char*, const char* upload_data, size_t* upload_size, void** request_cls) {
        auto& server = *static_cast<HttpServer*>(server_cls);
        auto* pending = static_cast<HttpServer::Pending*>(*request_cls);
        if (!pending) {  // the headers are in: refusals that need no body come now, before it is read
            pending = new HttpServer::Pending;
            *request_cls = pending;
            pending->request.method = method;
            pending->request.path = url;
            const std::string max = std::to_string(server.limits_.max_body_bytes);
            if (const char* encoding = MHD_lookup_connection_value(connection, MHD_HEADER_KIND, MHD_HTTP_HEADER_TRANSFER_ENCODING))
                return queue(connection, error_reply(411, "expected a body with a Content-Length of at most " + max + " bytes, found Transfer-Encoding: " + encoding), true);
            if (const char* length = MHD_lookup_connection_value(connection, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
                length && std::strtoull(length, nullptr, 10) > server.limits_.max_body_bytes)
                return queue(connection, error_reply(413, "expected a body of at most " + max + " bytes, found a Content-Length of " + length), true);
            return MHD_YES;
        }
        if (*upload_size > 0) {
            if (pending->request.body.size() + *upload_size > server.limits_.max_body_bytes) return MHD_NO;  // past its Content-Length: closed
            pending->request.body.append(upload_data, *upload_size);
            *upload_size = 0;
            return MHD_YES;
        }
        return MHD_Result(server.answer(connection, *pending));
    }

    static void on_completed(void*, MHD_Connection*, void** request_cls, MHD_RequestTerminationCode) {
        delete static_cast<HttpServer::Pending*>(*request_cls);
        *request_cls = nullptr;
    }
};

HttpServer::HttpServer(const std::string& address, int port, HttpLimits limits)
    : limits_(limits), listening_(listen_on(address, port)) {
    limits_.connections = connections_the_descriptors_allow(limits_.connections);
}

HttpServer::~HttpServer() {
    stop();
    if (listening_ >= 0 && !daemon_) close(listening_);
}

void HttpServer::route(const std::string& method, const std::string& path, Route route, std::chrono::milliseconds patience) {
    endpoints_[{method, path}] = {std::move(route), patience};
}

void HttpServer::start() {
    daemon_ = MHD_start_daemon(MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_EPOLL | MHD_ALLOW_SUSPEND_RESUME, 0, nullptr, nullptr,
                               &HttpServerCallbacks::on_request, this,
                               MHD_OPTION_LISTEN_SOCKET, listening_,
                               MHD_OPTION_CONNECTION_LIMIT, limits_.connections,
                               MHD_OPTION_CONNECTION_TIMEOUT, limits_.idle_seconds,
                               MHD_OPTION_CONNECTION_MEMORY_LIMIT, limits_.connection_buffer_bytes,
                               MHD_OPTION_NOTIFY_COMPLETED, &HttpServerCallbacks::on_completed, nullptr,
                               MHD_OPTION_END);
    if (!daemon_) throw std::runtime_error("cannot start the HTTP server (libmicrohttpd): " + std::string(std::strerror(errno)));
    resumer_ = std::thread([this] { resume_due(); });
}

int HttpServer::answer(MHD_Connection* connection, Pending& pending) {
    if (!pending.started) {
        pending.started = true;
        const auto found = endpoints_.find({pending.request.method, pending.request.path});
        if (found == endpoints_.end()) {
            const bool known_path = std::any_of(endpoints_.begin(), endpoints_.end(), [&](const auto& e) { return e.first.second == pending.request.path; });
            return queue(connection, known_path ? error_reply(405, "no " + pending.request.method + " on " + pending.request.path)
                                                : error_reply(404, "no such page: " + pending.request.path + " (/, /frame, /events, /state)"), false);
        }
        pending.endpoint = &found->second;
        MHD_get_connection_values(connection, MHD_GET_ARGUMENT_KIND, add_query_value, &pending.request);
        pending.deadline = Clock::now() + pending.endpoint->patience;
    }
    for (;;) {
        const std::uint64_t wakes = wakes_.load();
        const bool last_chance = pending.last_chance || Clock::now() >= pending.deadline;
        std::optional<HttpReply> reply = pending.endpoint->route(pending.request, last_chance);
        if (!reply && last_chance) reply = error_reply(500, "the server gave no answer");
        if (reply) return queue(connection, *reply, false);
        const std::lock_guard<std::mutex> lock(mutex_);
        if (stopping_) {
            pending.last_chance = true;
            continue;
        }
        if (wakes_.load() != wakes) continue;  // woken while the route was asked: ask again
        waiting_.push_back({connection, &pending});
        MHD_suspend_connection(connection);  // under the lock, so the resumer cannot resume it first
        resumer_wake_.notify_all();          // a new deadline
        return MHD_YES;
    }
}

void HttpServer::wake() {
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        ++wakes_;
        woken_ = true;
    }
    resumer_wake_.notify_all();
}

// Resumes every waiting request when woken, and each one whose patience ran out, as its last chance.
void HttpServer::resume_due() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        if (!woken_ && !stopping_) {
            if (waiting_.empty()) {
                resumer_wake_.wait(lock);
            } else {
                Clock::time_point next = Clock::time_point::max();
                for (const Waiting& w : waiting_) next = std::min(next, w.pending->deadline);
                resumer_wake_.wait_until(lock, next);
            }
        }
        const bool all = woken_ || stopping_;
        woken_ = false;
        const auto now = Clock::now();
        std::erase_if(waiting_, [&](const Waiting& w) {
            const bool due = now >= w.pending->deadline || stopping_;
            if (!all && !due) return false;
            w.pending->last_chance = due;
            MHD_resume_connection(w.connection);
            return true;
        });
        if (stopping_) return;
    }
}

void HttpServer::stop() {
    if (!daemon_) return;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
    }
    resumer_wake_.notify_all();
    resumer_.join();  // every waiting request resumed: none may be left suspended at MHD_stop_daemon
    MHD_stop_daemon(daemon_);
    daemon_ = nullptr;
    listening_ = -1;  // closed by the daemon
}

}  // namespace rockdem::workbench
