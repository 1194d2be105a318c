#include "processes.hpp"

#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <thread>
#include <utility>

#include <fcntl.h>
#include <unistd.h>

#ifdef LIRACO_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only: MPI's C++ bindings are deprecated and need their own library
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace liraco::app {
namespace {

int rank_ = 0, size_ = 1;
#ifdef LIRACO_HAVE_MPI
bool mpi_started_ = false;
#endif
std::string prefix_;

// Unbuffered writes to a file descriptor: the real stderr once the other ranks' fd 2 is /dev/null.
class FdBuffer final : public std::streambuf {
 public:
  void set_fd(int fd) { fd_ = fd; }

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return 0;
    const char byte = static_cast<char>(c);
    return xsputn(&byte, 1) == 1 ? c : traits_type::eof();
  }
  std::streamsize xsputn(const char* text, std::streamsize count) override {
    std::streamsize written = 0;
    while (written < count) {
      const ssize_t n = ::write(fd_, text + written, static_cast<std::size_t>(count - written));
      if (n <= 0) break;
      written += n;
    }
    return written;
  }

 private:
  int fd_ = STDERR_FILENO;
};
FdBuffer stderr_buffer;
std::ostream real_stderr(&stderr_buffer);

bool launched_by_mpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

#ifdef LIRACO_HAVE_MPI

constexpr int kTaskTag = 1, kResultTag = 2;
constexpr std::uint64_t kStop = ~std::uint64_t{0};

// The tasks still to hand out, shared by the root's MPI loop and its own computing thread.
class TaskQueue {
 public:
  explicit TaskQueue(const std::vector<std::size_t>& tasks) : tasks_(tasks) {}
  std::optional<std::size_t> take() {
    std::lock_guard lock(mutex_);
    if (next_ == tasks_.size()) return std::nullopt;
    return tasks_[next_++];
  }
  void close() {
    std::lock_guard lock(mutex_);
    next_ = tasks_.size();
  }
  void finished(std::size_t task, std::vector<double>&& result) {
    std::lock_guard lock(mutex_);
    done_.emplace_back(task, std::move(result));
  }
  void failed(std::exception_ptr error) {
    std::lock_guard lock(mutex_);
    error_ = error;
    next_ = tasks_.size();
  }
  std::deque<std::pair<std::size_t, std::vector<double>>> collect() {
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(error_);
    return std::exchange(done_, {});
  }

 private:
  const std::vector<std::size_t>& tasks_;
  std::mutex mutex_;
  std::size_t next_ = 0;
  std::deque<std::pair<std::size_t, std::vector<double>>> done_;
  std::exception_ptr error_;
};

void send_task(int worker, std::uint64_t task) { MPI_Send(&task, 1, MPI_UINT64_T, worker, kTaskTag, MPI_COMM_WORLD); }

void sleep_briefly() { std::this_thread::sleep_for(std::chrono::microseconds(200)); }

// Dynamic load balancing: every rank holds one task at a time and gets the next when it returns
// a result; the root's own thread takes from the same queue. Only this (the main) thread calls
// MPI (MPI_THREAD_FUNNELED); it polls without blocking so that it never spins a core.
class MpiTaskFarm final : public TaskFarm {
 public:
  bool is_root() const override { return rank_ == 0; }
  int processes() const override { return size_; }

  void run(const std::vector<std::size_t>& tasks, const TaskBody& body, const TaskSink& sink) const override {
    if (rank_ == 0)
      serve(tasks, body, sink);
    else
      work(body);
  }

  void broadcast(std::vector<double>& values) const override {
    std::uint64_t count = values.size();
    MPI_Bcast(&count, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    values.resize(count);
    constexpr std::uint64_t kChunk = 1ULL << 26;
    for (std::uint64_t at = 0; at < count; at += kChunk)
      MPI_Bcast(values.data() + at, static_cast<int>(std::min(kChunk, count - at)), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  }

 private:
  static void serve(const std::vector<std::size_t>& tasks, const TaskBody& body, const TaskSink& sink) {
    TaskQueue queue(tasks);
    std::thread own([&] {
      try {
        while (const auto task = queue.take()) queue.finished(*task, body(*task));
      } catch (...) {
        queue.failed(std::current_exception());
      }
    });
    struct Join {
      TaskQueue& queue;
      std::thread& thread;
      ~Join() {
        queue.close();
        thread.join();
      }
    } join{queue, own};
    for (int worker = 1; worker < size_; ++worker) send_task(worker, queue.take().value_or(kStop));
    std::size_t received = 0;
    while (received < tasks.size()) {
      bool idle = true;
      int arrived = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &arrived, &status);
      if (arrived) {
        int count = 0;
        MPI_Get_count(&status, MPI_DOUBLE, &count);
        std::vector<double> message(static_cast<std::size_t>(count));
        MPI_Recv(message.data(), count, MPI_DOUBLE, status.MPI_SOURCE, kResultTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        send_task(status.MPI_SOURCE, queue.take().value_or(kStop));  // before the sink: the worker goes on at once
        if (message.empty()) throw std::runtime_error("rank " + std::to_string(status.MPI_SOURCE) + " sent an empty result");
        sink(static_cast<std::size_t>(std::bit_cast<std::uint64_t>(message.front())), std::vector<double>(message.begin() + 1, message.end()));
        ++received;
        idle = false;
      }
      for (auto& [task, result] : queue.collect()) {
        sink(task, std::move(result));
        ++received;
        idle = false;
      }
      if (idle) sleep_briefly();
    }
  }

  static void work(const TaskBody& body) {
    while (true) {
      std::uint64_t task = kStop;
      MPI_Request request;
      MPI_Irecv(&task, 1, MPI_UINT64_T, 0, kTaskTag, MPI_COMM_WORLD, &request);
      for (int done = 0; !done;) {
        MPI_Test(&request, &done, MPI_STATUS_IGNORE);
        if (!done) sleep_briefly();
      }
      if (task == kStop) return;
      std::vector<double> message{std::bit_cast<double>(task)};  // the id, exactly
      const std::vector<double> result = body(static_cast<std::size_t>(task));
      message.insert(message.end(), result.begin(), result.end());
      MPI_Send(message.data(), static_cast<int>(message.size()), MPI_DOUBLE, 0, kResultTag, MPI_COMM_WORLD);
    }
  }
};

#endif  // LIRACO_HAVE_MPI

}  // namespace

void start_processes(int& argc, char**& argv) {
#ifdef LIRACO_HAVE_MPI
  if (!launched_by_mpirun()) return;
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS || provided < MPI_THREAD_FUNNELED)
    throw std::runtime_error("MPI could not start with threads (MPI_THREAD_FUNNELED)");
  mpi_started_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (size_ > 1) prefix_ = "rank " + std::to_string(rank_) + ": ";
  if (rank_ != 0) {  // the root alone prints: progress, warnings and results would repeat on every rank
    std::fflush(nullptr);
    stderr_buffer.set_fd(::dup(STDERR_FILENO));
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (null_fd >= 0) {
      ::dup2(null_fd, STDOUT_FILENO);
      ::dup2(null_fd, STDERR_FILENO);
      ::close(null_fd);
    }
  }
#else
  (void)argc;
  (void)argv;
  if (launched_by_mpirun())
    throw std::runtime_error("this liraco was built without MPI (install libopenmpi-dev and rebuild): under mpirun every "
                             "rank would repeat the whole run");
#endif
}

void finish_processes() {
#ifdef LIRACO_HAVE_MPI
  if (!mpi_started_) return;
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  for (int done = 0; !done;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  MPI_Finalize();
  mpi_started_ = false;
#endif
}

void abort_processes(int exit_code) {
#ifdef LIRACO_HAVE_MPI
  if (mpi_started_ && size_ > 1) {
    real_stderr.flush();
    MPI_Abort(MPI_COMM_WORLD, exit_code);
  }
  if (mpi_started_) MPI_Finalize();
#endif
  std::exit(exit_code);
}

void check_runs_on_processes(const std::string& command) {
  if (size_ == 1 || command == "landscape" || command == "trials" || command == "study" || command == "calibrate") return;
  throw std::invalid_argument("'" + command + "' does not spread across MPI ranks (landscape, trials, study and calibrate "
                              "--global do): run it without mpirun");
}

const TaskFarm& process_farm() {
#ifdef LIRACO_HAVE_MPI
  static const MpiTaskFarm farm;
  if (mpi_started_ && size_ > 1) return farm;
#endif
  return serial_task_farm();
}

bool is_root_process() { return rank_ == 0; }
int process_rank() { return rank_; }
int process_count() { return size_; }
std::ostream& error_stream() { return real_stderr; }
const char* rank_prefix() { return prefix_.c_str(); }

}  // namespace liraco::app
