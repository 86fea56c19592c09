// The MPI executor of hdi sweep run: dynamic hand-out by rank 0 (run times differ tenfold across a sweep, so a
// fixed split would leave ranks idle), every wait a poll with a sleep (OpenMPI's blocking calls spin and would take
// a core from the runs).
#include "sweep_mpi.hpp"

#include <fmt/core.h>
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "hdi/core/error.hpp"
#include "hdi/core/interrupt.hpp"

namespace hdi::app {
using simulation::SweepPlan;
using simulation::SweepRow;

namespace {
constexpr int kTagAsk = 1, kTagRun = 2, kTagDone = 3;
// Outcome of a rank's previous run, sent with its next request: counted by rank 0.
constexpr int kNone = 0, kRan = 1, kRanFailed = 2, kSkipped = 3, kBusy = 4;

void wait(MPI_Request& r) {
  for (int done = 0;;) {
    MPI_Test(&r, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

int outcome(const std::optional<SweepRow>& row, bool ran, bool busy) {
  if (busy) return kBusy;
  if (!row) return kNone;
  return ran ? (row->ok ? kRan : kRanFailed) : kSkipped;
}

void say(int rank, const std::optional<SweepRow>& row, bool ran, std::size_t runs) {
  if (!row || !ran) return;
  fmt::print(stderr, "hdi: rank {}: run {} of {} done: {} ({:.2f} s)\n", rank, row->run, runs, row->message,
             row->wall_seconds);
}
}  // namespace

int run_sweep_mpi(const SweepPlan& plan, const simulation::SweepRunOptions& options, bool collect,
                  bool with_wall_time) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // only the main thread calls MPI
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::vector<int> mine;
  for (const auto& r : plan.runs)
    if ((r.index - 1) % options.tasks == options.task) mine.push_back(r.index);
  const std::size_t runs = plan.runs.size();
  int status = 0;
  try {
    if (rank == 0) {
      std::mutex m;
      std::size_t next = 0;
      int counts[5] = {0, 0, 0, 0, 0};
      auto take = [&]() -> int {
        std::lock_guard<std::mutex> g(m);
        return next < mine.size() ? mine[next++] : -1;
      };
      // rank 0's own worker, in a thread (it calls no MPI)
      std::exception_ptr error;
      std::atomic<bool> local_done{false};
      std::thread local([&]() {
        try {
          for (int i; (i = take()) > 0;) {
            bool busy = false;
            auto [row, ran] = simulation::run_sweep_run(plan, options.out, i, &busy);
            say(0, row, ran, runs);
            std::lock_guard<std::mutex> g(m);
            ++counts[outcome(row, ran, busy)];
          }
        } catch (...) {
          error = std::current_exception();
        }
        local_done = true;
      });
      int active = size - 1;
      while (active > 0) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, kTagAsk, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
          if (local_done && error) break;  // rank 0's runs failed to start: stop handing out
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
          continue;
        }
        int previous = 0;
        MPI_Recv(&previous, 1, MPI_INT, st.MPI_SOURCE, kTagAsk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        {
          std::lock_guard<std::mutex> g(m);
          ++counts[previous];
        }
        int index = error ? -1 : take();
        MPI_Request r;
        MPI_Isend(&index, 1, MPI_INT, st.MPI_SOURCE, kTagRun, MPI_COMM_WORLD, &r);
        wait(r);
        if (index < 0) --active;
      }
      local.join();
      if (error) std::rethrow_exception(error);
      fmt::print("sweep {} on {} MPI rank(s): ran {} run(s) ({} failed), {} finished before, {} left to another "
                 "executor\n",
                 plan.path, size, counts[kRan] + counts[kRanFailed], counts[kRanFailed], counts[kSkipped],
                 counts[kBusy]);
      if (collect) {
        const auto table = simulation::collect_sweep(plan, options.out);
        for (const auto& w : table.warnings) fmt::print(stderr, "hdi: warning: {}\n", w);
        for (const auto& f : simulation::write_sweep_table(table, options.out, with_wall_time))
          fmt::print("wrote {}\n", f);
        int failed = 0;
        for (const auto& r : table.rows) failed += r.ok ? 0 : 1;
        status = table.missing > 0 ? 6 : failed > 0 ? 4 : 0;
      } else {
        status = counts[kRanFailed] > 0 ? 4 : 0;
      }
      // release the other ranks (they wait for this, polling, instead of spinning in MPI_Finalize meanwhile)
      std::vector<MPI_Request> rs(static_cast<std::size_t>(size));
      for (int k = 1; k < size; ++k) MPI_Isend(&status, 1, MPI_INT, k, kTagDone, MPI_COMM_WORLD, &rs[static_cast<std::size_t>(k)]);
      for (int k = 1; k < size; ++k) wait(rs[static_cast<std::size_t>(k)]);
    } else {
      int previous = kNone;
      for (;;) {
        MPI_Request r;
        MPI_Isend(&previous, 1, MPI_INT, 0, kTagAsk, MPI_COMM_WORLD, &r);
        wait(r);
        int index = -1;
        MPI_Irecv(&index, 1, MPI_INT, 0, kTagRun, MPI_COMM_WORLD, &r);
        wait(r);
        if (index < 0) break;
        bool busy = false;
        auto [row, ran] = simulation::run_sweep_run(plan, options.out, index, &busy);
        say(rank, row, ran, runs);
        previous = outcome(row, ran, busy);
      }
      MPI_Request r;
      MPI_Irecv(&status, 1, MPI_INT, 0, kTagDone, MPI_COMM_WORLD, &r);
      wait(r);
    }
  } catch (const core::Interrupted& e) {
    // a signal (mpirun forwards SIGINT / SIGTERM): the finished runs are published, the rest is redone next time
    fmt::print(stderr, "hdi: rank {}: {}; the finished runs are kept, run the sweep again to finish it\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, e.exit_status());
  } catch (const std::exception& e) {
    fmt::print(stderr, "hdi: rank {}: error: {}\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return status;
}

}  // namespace hdi::app
