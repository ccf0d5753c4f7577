#include "dataset/task_workers.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <condition_variable>
#include <mutex>
#include <new>
#include <optional>
#include <vector>

#include "algorithms/page_memory.hpp"

namespace sm::dataset {

namespace fs = std::filesystem;

namespace {

// One request or reply is one write of a fixed size, under PIPE_BUF: it arrives whole.
struct Request {
  std::uint64_t task = 0;
  char log[4000] = {};
};
// Two replies a task: "computed" when the worker can take its next task, "finished" once the
// task's outputs are in place (or it failed), with run-task's exit code.
struct Reply {
  std::uint64_t task = 0;
  std::uint64_t finished = 0;
  std::int64_t exit_code = 0;
  std::uint64_t peak_rss_kib = 0;
};
static_assert(sizeof(Request) <= PIPE_BUF && sizeof(Reply) <= PIPE_BUF);

bool read_whole(int fd, void* data, std::size_t size) {
  auto* p = static_cast<char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, p + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// The heap the worker's tasks will share, kept and backed by huge pages where the kernel allows
// them (transparent huge pages in "madvise" mode, Debian's default). Freed memory stays in the
// heap for the next task, its pages already mapped. The first task still touches every page
// of its working set once: on the test VM a fresh 4 KiB page costs about 16 µs, and a
// 100k-vertex task touches 11,000 of them (0.18 s, twice a later task's time); a 2 MiB page
// takes 512 of them in one fault.
void prepare_heap(std::uint64_t memory_limit_bytes) {
  constexpr std::size_t kHuge = std::size_t{2} << 20, kGrowth = std::size_t{64} << 20;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, static_cast<int>(kGrowth));  // the heap grows 64 MiB at a time
  // A block larger than the runner's free chunks comes from the top of the heap, which grows
  // by the pad: the fresh range after it is advised before anything touches it.
  void* block = std::malloc(8 * kHuge);
  if (!block) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(block) + kHuge - 1) & ~(kHuge - 1);
  const auto end = reinterpret_cast<std::uintptr_t>(::sbrk(0)) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  std::free(block);
  // The algorithms' bulk blocks (mapped apart from the heap) are kept for the next task too;
  // under a memory limit a sixteenth of it at most, and given back when an allocation fails.
  std::uint64_t kept = std::uint64_t{256} << 20;
  if (memory_limit_bytes > 0) kept = std::min(kept, memory_limit_bytes / 16);
  algo::keep_freed_pages(static_cast<std::size_t>(kept));
  std::set_new_handler([] {
    if (!algo::release_freed_pages()) throw std::bad_alloc();
  });
}

// The worker's second thread: it commits one computed task at a time (flush, rename: mostly
// waiting on the disk) while the worker's main thread computes the next. Its stack is small, as
// a commit needs little and the task's memory limit (DS-17) counts the stack's address space.
// Where no thread can be made, the commits run on the main thread.
class Committer {
 public:
  explicit Committer(int out) : out_(out) {
    pthread_attr_t attr;
    if (::pthread_attr_init(&attr) != 0) return;
    ::pthread_attr_setstacksize(&attr, std::size_t{256} << 10);
    running_ = ::pthread_create(&thread_, &attr, [](void* self) -> void* {
      static_cast<Committer*>(self)->loop();
      return nullptr;
    }, this) == 0;
    ::pthread_attr_destroy(&attr);
  }
  ~Committer() {
    if (!running_) return;
    {
      std::unique_lock lock(mutex_);
      idle_.wait(lock, [this] { return !job_; });
      stop_ = true;
    }
    wake_.notify_one();
    ::pthread_join(thread_, nullptr);
  }
  Committer(const Committer&) = delete;
  Committer& operator=(const Committer&) = delete;

  // Hands over the commit of `task`; `log` is the task's log, which the commit reports into and
  // closes. Call wait_idle() first: one commit at a time.
  void commit(std::uint64_t task, TaskCommit finish, int log, std::uint64_t peak_rss_kib) {
    Job job{task, std::move(finish), log, peak_rss_kib};
    if (!running_) return run(job);
    std::unique_lock lock(mutex_);
    job_ = std::move(job);
    wake_.notify_one();
  }
  void wait_idle() {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [this] { return !job_; });
  }

 private:
  struct Job {
    std::uint64_t task;
    TaskCommit finish;
    int log;
    std::uint64_t peak_rss_kib;
  };
  void run(Job& job) const {
    Reply reply;
    reply.task = job.task;
    reply.finished = 1;
    reply.exit_code = job.finish(job.log >= 0 ? job.log : STDERR_FILENO);
    reply.peak_rss_kib = job.peak_rss_kib;
    if (job.log >= 0) ::close(job.log);
    (void)!::write(out_, &reply, sizeof reply);  // a runner that is gone cannot be told
  }
  void loop() {
    std::unique_lock lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return job_ || stop_; });
      if (!job_) return;
      lock.unlock();
      run(*job_);
      lock.lock();
      job_.reset();
      idle_.notify_all();
    }
  }
  int out_;
  pthread_t thread_{};
  bool running_ = false;
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<Job> job_;
  bool stop_ = false;
};

