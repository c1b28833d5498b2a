#include "workbench/system/interrupt.h"

#include <csignal>
#include <cstring>
#include <unistd.h>

namespace rockdem::workbench {

namespace {

volatile std::sig_atomic_t requests = 0;
// The handler reads the path only while `in_progress` is set, and the path is changed only
// while it is clear.
volatile std::sig_atomic_t in_progress = 0;
char in_progress_path[4096];
struct sigaction previous_int, previous_term;

void on_signal(int) {
    const std::sig_atomic_t before = requests;
    requests = before + 1;
    if (before == 0) return;
    if (in_progress) unlink(in_progress_path);
    constexpr char message[] = "\nrockdem: interrupted twice: stopped at once\n";
    [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, message, sizeof message - 1);
    _exit(130);
}

}  // namespace

InterruptHandlers::InterruptHandlers() {
    requests = 0;
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int);
    sigaction(SIGTERM, &action, &previous_term);
}

InterruptHandlers::~InterruptHandlers() {
    sigaction(SIGINT, &previous_int, nullptr);
    sigaction(SIGTERM, &previous_term, nullptr);
}

bool interrupt_requested() { return requests > 0; }

void set_file_in_progress(const std::filesystem::path& temporary) {
    in_progress = 0;
    const std::string text = temporary.string();
    if (text.empty() || text.size() >= sizeof in_progress_path) return;
    std::memcpy(in_progress_path, text.c_str(), text.size() + 1);
    in_progress = 1;
}

}  // namespace rockdem::workbench
