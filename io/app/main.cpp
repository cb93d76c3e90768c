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

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include "io/case_file.hpp"
#include "io/checkpoint.hpp"
#include "io/app/convergence.hpp"
#include "io/hdf5.hpp"
#include "io/app/report.hpp"
#include "io/app/runner.hpp"
#include "io/app/sweep.hpp"
#include "io/app/sweep_mpi.hpp"
#include "io/text_file.hpp"

namespace {

int wetbed_main(int argc, char** argv) {
  using namespace wetbed::io;
  CLI::App app{"wetbed: wet cohesive particles in gas-fluidised beds (CFD-DEM)"};
  app.set_version_flag("--version", std::string(WETBED_VERSION));
  app.require_subcommand(1);

  std::string case_path, out_dir;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
  std::string resume_path;
  CLI::App* run = app.add_subcommand("run", "run a case, or continue one from its checkpoint");
  CLI::Option* case_opt = run->add_option("case", case_path, "case file (TOML)");
  run->add_option("--resume", resume_path,
                  "continue the run of a checkpoint (<out>/<case>.checkpoint.h5) where it stopped")
      ->excludes(case_opt);
  run->add_option("--set", overrides, "override a case key, e.g. --set run.duration=0.1")
      ->take_all()->expected(1)->allow_extra_args(false);
  run->add_option("--threads", threads, "worker threads (default: all cores)")
      ->check(CLI::Range(1, 4096));
  run->add_option("--out", out_dir, "output directory (default runs/<case name>)");
  run->add_flag("--quiet", quiet, "no progress line and no summary");

  CLI::App* check = app.add_subcommand("check", "validate a case and print it resolved");
  check->add_option("case", case_path, "case file (TOML)")->required();
  check->add_option("--set", overrides, "override a case key")->take_all()->expected(1);

  std::string sweep_path;
  int jobs = 0;
  CLI::App* sweep = app.add_subcommand("sweep", "run the cases of a sweep file, several at a time");
  sweep->add_option("sweep", sweep_path, "sweep file (TOML, a [sweep] table)")->required();
  sweep->add_option("--jobs", jobs, "runs at a time (default: one per core, at most the runs)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--threads", threads, "threads in all, shared by the runs (default: all cores)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--set", overrides, "override a key of every case")->take_all()->expected(1);
  sweep->add_flag("--quiet", quiet, "no progress line and no summary");
  bool other_builds = false;
  sweep->add_flag("--keep-other-builds", other_builds,
                  "take runs completed by another build of wetbed as done (default: run them again)");

  std::vector<std::string> report_files;
  bool json = false;
  CLI::App* report = app.add_subcommand("report", "the headline figures of runs, side by side");
  report->add_option("runs", report_files, "run files (.h5)")->required();
  report->add_flag("--json", json, "machine-readable output");

  std::vector<std::string> vary;
  CLI::App* conv = app.add_subcommand("convergence", "one case over numerical settings: error against wall time");
  conv->add_option("case", case_path, "case file (TOML)")->required();
  conv->add_option("--vary", vary, "KEY=V1,V2,... (dt, gas.dt, grid=AxBxC,..., or any case key)")->required();
  conv->add_option("--set", overrides, "override a case key in every run")->take_all()->expected(1);
  conv->add_option("--out", out_dir, "output directory (default runs/<case>-convergence)");
  conv->add_option("--threads", threads, "worker threads (default: all cores)")->check(CLI::Range(1, 4096));
  conv->add_flag("--quiet", quiet, "no per-run line");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? exit_ok : exit_bad_input;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("wetbed"));
  spdlog::set_pattern("[wetbed] %^%l%$: %v");

  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (report->parsed()) return run_report(report_files, json);
  if (conv->parsed()) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads > 0 ? threads : hw));
    ConvergenceOptions co{vary, overrides, out_dir, threads, quiet, command_line};
    try {
      return run_convergence(case_path, co);
    } catch (const std::exception& e) {
      fmt::print(stderr, "wetbed convergence: {}\n", e.what());
      return exit_run_failed;
    }
  }
  if (sweep->parsed()) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads > 0 ? threads : hw));
    SweepOptions so{jobs, threads, overrides, quiet, other_builds, command_line};
    try {
      if (launched_by_mpi()) {
#ifdef WETBED_HAVE_MPI
        return run_sweep_mpi(sweep_path, so);
#else
        fmt::print(stderr, "wetbed sweep: started by an MPI launcher, but this wetbed was built without MPI "
                           "(every rank would run the whole sweep); rebuild with OpenMPI installed "
                           "(scripts/deps.sh) or run the sweep without mpirun\n");
        return exit_bad_input;
#endif
      }
      return run_sweep(sweep_path, so);
    } catch (const std::exception& e) {
      fmt::print(stderr, "wetbed sweep: {}\n", e.what());
      return exit_run_failed;
    }
  }

  if (run->parsed() && case_path.empty() && resume_path.empty()) {
    fmt::print(stderr, "wetbed run: give a case file, or --resume CHECKPOINT\n");
    return exit_bad_input;
  }
  std::optional<Checkpoint> checkpoint;
  if (!resume_path.empty()) {
    if (!overrides.empty()) {
      fmt::print(stderr, "wetbed run --resume: --set cannot change a checkpointed case (it continues as it was)\n");
      return exit_bad_input;
    }
    try {
      checkpoint = read_checkpoint(resume_path);
    } catch (const std::exception& e) {
      fmt::print(stderr, "wetbed run --resume: {}\n", e.what());
      return exit_bad_input;
    }
    if (!checkpoint->verified)
      fmt::print(stderr, "wetbed run --resume: note: {} was written before checkpoints carried a digest; "
                         "it is continued unverified\n", resume_path);
    if (out_dir.empty()) out_dir = checkpoint->out_dir;
  }
  ResolvedCase rc;
  try {
    rc = checkpoint ? load_case_text(checkpoint->case_toml, checkpoint->case_source) : load_case(case_path, overrides);
    if (checkpoint) {  // the run continues under its own name and its own resolved text
      rc.name = checkpoint->case_name;
      rc.resolved_toml = checkpoint->case_toml;
    }
  } catch (const CaseError& e) {
    fmt::print(stderr, "wetbed: the case was refused:\n");
    for (const auto& p : e.problems()) fmt::print(stderr, "  {}\n", p);
    return exit_bad_input;
  }
  if (check->parsed()) {
    fmt::print("{}", rc.resolved_toml);
    for (const auto& n : rc.notes) fmt::print(stderr, "note: {}\n", n);
    for (const auto& w : rc.warnings) fmt::print(stderr, "warning: {}\n", w);
    return exit_ok;
  }
  // Let TBB use more threads than cores only when asked to (determinism tests use 8).
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(threads > 0 ? threads : hw));
  RunOptions options{out_dir, threads, quiet, command_line, {}, checkpoint ? &*checkpoint : nullptr, resume_path};
  try {
    return run_case(rc, options);
  } catch (const wetbed::io::h5::Error& e) {
    fmt::print(stderr, "wetbed: output failed: {}\n", e.what());
    return exit_run_failed;
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(stderr, "wetbed: output failed: {}\n", e.what());
    return exit_run_failed;
  } catch (const OutputError& e) {
    fmt::print(stderr, "wetbed: output failed: {}\n", e.what());
    return exit_run_failed;
  }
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