[[noreturn]] void worker_main(int in, int out, const TaskCompute& compute, std::uint64_t memory_limit_bytes) {
  prepare_heap(memory_limit_bytes);
  {
    Committer committer(out);
    Request request;
    while (read_whole(in, &request, sizeof request)) {
      request.log[sizeof request.log - 1] = 0;
      const int log = ::open(request.log, O_CREAT | O_WRONLY | O_TRUNC | O_CLOEXEC, 0644);
      if (log >= 0) {
        ::dup2(log, STDOUT_FILENO);
        ::dup2(log, STDERR_FILENO);
      }
      reset_peak_rss();
      TaskCommit finish = compute(static_cast<std::size_t>(request.task));
      std::fflush(nullptr);
      Reply computed;
      computed.task = request.task;
      computed.peak_rss_kib = peak_rss_kib();
      committer.wait_idle();  // one commit behind at most: a task computed waits for the last to land
      if (::write(out, &computed, sizeof computed) != static_cast<ssize_t>(sizeof computed)) break;
      committer.commit(request.task, std::move(finish), log, computed.peak_rss_kib);
    }
  }  // the last commit lands before the worker ends
  std::fflush(nullptr);
  ::_exit(0);  // not exit(): the runner's static objects and atexit handlers are not the worker's
}

}  // namespace

TaskWorkers::TaskWorkers(TaskCompute compute, std::uint64_t memory_limit_bytes, std::vector<std::vector<int>> cpus_of_slot)
    : compute_(std::move(compute)), memory_limit_(memory_limit_bytes), cpus_(std::move(cpus_of_slot)), workers_(cpus_.size()), events_(cpus_.size()) {
  // A request written to a worker that has just died must fail with EPIPE, not end the runner.
  previous_sigpipe_ = ::signal(SIGPIPE, SIG_IGN);
}

TaskWorkers::~TaskWorkers() {
  for (auto& w : workers_) retire(w);
  ::signal(SIGPIPE, previous_sigpipe_);
}

void TaskWorkers::retire(Worker& w) {
  if (w.to >= 0) ::close(w.to);  // the worker reads the end and exits
  if (w.from >= 0) ::close(w.from);
  if (w.pid > 0) ::waitpid(w.pid, nullptr, 0);
  w = Worker{};
}

Status TaskWorkers::launch(std::size_t slot) {
  int request[2], reply[2];
  if (::pipe2(request, O_CLOEXEC) != 0) return Error(ErrorCode::io, std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(reply, O_CLOEXEC) != 0) {
    ::close(request[0]);
    ::close(request[1]);
    return Error(ErrorCode::io, std::string("pipe: ") + std::strerror(errno));
  }
  const ChildLimits limits(memory_limit_, cpus_[slot]);
  std::fflush(nullptr);  // or the worker would write what this process had buffered into its first task's log
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    for (const int fd : {request[0], request[1], reply[0], reply[1]}) ::close(fd);
    return Error(ErrorCode::io, std::string("cannot start a task process: ") + std::strerror(error));
  }
  if (pid == 0) {
    ::close(request[1]);
    ::close(reply[0]);
    // The other slots' pipes stay open in this copy of the runner; closing them lets those
    // workers see the end of their requests when the runner closes its side.
    for (const auto& other : workers_) {
      if (other.to >= 0) ::close(other.to);
      if (other.from >= 0) ::close(other.from);
    }
    ::signal(SIGINT, SIG_DFL);  // what exec would have reset: the runner's stop handlers
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    limits.apply();
    worker_main(request[0], reply[1], compute_, memory_limit_);
  }
  ::close(request[0]);
  ::close(reply[1]);
  ::fcntl(reply[0], F_SETFL, ::fcntl(reply[0], F_GETFL) | O_NONBLOCK);
  workers_[slot] = Worker{pid, request[1], reply[0], {}};
  return {};
}

Result<pid_t> TaskWorkers::start(std::size_t slot, std::size_t task, const fs::path& log) {
  Request request;
  request.task = task;
  const std::string path = log.string();
  if (path.size() >= sizeof request.log) return Error(ErrorCode::invalid_argument, "the log path is too long", path);
  std::memcpy(request.log, path.c_str(), path.size() + 1);
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (workers_[slot].pid == 0) SM_TRY(launch(slot));
    if (::write(workers_[slot].to, &request, sizeof request) == static_cast<ssize_t>(sizeof request)) {
      workers_[slot].held.push_back(task);
      return workers_[slot].pid;
    }
    // It had died since its last task (or while committing it): a new one takes this task.
    bury(slot, wait_child(workers_[slot].pid));
  }
  return Error(ErrorCode::io, std::string("cannot hand the task to a task process: ") + std::strerror(errno));
}

void TaskWorkers::read_replies(std::size_t slot) {
  Worker& w = workers_[slot];
  Reply r;
  while (w.from >= 0 && ::read(w.from, &r, sizeof r) == static_cast<ssize_t>(sizeof r)) {
    const auto task = static_cast<std::size_t>(r.task);
    events_[slot].push_back({task, r.finished != 0, ChildExit{static_cast<int>(r.exit_code), 0, r.peak_rss_kib}});
    if (r.finished) std::erase(w.held, task);
  }
}

void TaskWorkers::bury(std::size_t slot, const ChildExit& exit) {
  Worker& w = workers_[slot];
  w.pid = 0;  // reaped
  read_replies(slot);  // it may have answered just before it ended
  for (const std::size_t task : w.held) events_[slot].push_back({task, true, exit});
  retire(w);
}

std::vector<WorkerEvent> TaskWorkers::poll(std::size_t slot) {
  read_replies(slot);
  if (workers_[slot].pid > 0 && !workers_[slot].held.empty())
    if (auto exit = poll_child(workers_[slot].pid)) bury(slot, *exit);
  return std::exchange(events_[slot], {});
}

void TaskWorkers::wait(int timeout_ms) const {
  std::vector<pollfd> replies;
  for (const auto& w : workers_)
    if (w.from >= 0) replies.push_back(pollfd{w.from, POLLIN, 0});
  (void)::poll(replies.data(), replies.size(), timeout_ms);  // a signal or nothing to wait on: the caller polls anyway
}

void TaskWorkers::kill_all(int signal) {
  for (const auto& w : workers_)
    if (w.pid > 0) ::kill(w.pid, signal);
}

}  // namespace sm::dataset
