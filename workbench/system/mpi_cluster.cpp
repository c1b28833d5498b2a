#include "workbench/system/mpi_cluster.h"

#include "workbench/system/output_files.h"
#include "sim/support/serialize.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <unistd.h>
#include <utility>

namespace rockdem::workbench {

namespace fs = std::filesystem;

namespace {

// Worker → 0: ready (once, at the start), result (and ready again). 0 → worker: task, stop.
enum Tag : int { ready = 1, task = 2, stop = 3, result = 4 };

// Open MPI's blocking calls spin a core while they wait; on a machine whose every core runs a
// task that would slow the tasks. So waiting is polling with a sleep.
constexpr auto poll_interval = std::chrono::milliseconds(1);

void send(int to, Tag tag, const std::string& bytes) {
    if (bytes.size() > std::size_t(INT_MAX))
        throw std::runtime_error("a task's result of " + std::to_string(bytes.size()) + " bytes is more than one MPI message carries (2 GB)");
    MPI_Send(bytes.data(), int(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// The message `status` announced, whole.
std::string receive(const MPI_Status& status) {
    int size = 0;
    MPI_Get_count(&status, MPI_BYTE, &size);
    std::string bytes(std::size_t(size), '\0');
    MPI_Recv(bytes.data(), size, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return bytes;
}

std::optional<MPI_Status> message_waiting(int from) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    return flag ? std::optional<MPI_Status>(status) : std::nullopt;
}

MPI_Status wait_for_message(int from) {
    for (;;) {
        if (const std::optional<MPI_Status> status = message_waiting(from)) return *status;
        std::this_thread::sleep_for(poll_interval);
    }
}

// Every file under `folder`, by path relative to it (sorted), with its bytes.
void put_files(sim::ByteWriter& out, const fs::path& folder) {
    std::vector<fs::path> files;
    if (fs::exists(folder))
        for (const fs::directory_entry& e : fs::recursive_directory_iterator(folder))
            if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    out.put(std::uint64_t(files.size()));
    for (const fs::path& file : files) {
        std::ifstream in(file, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        out.put(std::string_view(fs::relative(file, folder).generic_string()));
        out.put(std::string_view(bytes));
    }
}

// A worker's result: the task, what it measured, and the files it wrote, written into the
// task's folder here. Files are written before the outcome counts, so a failure to write is
// the task's failure.
std::pair<std::size_t, TaskOutcome> take_result(const std::string& bytes, const std::vector<Task>& tasks, int worker) {
    sim::ByteReader in(bytes);
    const std::size_t index = std::size_t(in.get<std::uint64_t>());
    TaskOutcome outcome;
    in.get(outcome.value);
    in.get(outcome.error);
    in.get(outcome.seconds);
    outcome.rank = worker;
    for (std::size_t n = std::size_t(in.get<std::uint64_t>()); n > 0; --n) {
        std::string name, content;
        in.get(name);
        in.get(content);
        try {
            const fs::path path = tasks.at(index).folder / name;
            fs::create_directories(path.parent_path());
            write_file_atomically(path, content);
        } catch (const std::exception& e) {
            if (outcome.error.empty()) outcome.error = std::string("its files did not reach rank 0: ") + e.what();
        }
    }
    return {index, outcome};
}

}  // namespace

bool launched_by_mpi() {
    for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
        if (std::getenv(variable)) return true;
    return false;
}

std::string mpi_library_version() {
    char text[MPI_MAX_LIBRARY_VERSION_STRING];
    int length = 0;
    MPI_Get_library_version(text, &length);
    std::string version(text, std::size_t(length));
    return version.substr(0, version.find_first_of(",\n"));
}

MpiCluster::MpiCluster(int& argc, char**& argv, TaskTable kinds) : kinds_(std::move(kinds)) {
    // Rank 0 talks MPI from a second thread while its main thread runs a task (run()).
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    // Ranks are one per core: llvmpipe's own render threads (one per core by default) would only
    // contend with the other ranks' runs. Pixels are the same on any count (stack-notes.md).
    if (size_ > 1) setenv("LP_NUM_THREADS", "1", 0);
    if (provided < MPI_THREAD_SERIALIZED) {
        if (rank_ == 0) std::fprintf(stderr, "rockdem: this MPI library offers no thread support: every run stays on rank 0\n");
        size_ = 1;
    }
}

MpiCluster::~MpiCluster() {
    if (rank_ == 0 && size_ > 1) {
        // Workers not heard from yet are about to say they are ready: let them, then stop all.
        while (int(idle_.size()) < size_ - 1) {
            const MPI_Status status = wait_for_message(MPI_ANY_SOURCE);
            receive(status);
            idle_.push_back(status.MPI_SOURCE);
        }
        for (int worker = 1; worker < size_; ++worker) send(worker, stop, {});
        if (remote_tasks_ > 0)
            std::fprintf(stderr, "rockdem: MPI: %zu tasks over %d ranks (%.4g s of runs in all), %zu of them on other ranks; rank 0 took "
                                 "%.4g MB of their results and files in %.4g s\n",
                         tasks_, size_, task_seconds_, remote_tasks_, double(gathered_bytes_) / 1e6, gather_seconds_);
    }
    MPI_Finalize();
}

int MpiCluster::serve() {
    if (size_ == 1) return 0;
    const fs::path scratch = fs::temp_directory_path() / ("rockdem-rank" + std::to_string(rank_) + "-" + std::to_string(getpid()));
    send(0, ready, {});
    for (;;) {
        const MPI_Status status = wait_for_message(0);
        const std::string message = receive(status);
        if (status.MPI_TAG == stop) break;
        sim::ByteReader in(message);
        const std::uint64_t index = in.get<std::uint64_t>();
        Task t;
        std::string kind, destination;
        in.get(kind);
        const auto known = std::find_if(kinds_.begin(), kinds_.end(), [&](const TaskKind* k) { return kind == k->name; });
        if (known == kinds_.end()) throw std::logic_error("rank " + std::to_string(rank_) + ": no task kind \"" + kind + "\" in its task table");
        t.kind = *known;
        in.get(t.input);
        in.get(destination);
        fs::remove_all(scratch);
        TaskOutcome outcome = run_task(t, scratch);
        // A message that names the folder names the one its files go to, as on one process.
        // (on past each replacement: a destination holding the scratch path would loop for ever)
        for (std::size_t at = 0; !destination.empty() && (at = outcome.error.find(scratch.string(), at)) != std::string::npos; at += destination.size())
            outcome.error.replace(at, scratch.string().size(), destination);
        const auto result_of = [&](const TaskOutcome& o, bool with_files) {
            sim::ByteWriter out;
            out.put(index);
            out.put(std::string_view(o.value));
            out.put(std::string_view(o.error));
            out.put(o.seconds);
            if (with_files) put_files(out, scratch);
            else out.put(std::uint64_t(0));
            return out.bytes();
        };
        std::string reply = result_of(outcome, true);
        if (reply.size() > std::size_t(INT_MAX)) {
            TaskOutcome too_big = outcome;
            too_big.error = "its files (" + std::to_string(reply.size() / 1000000) + " MB) are more than one MPI message carries (2 GB): " +
                            "fewer frames (output.frames) make them smaller";
            reply = result_of(too_big, false);
        }
        fs::remove_all(scratch);
        send(0, result, reply);
    }
    return 0;
}

std::vector<TaskOutcome> MpiCluster::run(const std::vector<Task>& tasks, const FirstTask& first, const TaskStarting& starting) {
    std::vector<TaskOutcome> outcomes(tasks.size());
    std::mutex lock;  // `next` and `starting`
    std::size_t next = 1;  // task 0 is this rank's first
    const auto take = [&]() -> std::optional<std::size_t> {
        const std::lock_guard<std::mutex> guard(lock);
        if (next == tasks.size()) return std::nullopt;
        return next++;
    };
    const auto all_taken = [&] {
        const std::lock_guard<std::mutex> guard(lock);
        return next == tasks.size();
    };
    const auto announce = [&](std::size_t k, int rank) {
        const std::lock_guard<std::mutex> guard(lock);
        if (starting) starting(k, rank);
    };
    // The other thread talks to the workers; this one runs tasks, as they all do.
    const auto coordinate = [&] {
        int outstanding = 0;
        for (;;) {
            while (!idle_.empty()) {
                const std::optional<std::size_t> k = take();
                if (!k) break;
                sim::ByteWriter out;
                out.put(std::uint64_t(*k));
                out.put(std::string_view(tasks[*k].kind->name));
                out.put(std::string_view(tasks[*k].input));
                out.put(std::string_view(tasks[*k].folder.string()));
                announce(*k, idle_.back());
                send(idle_.back(), task, out.bytes());
                idle_.pop_back();
                ++outstanding;
            }
            if (outstanding == 0 && all_taken()) break;
            const std::optional<MPI_Status> status = message_waiting(MPI_ANY_SOURCE);
            if (!status) {
                std::this_thread::sleep_for(poll_interval);
                continue;
            }
            const auto taking = std::chrono::steady_clock::now();
            const std::string message = receive(*status);
            if (status->MPI_TAG == result) {
                auto [index, outcome] = take_result(message, tasks, status->MPI_SOURCE);
                outcomes[index] = std::move(outcome);
                --outstanding;
                ++remote_tasks_;
                gathered_bytes_ += message.size();
                gather_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - taking).count();
            }
            idle_.push_back(status->MPI_SOURCE);
        }
    };
    std::thread coordinator([&] {
        // A coordinator that cannot go on leaves tasks nobody collects: the job ends, saying why.
        try {
            coordinate();
        } catch (const std::exception& e) {
            std::fprintf(stderr, "rockdem: MPI: rank 0 cannot hand out tasks: %s\n", e.what());
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
    });
    for (std::optional<std::size_t> k = 0; k; k = take()) {
        announce(*k, 0);
        outcomes[*k] = *k == 0 && first ? run_as_task(first) : run_task(tasks[*k], tasks[*k].folder);
    }
    coordinator.join();
    tasks_ += tasks.size();
    for (const TaskOutcome& o : outcomes) task_seconds_ += o.seconds;
    return outcomes;
}

}  // namespace rockdem::workbench
