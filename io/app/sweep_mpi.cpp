// `mpirun -np P wetbed sweep SWEEP.toml`: the runs of a sweep spread over MPI
// ranks. Every rank reads and checks the sweep (the same plan, from the same files); rank 0
// hands out runs one at a time, first come first served, and runs cases itself on a worker
// thread meanwhile (only its main thread calls MPI: MPI_THREAD_FUNNELED). A rank that
// finishes a run reports it and takes the next. Each run uses its rank's own TBB threads
// (--threads, or the node's cores shared by the ranks on the node). Results land in the
// sweep's output folder as with the plain sweep; rank 0 writes sweep.json and the table.
// A signal stops every rank's running case within about a second with a checkpoint
// (mpirun and srun forward SIGTERM to every rank, then kill after a grace period: the
// periodic checkpoints cover a case that cannot write its checkpoint in time); running the sweep
// again resumes them. A signal to rank 0 alone only stops the handing out of runs.
#include "io/app/sweep_mpi.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "io/app/interrupt.hpp"
#include "io/app/runner.hpp"
#include "io/app/sweep_plan.hpp"

namespace wetbed::io {

namespace {

constexpr int tag_result = 1;  // worker -> 0: [entry, code, wall, rate, resumed_from, more]
constexpr int tag_assign = 2;  // 0 -> worker: the entry to run, or -1: no more

struct Result {
  std::array<double, 6> v{-1, 0, 0, 0, -1, 1};
};

void apply(Entry& e, const Result& r, int rank) {
  const int code = static_cast<int>(r.v[1]);
  e.status = code == exit_ok ? "completed" : code >= 128 ? "interrupted" : "failed";
  e.wall = r.v[2];
  e.rate = r.v[3];
  e.resumed_from = r.v[4];
  e.rank = rank;
}

// MPI_Finalize on every way out, exceptions included.
struct MpiSession {
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    if (provided < MPI_THREAD_FUNNELED) {
      fmt::print(stderr,
                 "wetbed sweep: this MPI does not allow threads next to MPI calls "
                 "(MPI_THREAD_FUNNELED); rank 0 runs no cases of its own\n");
      funneled = false;
    }
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool funneled = true;
};

// The threads of each rank's runs: --threads, or the node's cores shared by its ranks.
int threads_per_rank(const SweepOptions& options, int rank) {
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node);
  int node_ranks = 1;
  MPI_Comm_size(node, &node_ranks);
  MPI_Comm_free(&node);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return options.threads > 0 ? options.threads : std::max(1, cores / node_ranks);
}

// A rank other than 0: asks for a run, runs it, reports it with the next request.
int work_for_rank_0(SweepPlan& plan, int threads, const SweepOptions& quiet) {
  Result r;  // the first message only asks for work
  for (;;) {
    MPI_Send(r.v.data(), 6, MPI_DOUBLE, 0, tag_result, MPI_COMM_WORLD);
    long long next = -1;
    MPI_Recv(&next, 1, MPI_LONG_LONG, 0, tag_assign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (next < 0) break;
    Entry& e = plan.entries[static_cast<std::size_t>(next)];
    const int code = run_entry(e, threads, quiet, {});
    r.v = {static_cast<double>(next),          static_cast<double>(code), e.wall, e.rate, e.resumed_from,
           interrupt_signal() == 0 ? 1.0 : 0.0};
  }
  return interrupt_signal() ? 128 + interrupt_signal() : exit_ok;
}

// Rank 0: the queue, a local worker, and the messages of the others.
class Coordinator {
 public:
  Coordinator(SweepPlan& plan, const SweepOptions& options) : plan_(plan), options_(options) {}

  void run(bool funneled, int threads, const SweepOptions& quiet, int ranks) {
    std::thread local([&] {
      for (long long k = funneled ? take() : -1; k >= 0; k = take()) {
        Entry& e = plan_.entries[static_cast<std::size_t>(k)];
        run_entry(e, threads, quiet, {});
        e.rank = 0;
        report(e, 0);
      }
    });
    serve(ranks - 1);
    local.join();
  }

 private:
  long long take() {
    std::lock_guard lock(queue_);
    if (interrupt_signal() != 0 || next_ >= plan_.todo.size()) return -1;
    return static_cast<long long>(plan_.todo[next_++]);
  }

  void report(const Entry& e, int by) {
    if (options_.quiet) return;
    std::lock_guard lock(queue_);
    fmt::print("[sweep] {} {} on rank {} ({:.1f} s wall){}\n", e.name, e.status, by, e.wall,
               e.resumed_from >= 0 ? fmt::format(", resumed at {:.4g} s", e.resumed_from) : std::string());
    std::fflush(stdout);
  }

  // Answers the other ranks until each has been told there is no more.
  void serve(int remote) {
    while (remote > 0) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, tag_result, MPI_COMM_WORLD, &flag, &st);
      if (!flag) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      Result r;
      MPI_Recv(r.v.data(), 6, MPI_DOUBLE, st.MPI_SOURCE, tag_result, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (r.v[0] >= 0) {
        Entry& e = plan_.entries[static_cast<std::size_t>(r.v[0])];
        {
          std::lock_guard lock(queue_);
          apply(e, r, st.MPI_SOURCE);
        }
        report(e, st.MPI_SOURCE);
      }
      const long long assign = r.v[5] > 0 ? take() : -1;
      MPI_Send(&assign, 1, MPI_LONG_LONG, st.MPI_SOURCE, tag_assign, MPI_COMM_WORLD);
      if (assign < 0) --remote;
    }
  }

  SweepPlan& plan_;
  const SweepOptions& options_;
  std::mutex queue_;
  std::size_t next_ = 0;
};

}  // namespace

int run_sweep_mpi(const std::string& path, const SweepOptions& options) {
  MpiSession mpi;
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int threads = threads_per_rank(options, rank);
  SweepOptions quiet = options;
  quiet.quiet = true;

  SweepPlan plan;
  // Every rank must agree, or rank 0 would wait for ranks that left.
  int ok = plan_sweep(path, options, plan, rank == 0) ? 1 : 0, all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (!all_ok) {
    if (ok && rank == 0)
      fmt::print(stderr,
                 "wetbed sweep: another rank could not read the sweep (are the files on a file "
                 "system every node sees?)\n");
    return exit_bad_input;
  }
  install_interrupt_handlers();
  if (rank == 0 && !options.quiet) {
    fmt::print(
        "wetbed sweep {} on {} MPI ranks: {} runs ({} done earlier), one at a time per rank on {} "
        "thread{} each; output in {}\n",
        path, size, plan.entries.size(), plan.entries.size() - plan.todo.size(), threads,
        threads > 1 ? "s" : "", plan.out_dir);
    std::fflush(stdout);
  }
  if (rank != 0) return work_for_rank_0(plan, threads, quiet);
  Coordinator(plan, options).run(mpi.funneled, threads, quiet, size);
  return finish_sweep(plan, options);
}

}  // namespace wetbed::io
