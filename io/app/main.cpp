// wetbed: the command line.
//   wetbed run CASE.toml [--set key=value ...] [--threads N] [--out DIR] [--quiet]
//   wetbed run --resume RUN.checkpoint.h5 [--threads N] [--quiet]
//   wetbed check CASE.toml [--set key=value ...]      validate and print the resolved case
//   wetbed sweep SWEEP.toml [--jobs J] [--threads N] [--set key=value ...] [--quiet]
//                [--keep-other-builds]
//   mpirun -np P wetbed sweep SWEEP.toml [--threads N]   runs spread over MPI ranks
//   wetbed report RUN.h5 [RUN.h5 ...] [--json]
//   wetbed convergence CASE.toml --vary KEY=V1,V2,... [--set ...] [--out DIR] [--threads N]
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include "io/app/convergence.hpp"
#include "io/app/report.hpp"
#include "io/app/runner.hpp"
#include "io/app/sweep.hpp"
#include "io/app/sweep_mpi.hpp"
#include "io/case_file.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5.hpp"
#include "io/text_file.hpp"

namespace {

using namespace wetbed::io;

// What the command line asked for.
struct Command {
  std::string case_path, out_dir, resume_path, sweep_path;
  std::vector<std::string> overrides, report_files, vary;
  int threads = 0, jobs = 0;
  bool quiet = false, other_builds = false, json = false;
  std::string command_line;
  CLI::App *run = nullptr, *check = nullptr, *sweep = nullptr, *report = nullptr, *convergence = nullptr;
};

void define_run(CLI::App& app, Command& c) {
  c.run = app.add_subcommand("run", "run a case, or continue one from its checkpoint");
  CLI::Option* case_opt = c.run->add_option("case", c.case_path, "case file (TOML)");
  c.run
      ->add_option("--resume", c.resume_path,
                   "continue the run of a checkpoint (<out>/<case>.checkpoint.h5) where it stopped")
      ->excludes(case_opt);
  c.run->add_option("--set", c.overrides, "override a case key, e.g. --set run.duration=0.1")
      ->take_all()
      ->expected(1)
      ->allow_extra_args(false);
  c.run->add_option("--threads", c.threads, "worker threads (default: all cores)")
      ->check(CLI::Range(1, 4096));
  c.run->add_option("--out", c.out_dir, "output directory (default runs/<case name>)");
  c.run->add_flag("--quiet", c.quiet, "no progress line and no summary");

  c.check = app.add_subcommand("check", "validate a case and print it resolved");
  c.check->add_option("case", c.case_path, "case file (TOML)")->required();
  c.check->add_option("--set", c.overrides, "override a case key")->take_all()->expected(1);
}

void define_studies(CLI::App& app, Command& c) {
  c.sweep = app.add_subcommand("sweep", "run the cases of a sweep file, several at a time");
  c.sweep->add_option("sweep", c.sweep_path, "sweep file (TOML, a [sweep] table)")->required();
  c.sweep->add_option("--jobs", c.jobs, "runs at a time (default: one per core, at most the runs)")
      ->check(CLI::Range(1, 4096));
  c.sweep->add_option("--threads", c.threads, "threads in all, shared by the runs (default: all cores)")
      ->check(CLI::Range(1, 4096));
  c.sweep->add_option("--set", c.overrides, "override a key of every case")->take_all()->expected(1);
  c.sweep->add_flag("--quiet", c.quiet, "no progress line and no summary");
  c.sweep->add_flag("--keep-other-builds", c.other_builds,
                    "take runs completed by another build of wetbed as done (default: run them again)");

  c.report = app.add_subcommand("report", "the headline figures of runs, side by side");
  c.report->add_option("runs", c.report_files, "run files (.h5)")->required();
  c.report->add_flag("--json", c.json, "machine-readable output");

  c.convergence =
      app.add_subcommand("convergence", "one case over numerical settings: error against wall time");
  c.convergence->add_option("case", c.case_path, "case file (TOML)")->required();
  c.convergence->add_option("--vary", c.vary, "KEY=V1,V2,... (dt, gas.dt, grid=AxBxC,..., or any case key)")
      ->required();
  c.convergence->add_option("--set", c.overrides, "override a case key in every run")
      ->take_all()
      ->expected(1);
  c.convergence->add_option("--out", c.out_dir, "output directory (default runs/<case>-convergence)");
  c.convergence->add_option("--threads", c.threads, "worker threads (default: all cores)")
      ->check(CLI::Range(1, 4096));
  c.convergence->add_flag("--quiet", c.quiet, "no per-run line");
}

// TBB's threads for this process: --threads, or one per core. More threads than cores only
// when asked for (the determinism tests use 8).
std::size_t thread_limit(const Command& c) {
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return static_cast<std::size_t>(c.threads > 0 ? c.threads : hw);
}

int sweep_command(const Command& c) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, thread_limit(c));
  SweepOptions so{c.jobs, c.threads, c.overrides, c.quiet, c.other_builds, c.command_line};
  try {
    if (launched_by_mpi()) {
#ifdef WETBED_HAVE_MPI
      return run_sweep_mpi(c.sweep_path, so);
#else
      fmt::print(stderr,
                 "wetbed sweep: started by an MPI launcher, but this wetbed was built without MPI "
                 "(every rank would run the whole sweep); rebuild with OpenMPI installed "
                 "(scripts/deps.sh) or run the sweep without mpirun\n");
      return exit_bad_input;
#endif
    }
    return run_sweep(c.sweep_path, so);
  } catch (const std::exception& e) {
    fmt::print(stderr, "wetbed sweep: {}\n", e.what());
    return exit_run_failed;
  }
}

