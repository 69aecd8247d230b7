#include "gpcddp/montecarlo/mpi_scheduler.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace gpcddp::montecarlo {
namespace {

// Messages between the workers and rank 0, each tagged with its run (runTag): a worker that is
// done with one run may already ask for the next while rank 0 still serves the others.
enum Tag : int {
  kRequest = 11,  // worker -> 0: give me a unit (int: the results it sent in this run so far)
  kReply = 12,    // 0 -> worker: a unit >= 0, kDone, or kAbortBase - signal (0: a failure)
  kResult = 13,   // worker -> 0: a unit's realizations (doubles, see pack)
  kStop = 14,     // worker -> 0: stopped by a signal (int signal); the worker is done
  kFailure = 15   // worker -> 0: failed (chars: the message); the worker is done
};
constexpr int kDone = -1, kAbortBase = -2;
constexpr int kRuns = 2048;  // runs told apart by their tags (32767 is the least MPI_TAG_UB)

int runTag(Tag tag, int run) {
  return tag + 16 * (run % kRuns);
}

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// A unit as doubles: [unit, count, p, n, knots, m, N], then per realization its parameters,
// states (column-major), controls, solve times, cycle outcomes, cycle iterations, violations and
// stationarities, status, controller status and parameter redraws (the integers are exact in
// double).
std::vector<double> pack(int unit, const std::vector<Realization>& chunk) {
  std::vector<double> b;
  const Realization& r0 = chunk.front();
  b.insert(b.end(),
           {static_cast<double>(unit), static_cast<double>(chunk.size()),
            static_cast<double>(r0.parameters.size()), static_cast<double>(r0.states.rows()),
            static_cast<double>(r0.states.cols()), static_cast<double>(r0.controls.rows()),
            static_cast<double>(r0.controls.cols())});
  for (const Realization& r : chunk) {
    b.insert(b.end(), r.parameters.data(), r.parameters.data() + r.parameters.size());
    b.insert(b.end(), r.states.data(), r.states.data() + r.states.size());
    b.insert(b.end(), r.controls.data(), r.controls.data() + r.controls.size());
    b.insert(b.end(), r.solveTime.data(), r.solveTime.data() + r.solveTime.size());
    for (Eigen::Index k = 0; k < r.cycleOutcome.size(); ++k) b.push_back(r.cycleOutcome[k]);
    for (Eigen::Index k = 0; k < r.cycleIterations.size(); ++k) b.push_back(r.cycleIterations[k]);
    b.insert(b.end(), r.cycleViolation.data(), r.cycleViolation.data() + r.cycleViolation.size());
    b.insert(b.end(), r.cycleStationarity.data(),
             r.cycleStationarity.data() + r.cycleStationarity.size());
    b.push_back(static_cast<double>(r.status));
    b.push_back(r.controllerStatus);
    b.push_back(r.parameterRedraws);
  }
  return b;
}

std::vector<Realization> unpack(const std::vector<double>& b, int& unit) {
  unit = static_cast<int>(b[0]);
  const auto count = static_cast<std::size_t>(b[1]);
  const auto p = static_cast<Eigen::Index>(b[2]), n = static_cast<Eigen::Index>(b[3]),
             knots = static_cast<Eigen::Index>(b[4]), m = static_cast<Eigen::Index>(b[5]),
             N = static_cast<Eigen::Index>(b[6]);
  std::vector<Realization> chunk(count);
  std::size_t at = 7;
  auto take = [&](double* out, Eigen::Index size) {
    std::copy(b.begin() + static_cast<std::ptrdiff_t>(at),
              b.begin() + static_cast<std::ptrdiff_t>(at + static_cast<std::size_t>(size)), out);
    at += static_cast<std::size_t>(size);
  };
  for (Realization& r : chunk) {
    r.parameters.resize(p);
    take(r.parameters.data(), p);
    r.states.resize(n, knots);
    take(r.states.data(), n * knots);
    r.controls.resize(m, N);
    take(r.controls.data(), m * N);
    r.solveTime.resize(N);
    take(r.solveTime.data(), N);
    r.cycleOutcome.resize(N);
    for (Eigen::Index k = 0; k < N; ++k) r.cycleOutcome[k] = static_cast<int>(b[at++]);
    r.cycleIterations.resize(N);
    for (Eigen::Index k = 0; k < N; ++k) r.cycleIterations[k] = static_cast<int>(b[at++]);
    r.cycleViolation.resize(N);
    take(r.cycleViolation.data(), N);
    r.cycleStationarity.resize(N);
    take(r.cycleStationarity.data(), N);
    r.status = static_cast<RealizationStatus>(static_cast<int>(b[at++]));
    r.controllerStatus = static_cast<int>(b[at++]);
    r.parameterRedraws = static_cast<int>(b[at++]);
  }
  return chunk;
}

// Completes a nonblocking operation by polling with short sleeps: a blocking MPI call spins at
// full speed, which on an oversubscribed node takes the cores from the ranks that compute.
void await(MPI_Request& request, const char* what) {
  for (int polls = 0;; ++polls) {
    int done = 0;
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), what);
    if (done) return;
    if (polls > 20) std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

void sendTo0(const void* data, int count, MPI_Datatype type, int tag) {  // tag: a runTag
  MPI_Request request;
  check(MPI_Isend(data, count, type, 0, tag, MPI_COMM_WORLD, &request), "MPI_Isend");
  await(request, "MPI_Isend");
}

// Sets a stop flag to `signal` unless a signal is already recorded there.
void raiseStop(std::atomic<int>* stop, int signal) {
  int expected = 0;
  if (stop) stop->compare_exchange_strong(expected, signal);
}

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  int initialized = 0;
  check(MPI_Initialized(&initialized), "MPI_Initialized");
  if (!initialized) {
    if (!launchedByMpi()) return;
    int provided = 0;
    check(MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
    initializedHere_ = true;
    if (provided < MPI_THREAD_SERIALIZED)
      throw std::runtime_error("MPI: the library gives no MPI_THREAD_SERIALIZED support");
  }
  active_ = true;
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

MpiSession::~MpiSession() {
  if (initializedHere_) MPI_Finalize();
}

int MpiSession::maxOverRanks(int value) const {
  if (!active_) return value;
  int result = value;
  check(MPI_Allreduce(&value, &result, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  return result;
}

void MpiSession::abortAll(int code) const {
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
}

int MpiScheduler::unitFor(int realizations, int ranks) {
  const int perRank = (realizations + 8 * std::max(ranks, 1) - 1) / (8 * std::max(ranks, 1));
  return std::clamp(perRank, 1, 32);
}

MpiScheduler::MpiScheduler(const MpiSession& session, int unit, std::atomic<int>* stop)
    : rank_(session.rank()), size_(session.size()), unit_(unit), stop_(stop) {
  if (!session.active()) throw std::invalid_argument("MpiScheduler: MPI is not active");
  if (unit < 1) throw std::invalid_argument("MpiScheduler: unit must be >= 1");
}

MpiScheduler::~MpiScheduler() = default;

void MpiScheduler::run(int realizations, const SimulateChunk& simulate, const ConsumeChunk& consume,
                       const std::function<void(int)>& remoteDone) {
  // Every rank makes the same calls in the same order, so the count agrees; it runs on across
  // schedulers (a sweep makes one per layout), so no tag is reused by two runs of a process.
  static int runs = 0;
  runs_ = ++runs;
  if (rank_ == 0)
    runOwner(realizations, simulate, consume, remoteDone);
  else
    runWorker(realizations, simulate);
}

void MpiScheduler::runWorker(int realizations, const SimulateChunk& simulate) {
  const int units = (realizations + unit_ - 1) / unit_;
  int sent = 0;  // results sent in this run: rank 0 waits for all of them before it ends the run
  auto reportStop = [&](int signal) { sendTo0(&signal, 1, MPI_INT, runTag(kStop, runs_)); };
  while (true) {
    if (stop_ && stop_->load() != 0) {  // a signal here, between units
      reportStop(stop_->load());
      throw StoppedByRank("stopped by a signal");
    }
    int request = sent, unit = 0;
    MPI_Request reply;
    check(MPI_Irecv(&unit, 1, MPI_INT, 0, runTag(kReply, runs_), MPI_COMM_WORLD, &reply),
          "MPI_Irecv");
    sendTo0(&request, 1, MPI_INT, runTag(kRequest, runs_));
    await(reply, "MPI_Irecv");
    if (unit == kDone) return;
    if (unit <= kAbortBase) {
      const int signal = kAbortBase - unit;
      if (signal == 0) throw std::runtime_error("stopped: another rank failed (rank 0 reports it)");
      raiseStop(stop_, signal);
      throw StoppedByRank("stopped by a signal on another rank");
    }
    if (unit >= units) throw std::logic_error("MpiScheduler: unit out of range");
    std::vector<Realization> chunk;
    try {
      const int first = unit * unit_;
      chunk = simulate(first, std::min(unit_, realizations - first));
    } catch (const std::exception& e) {
      if (const int signal = stop_ ? stop_->load() : 0; signal != 0) {
        reportStop(signal);
      } else {
        const std::string message = "rank " + std::to_string(rank_) + ": " + e.what();
        sendTo0(message.data(), static_cast<int>(message.size()), MPI_CHAR,
                runTag(kFailure, runs_));
      }
      throw;
    }
    const std::vector<double> buffer = pack(unit, chunk);
    sendTo0(buffer.data(), static_cast<int>(buffer.size()), MPI_DOUBLE, runTag(kResult, runs_));
    ++sent;
  }
}

// Rank 0's server thread: answers requests, receives results, and ends when every worker is
// done (told so, stopped or failed). The owner's main thread makes no MPI call meanwhile.
struct MpiScheduler::Coordinator {
  int units = 0, workers = 0, run = 0;
  std::atomic<int>* stop = nullptr;
  std::atomic<int> next{0};
  std::mutex mutex;
  std::condition_variable changed;
  std::map<int, std::vector<Realization>> results;  // by unit, until consumed
  std::vector<int> arrived;                         // remote realizations, for remoteDone
  bool finished = false;
  // Set once: the first stop (a signal > 0) or failure (0) anywhere, and a failure's message.
  std::atomic<int> abortSignal{-1};
  std::string failure;

  void abort(int signal, const std::string& message = {}) {
    int expected = -1;
    if (abortSignal.compare_exchange_strong(expected, signal)) {
      std::lock_guard<std::mutex> lock(mutex);
      failure = message;
    }
    changed.notify_all();
  }

  void serve() {
    // A worker is finished once told so (or stopped, or failed) and, unless the run stops, once
    // every result it sent has arrived: messages of different tags may be taken out of order.
    std::vector<int> claimed(static_cast<std::size_t>(workers) + 1, 0), received(claimed.size(), 0);
    std::vector<bool> told(claimed.size(), false);
    // After a stop, workers get a few seconds to check in: one that left the campaign (stopped
    // before it, or gone) would otherwise be waited for forever.
    std::chrono::steady_clock::time_point stoppedAt{};
    auto running = [&] {
      if (abortSignal.load() >= 0) {
        if (stoppedAt == std::chrono::steady_clock::time_point{})
          stoppedAt = std::chrono::steady_clock::now();
        else if (std::chrono::steady_clock::now() - stoppedAt > std::chrono::seconds(5))
          return false;
      }
      for (std::size_t w = 1; w < told.size(); ++w)
        if (!told[w] || (abortSignal.load() < 0 && received[w] < claimed[w])) return true;
      return false;
    };
    std::vector<double> buffer;
    while (running()) {
      if (stop && stop->load() != 0) abort(stop->load());  // a signal on rank 0
      // This run's messages only (a worker done with it may already ask for the next run).
      int flag = 0;
      MPI_Status status;
      Tag kind = kRequest;
      for (Tag t : {kRequest, kResult, kStop, kFailure}) {
        MPI_Iprobe(MPI_ANY_SOURCE, runTag(t, run), MPI_COMM_WORLD, &flag, &status);
        if (flag) {
          kind = t;
          break;
        }
      }
      if (!flag) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      const int source = status.MPI_SOURCE;
      const int tag = status.MPI_TAG;
      if (kind == kRequest) {
        int sentSoFar = 0;
        MPI_Recv(&sentSoFar, 1, MPI_INT, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        claimed[static_cast<std::size_t>(source)] = sentSoFar;
        int reply = kDone;
        const int signal = abortSignal.load();
        if (signal >= 0) {
          reply = kAbortBase - signal;
        } else {
          const int unit = next++;
          if (unit < units) reply = unit;
        }
        MPI_Send(&reply, 1, MPI_INT, source, runTag(kReply, run), MPI_COMM_WORLD);
        if (reply < 0) told[static_cast<std::size_t>(source)] = true;
      } else if (kind == kResult) {
        int size = 0;
        MPI_Get_count(&status, MPI_DOUBLE, &size);
        buffer.resize(static_cast<std::size_t>(size));
        MPI_Recv(buffer.data(), size, MPI_DOUBLE, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        int unit = 0;
        std::vector<Realization> chunk = unpack(buffer, unit);
        ++received[static_cast<std::size_t>(source)];
        {
          std::lock_guard<std::mutex> lock(mutex);
          arrived.push_back(static_cast<int>(chunk.size()));
          results.emplace(unit, std::move(chunk));
        }
        changed.notify_all();
      } else if (kind == kStop) {
        int signal = 0;
        MPI_Recv(&signal, 1, MPI_INT, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        told[static_cast<std::size_t>(source)] = true;
        raiseStop(stop, signal);  // rank 0 stops as if signalled
        abort(signal);
      } else {  // kFailure
        int size = 0;
        MPI_Get_count(&status, MPI_CHAR, &size);
        std::string message(static_cast<std::size_t>(size), '\0');
        MPI_Recv(message.data(), size, MPI_CHAR, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        told[static_cast<std::size_t>(source)] = true;
        abort(0, message);
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      finished = true;
    }
    changed.notify_all();
  }
};

void MpiScheduler::runOwner(int realizations, const SimulateChunk& simulate,
                            const ConsumeChunk& consume,
                            const std::function<void(int)>& remoteDone) {
  Coordinator c;
  c.units = (realizations + unit_ - 1) / unit_;
  c.workers = size_ - 1;
  c.stop = stop_;
  c.run = runs_;
  int mine = c.next++;  // unit 0 (realization 0) runs here, taken before anyone can ask
  std::thread server([&c] { c.serve(); });
  int consumed = 0;  // units folded in, in order
  // Folds every unit that is next in order and ready; reports remote arrivals.
  auto drain = [&] {
    while (true) {
      std::vector<Realization> chunk;
      std::vector<int> arrived;
      {
        std::lock_guard<std::mutex> lock(c.mutex);
        arrived.swap(c.arrived);
        auto it = c.results.find(consumed);
        if (it != c.results.end()) {
          chunk = std::move(it->second);
          c.results.erase(it);
        }
      }
      if (remoteDone)
        for (int n : arrived) remoteDone(n);
      if (chunk.empty()) return;
      consume(consumed * unit_, chunk);
      ++consumed;
    }
  };
  auto stopped = [&] {
    const int signal = c.abortSignal.load();
    if (signal < 0) return;
    if (signal == 0) {
      std::lock_guard<std::mutex> lock(c.mutex);
      throw std::runtime_error("a rank failed: " + c.failure);
    }
    throw StoppedByRank("stopped by a signal on another rank");
  };
  try {
    while (mine < c.units) {
      stopped();
      const int first = mine * unit_;
      std::vector<Realization> chunk = simulate(first, std::min(unit_, realizations - first));
      {
        std::lock_guard<std::mutex> lock(c.mutex);
        c.results.emplace(mine, std::move(chunk));
      }
      drain();
      mine = c.next++;
    }
    while (consumed < c.units) {
      stopped();
      {
        std::unique_lock<std::mutex> lock(c.mutex);
        c.changed.wait_for(lock, std::chrono::milliseconds(50), [&] {
          return c.results.count(consumed) > 0 || c.abortSignal.load() >= 0 || c.finished;
        });
        if (c.finished && c.results.count(consumed) == 0 && c.abortSignal.load() < 0) {
          lock.unlock();
          drain();
          if (consumed < c.units)
            throw std::logic_error("MpiScheduler: every rank is done but a unit is missing");
          break;
        }
      }
      drain();
    }
  } catch (...) {
    // Tell every worker (their next request gets the stop), wait until all are done.
    c.abort(stop_ && stop_->load() != 0 ? stop_->load() : 0, "rank 0 failed");
    server.join();
    throw;
  }
  server.join();
  // A stop that came after the last unit still reached workers (as their answer): stop here too.
  if (c.abortSignal.load() >= 0) stopped();
}

}  // namespace gpcddp::montecarlo
