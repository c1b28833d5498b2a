// The live workbench's HTTP/1.1 server, on GNU libmicrohttpd (docs/serve.md, "Security"). One
// thread polls every connection (epoll), so a slow, silent or half-open client costs a
// connection slot and its bounded buffer, never a thread: with cpp-httplib's thread per
// connection, a few hundred of them held every worker. Every bound is in `HttpLimits`.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

struct MHD_Daemon;
struct MHD_Connection;

namespace rockdem::workbench {

struct HttpRequest {
    std::string method, path, body;
    std::map<std::string, std::string> query;
    std::string query_value(const std::string& name) const;  // "" when absent
};

struct HttpReply {
    int status = 200;
    std::string content_type = "application/json", body;
    std::vector<std::pair<std::string, std::string>> headers;
};

// A JSON reply {"error": why}.
HttpReply error_reply(int status, const std::string& why);

struct HttpLimits {
    std::size_t max_body_bytes = 64 * 1024;  // more: 413 before it is read; chunked: 411
    unsigned connections = 1000;              // more are closed as they come
    unsigned idle_seconds = 2;                // a connection that neither sends nor takes this long is closed
    std::size_t connection_buffer_bytes = 32 * 1024;  // the request line and headers must fit (else 431)
};

class HttpServer {
public:
    // A route's answer, or none yet: a route given patience is asked again when `wake` is called
    // or its patience has run out, and must answer when asked with `last_chance`.
    using Route = std::function<std::optional<HttpReply>(const HttpRequest&, bool last_chance)>;

    // Listens on address:port at once (a port in use throws, saying so); serves from `start`.
    HttpServer(const std::string& address, int port, HttpLimits limits);
    ~HttpServer();
    HttpServer(const HttpServer&) = delete;
    HttpServer& operator=(const HttpServer&) = delete;

    void route(const std::string& method, const std::string& path, Route route,
               std::chrono::milliseconds patience = std::chrono::milliseconds(0));
    void start();
    // What a waiting route waits for may have happened: every waiting request is asked again.
    void wake();
    // Waiting requests get their last chance, then every connection is closed. Idempotent.
    void stop();

    struct Pending;  // one request, from its headers to its reply

private:
    struct Endpoint {
        Route route;
        std::chrono::milliseconds patience;
    };
    struct Waiting {
        MHD_Connection* connection;
        Pending* pending;
    };

    friend struct HttpServerCallbacks;
    int answer(MHD_Connection* connection, Pending& pending);
    void resume_due();  // the resumer thread

    HttpLimits limits_;
    int listening_ = -1;
    MHD_Daemon* daemon_ = nullptr;
    std::map<std::pair<std::string, std::string>, Endpoint> endpoints_;  // by method and path

    std::mutex mutex_;  // the waiting requests and the resumer's flags
    std::condition_variable resumer_wake_;
    std::vector<Waiting> waiting_;
    std::atomic<std::uint64_t> wakes_{0};
    bool woken_ = false, stopping_ = false;
    std::thread resumer_;
};

}  // namespace rockdem::workbench