int convergence_command(const Command& c) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, thread_limit(c));
  ConvergenceOptions co{c.vary, c.overrides, c.out_dir, c.threads, c.quiet, c.command_line};
  try {
    return run_convergence(c.case_path, co);
  } catch (const std::exception& e) {
    fmt::print(stderr, "wetbed convergence: {}\n", e.what());
    return exit_run_failed;
  }
}

// The checkpoint of `wetbed run --resume`, read and verified; exit_bad_input in `rc` when
// it cannot be continued (said on stderr).
std::optional<Checkpoint> resume_checkpoint(Command& c, int& rc) {
  if (!c.overrides.empty()) {
    fmt::print(stderr,
               "wetbed run --resume: --set cannot change a checkpointed case (it continues as it was)\n");
    rc = exit_bad_input;
    return std::nullopt;
  }
  std::optional<Checkpoint> checkpoint;
  try {
    checkpoint = read_checkpoint(c.resume_path);
  } catch (const std::exception& e) {
    fmt::print(stderr, "wetbed run --resume: {}\n", e.what());
    rc = exit_bad_input;
    return std::nullopt;
  }
  if (!checkpoint->verified)
    fmt::print(stderr,
               "wetbed run --resume: note: {} was written before checkpoints carried a digest; "
               "it is continued unverified\n",
               c.resume_path);
  if (c.out_dir.empty()) c.out_dir = checkpoint->out_dir;
  return checkpoint;
}

// `wetbed run` and `wetbed check`.
int run_command(Command& c) {
  if (c.run->parsed() && c.case_path.empty() && c.resume_path.empty()) {
    fmt::print(stderr, "wetbed run: give a case file, or --resume CHECKPOINT\n");
    return exit_bad_input;
  }
  std::optional<Checkpoint> checkpoint;
  if (!c.resume_path.empty()) {
    int refused = exit_ok;
    checkpoint = resume_checkpoint(c, refused);
    if (!checkpoint) return refused;
  }
  ResolvedCase rc;
  try {
    rc = checkpoint ? load_case_text(checkpoint->case_toml, checkpoint->case_source)
                    : load_case(c.case_path, c.overrides);
    if (checkpoint) {  // the run continues under its own name and its own resolved text
      rc.name = checkpoint->case_name;
      rc.resolved_toml = checkpoint->case_toml;
    }
  } catch (const CaseError& e) {
    fmt::print(stderr, "wetbed: the case was refused:\n");
    for (const auto& p : e.problems()) fmt::print(stderr, "  {}\n", p);
    return exit_bad_input;
  }
  if (c.check->parsed()) {
    fmt::print("{}", rc.resolved_toml);
    for (const auto& n : rc.notes) fmt::print(stderr, "note: {}\n", n);
    for (const auto& w : rc.warnings) fmt::print(stderr, "warning: {}\n", w);
    return exit_ok;
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, thread_limit(c));
  RunOptions options{
      c.out_dir, c.threads, c.quiet, c.command_line, {}, checkpoint ? &*checkpoint : nullptr, c.resume_path};
  try {
    return run_case(rc, options);
  } catch (const wetbed::io::h5::Error& e) {
    fmt::print(stderr, "wetbed: output failed: {}\n", e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(stderr, "wetbed: output failed: {}\n", e.what());
  } catch (const OutputError& e) {
    fmt::print(stderr, "wetbed: output failed: {}\n", e.what());
  }
  return exit_run_failed;
}

int wetbed_main(int argc, char** argv) {
  CLI::App app{"wetbed: wet cohesive particles in gas-fluidised beds (CFD-DEM)"};
  app.set_version_flag("--version", std::string(WETBED_VERSION));
  app.require_subcommand(1);
  Command c;
  define_run(app, c);
  define_studies(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? exit_ok : exit_bad_input;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("wetbed"));
  spdlog::set_pattern("[wetbed] %^%l%$: %v");
  for (int i = 0; i < argc; ++i) c.command_line += (i ? " " : "") + std::string(argv[i]);
  if (c.report->parsed()) return run_report(c.report_files, c.json);
  if (c.convergence->parsed()) return convergence_command(c);
  if (c.sweep->parsed()) return sweep_command(c);
  return run_command(c);
}

}  // namespace

// Every failure ends in our message and exit 1 (2 for refused input, from wetbed_main):
// no exception escapes, std::bad_alloc included, and HDF5 prints no error stack of its
// own (h5::Error says what failed in our words). A file-size limit (RLIMIT_FSIZE) makes
// writes fail with EFBIG, as a full disk does, instead of killing the process.
int main(int argc, char** argv) {
  // After a failed write (a full disk) HDF5 cannot close the file, and its own exit
  // handler would crash on it: our handles close every file that can be closed.
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return wetbed_main(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fputs("wetbed: out of memory: the run needs more memory than the machine could give\n", stderr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wetbed: failed: %s\n", e.what());
  } catch (...) {
    std::fputs("wetbed: failed with an unknown error\n", stderr);
  }
  return wetbed::io::exit_run_failed;
}
