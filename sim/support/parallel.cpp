#include "sim/support/parallel.h"

#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <thread>

namespace rockdem::sim::detail {
namespace {

// How long a thread that waits spins before it sleeps: a step's loops are separated by serial
// stretches of a few to some tens of microseconds, and a sleeping worker takes 5–50 µs to wake.
constexpr std::chrono::microseconds spin_time{50};

void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

// Waits until `value` differs from `seen`: spins for spin_time, then sleeps in the kernel
// (`sleeping` tells the thread that changes it to wake this one).
template <class T>
T wait_for_change(const std::atomic<T>& value, T seen, std::atomic<bool>& sleeping) {
    const auto spin_until = std::chrono::steady_clock::now() + spin_time;
    for (int spins = 0;; ++spins) {
        const T now = value.load(std::memory_order_acquire);
        if (now != seen) return now;
        if (spins % 64 == 63 && std::chrono::steady_clock::now() > spin_until) break;
        relax();
    }
    sleeping.store(true);  // sequentially consistent with the changer's load of `sleeping`
    T now;
    while ((now = value.load()) == seen) value.wait(seen);
    sleeping.store(false, std::memory_order_relaxed);
    return now;
}

// Set on the pool's workers, and on a caller while its loop runs: a loop inside a loop runs
// on the thread that meets it.
thread_local bool in_loop = false;

class Pool {
public:
    ~Pool() {
        stopping_ = true;
        for (Worker& w : workers_) wake(w);
        for (Worker& w : workers_) w.thread.join();
    }

    void run(int parts, void (*call)(const void*, int), const void* context) {
        std::unique_lock lock(busy_, std::defer_lock);
        if (in_loop || !lock.try_lock()) {
            for (int part = 0; part < parts; ++part) call(context, part);
            return;
        }
        while (int(workers_.size()) < parts - 1) {
            Worker& w = workers_.emplace_back();
            w.thread = std::thread([this, &w, part = int(workers_.size())] { serve(w, part); });
        }
        in_loop = true;
        call_ = call;
        context_ = context;
        pending_.store(parts - 1, std::memory_order_relaxed);
        for (int part = 1; part < parts; ++part) wake(workers_[std::size_t(part - 1)]);
        call(context, 0);
        for (int left = pending_.load(std::memory_order_acquire); left != 0;) left = wait_for_change(pending_, left, caller_sleeping_);
        in_loop = false;
    }

private:
    struct alignas(64) Worker {
        std::atomic<std::uint32_t> ticket{0};  // incremented for each part it is given
        std::atomic<bool> sleeping{false};
        std::thread thread;
    };

    void wake(Worker& w) {
        w.ticket.fetch_add(1);  // sequentially consistent with the worker's store of `sleeping`
        if (w.sleeping.load()) w.ticket.notify_one();
    }

    void serve(Worker& w, int part) {
        in_loop = true;
        for (std::uint32_t seen = 0;;) {
            seen = wait_for_change(w.ticket, seen, w.sleeping);
            if (stopping_) return;
            call_(context_, part);
            if (pending_.fetch_sub(1) == 1 && caller_sleeping_.load()) pending_.notify_one();
        }
    }

    std::mutex busy_;             // held by the thread whose loop the pool is running
    std::deque<Worker> workers_;  // a deque: a worker's address is fixed once it runs
    void (*call_)(const void*, int) = nullptr;
    const void* context_ = nullptr;
    std::atomic<int> pending_{0};  // parts given to workers and not yet done
    std::atomic<bool> caller_sleeping_{false};
    std::atomic<bool> stopping_{false};
};

}  // namespace

void run_parts(int parts, void (*call)(const void* context, int part), const void* context) {
    static Pool pool;
    pool.run(parts, call, context);
}

}  // namespace rockdem::sim::detail
