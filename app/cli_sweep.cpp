// `smc-sim sweep`, `smc-sim merge` and `smc-sim robust`: sweeps of closed-loop runs on every core, shards
// and their merge, and the Monte Carlo robustness report (model/sweep.h, model/sweep_report.h).
//
// SIGINT and SIGTERM stop a sweep cleanly: no new point starts, the points under way finish, every
// finished row is kept and sweep.json says "interrupted" (exit code 130); `--resume` completes it. A
// second signal ends the program at once (the handler is reset).
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "app/cli.h"
#include "io/file.h"
#include "model/scenario_io.h"
#include "model/sweep.h"
#include "model/sweep_report.h"

namespace smc::app {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void on_stop_signal(int) {
  g_stop.store(true);
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sa.sa_flags = SA_RESETHAND;  // a second Ctrl-C ends the program
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// A preset name ("fig11-rho") is looked up where the resources are: $SMC_SWEEPS_DIR, the installed
// share/smc-workbench/sweeps next to the executable, then the source tree's resources/sweeps.
std::string find_spec(const std::string& arg) {
  std::error_code ec;
  if (fs::exists(arg, ec) || arg.find('/') != std::string::npos) return arg;
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("SMC_SWEEPS_DIR")) dirs.emplace_back(env);
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path() / ".." / "share" / "smc-workbench" / "sweeps");
#ifdef SMC_SOURCE_SWEEPS_DIR
  dirs.emplace_back(SMC_SOURCE_SWEEPS_DIR);
#endif
  for (const auto& d : dirs)
    for (const auto& name : {arg, arg + ".json"})
      if (fs::is_regular_file(d / name, ec)) return (d / name).lexically_normal().string();
  return arg;
}

bool parse_shard(const std::string& text, std::size_t& index, std::size_t& count) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    index = std::stoull(text.substr(0, slash), &a);
    count = std::stoull(text.substr(slash + 1), &b);
    return a == slash && b == text.size() - slash - 1 && count > 0 && index < count;
  } catch (const std::exception&) {
    return false;
  }
}

// One line of progress: a bar with rate and ETA on a terminal (rewritten in place), else a plain line
// every 5 s.
class Progress {
 public:
  Progress() : tty_(::isatty(STDERR_FILENO) == 1) {}
  void operator()(const model::SweepProgress& p) {
    const double rate = p.elapsed_s > 0 ? static_cast<double>(p.run_now) / p.elapsed_s : 0.0;
    const double eta = rate > 0 ? static_cast<double>(p.total - p.done) / rate : 0.0;
    const double frac = p.total ? static_cast<double>(p.done) / static_cast<double>(p.total) : 1.0;
    if (tty_) {
      char bar[31];
      const int filled = static_cast<int>(frac * 30.0);
      for (int i = 0; i < 30; ++i) bar[i] = i < filled ? '#' : '.';
      bar[30] = '\0';
      std::fprintf(stderr, "\r[%s] %zu/%zu %3.0f%%  %.0f runs/s  ETA %.0f s   ", bar, p.done, p.total,
                   100.0 * frac, rate, eta);
      if (p.done == p.total) std::fputc('\n', stderr);
      std::fflush(stderr);
      open_ = p.done != p.total;
    } else if (p.elapsed_s - last_s_ >= 5.0) {
      last_s_ = p.elapsed_s;
      std::fprintf(stderr, "sweep: %zu of %zu points (%.0f %%), %.0f runs/s, ETA %.0f s\n", p.done, p.total,
                   100.0 * frac, rate, eta);
    }
  }
  void end_line() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
  }

 private:
  bool tty_;
  bool open_ = false;
  double last_s_ = 0.0;
};

struct SweepArgs {
  std::string spec;
  std::string out_dir;
  unsigned jobs = 0;
  std::string shard = "0/1";
  bool resume = false;
  long long point = -1;
  bool quiet = false;
};

std::optional<model::SweepSpec> load_spec(const std::string& arg) {
  auto spec = model::load_sweep_spec_file(find_spec(arg));
  if (auto* e = std::get_if<std::string>(&spec)) {
    std::cerr << "error: " << *e << "\n";
    return std::nullopt;
  }
  return std::get<model::SweepSpec>(std::move(spec));
}

// --point K: the point alone, its row (with the header) and its reproducing command.
int run_one_point(const model::SweepSpec& spec, const SweepArgs& a) {
  const auto k = static_cast<std::size_t>(a.point);
  if (k >= spec.point_count()) {
    std::cerr << "error: --point " << a.point << " is not a point of this sweep (0 to "
              << spec.point_count() - 1 << ")\n";
    return 2;
  }
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  const auto base = fs::path(a.out_dir) / "base.json";
  if (auto e = io::write_file_atomic(base, model::scenario_to_json(spec.base)); !e.empty()) {
    std::cerr << "error: " << e << "\n";
    return 1;
  }
  const auto p = model::sweep_point(spec, k);
  const auto r = model::run_point(spec, k);
  std::fputs(model::sweep_csv_header(spec).c_str(), stdout);
  std::fputs(model::sweep_csv_row(spec, p, r).c_str(), stdout);
  std::printf("# %s\n", model::point_command(spec, p, base.string(),
                                             (fs::path(a.out_dir) / ("point-" + std::to_string(k))).string())
                            .c_str());
  return 0;
}

// Runs the sweep; returns the exit code (0, or 1 / 2 / 130).
int sweep_into(const model::SweepSpec& spec, const SweepArgs& a) {
  model::SweepOptions o;
  if (!parse_shard(a.shard, o.shard_index, o.shard_count)) {
    std::cerr << "error: --shard must be I/N with 0 <= I < N (got '" << a.shard << "')\n";
    return 2;
  }
  o.out_dir = a.out_dir;
  o.jobs = a.jobs;
  o.resume = a.resume;
  o.stop = &g_stop;
  o.project_version = kProjectVersion;
  auto progress = std::make_shared<Progress>();
  if (!a.quiet) o.progress = [progress](const model::SweepProgress& p) { (*progress)(p); };
  install_stop_handlers();
  const auto s = model::run_sweep(spec, o);
  progress->end_line();
  if (!s.error.empty() && s.done == s.resumed) {
    std::cerr << "error: " << s.error << "\n";
    return s.error.rfind("cannot", 0) == 0 ? 1 : 2;
  }
  const double rate = s.wall_s > 0 ? static_cast<double>(s.done - s.resumed) / s.wall_s : 0.0;
  std::printf(
      "sweep %s: %zu of %zu points%s (%zu tracked, %zu untracked, %zu diverged, %zu tripped, %zu invalid), "
      "%.3g s, %.0f runs/s on %u jobs -> %s/results.csv\n",
      spec.name.c_str(), s.done, s.total, o.shard_count > 1 ? (" of shard " + a.shard).c_str() : "",
      s.counts[0], s.counts[1], s.counts[2], s.counts[3], s.counts[4], s.wall_s, rate,
      a.jobs ? a.jobs : std::max(1u, std::thread::hardware_concurrency()), a.out_dir.c_str());
  if (!s.error.empty()) {
    std::cerr << "error: " << s.error << "\n";
    return 1;
  }
  if (s.interrupted) {
    std::cerr << "interrupted: " << s.done << " of " << s.total
              << " points kept; finish with the same command and --resume\n";
    return 130;
  }
  return 0;
}

int run_sweep_command(const SweepArgs& a) {
  const auto spec = load_spec(a.spec);
  if (!spec) return 2;
  if (a.point >= 0) return run_one_point(*spec, a);
  return sweep_into(*spec, a);
}

int write_report(const model::SweepSpec& spec, const std::string& dir, const std::string& out) {
  auto r = model::robust_report(spec, dir);
  if (auto* e = std::get_if<std::string>(&r)) {
    std::cerr << "error: " << *e << "\n";
    return 2;
  }
  const auto& report = std::get<model::RobustReport>(r);
  std::error_code ec;
  fs::create_directories(out, ec);
  const std::string md = model::robust_markdown(spec, report, dir);
  for (const auto& [name, text] :
       {std::pair{"robust.md", md}, std::pair{"robust.csv", model::robust_csv(report)}})
    if (auto e = io::write_file_atomic(fs::path(out) / name, text); !e.empty()) {
      std::cerr << "error: " << e << "\n";
      return 1;
    }
  std::fputs(md.c_str(), stdout);
  return 0;
}

struct RobustArgs {
  std::string input;
  std::string out_dir;
  unsigned jobs = 0;
};

int run_robust(const RobustArgs& a) {
  std::error_code ec;
  if (fs::is_directory(a.input, ec)) {  // a finished sweep's folder
    auto spec = model::sweep_spec_of_dir(a.input);
    if (auto* e = std::get_if<std::string>(&spec)) {
      std::cerr << "error: " << *e << "\n";
      return 2;
    }
    return write_report(std::get<model::SweepSpec>(spec), a.input, a.out_dir.empty() ? a.input : a.out_dir);
  }
  if (a.out_dir.empty()) {
    std::cerr << "error: robust SPEC.json needs --out DIR (the sweep's folder)\n";
    return 2;
  }
  const auto spec = load_spec(a.input);
  if (!spec) return 2;
  SweepArgs s;
  s.out_dir = a.out_dir;
  s.jobs = a.jobs;
  if (const int code = sweep_into(*spec, s); code != 0) return code;
  return write_report(*spec, a.out_dir, a.out_dir);
}

}  // namespace

void add_sweep_commands(CLI::App& app, Runner& runner) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep",
                                 "Run a sweep spec (axes over scenario parameters) on every core; writes "
                                 "DIR/results.csv, DIR/sweep.json and DIR/base.json");
  cmd->add_option("spec", a->spec, "Sweep spec JSON file, or a preset name (e.g. fig11-rho)")->required();
  cmd->add_option("--out", a->out_dir, "Output directory")->required();
  cmd->add_option("--jobs", a->jobs, "Worker threads (default: every core)")->check(CLI::Range(1u, 1024u));
  cmd->add_option("--shard", a->shard,
                  "Run shard I of N: the points k with k mod N = I (merge with smc-sim merge)")
      ->capture_default_str();
  cmd->add_flag("--resume", a->resume,
                "Finish an interrupted sweep in DIR: keep its complete rows, run the rest");
  cmd->add_option("--point", a->point,
                  "Run point K alone; print its row and its reproducing smc-sim run command")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &runner] { runner = [a] { return run_sweep_command(*a); }; });

  auto dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>();
  auto* merge = app.add_subcommand("merge",
                                   "Join the shards of one sweep (--shard I/N runs) into the results.csv a "
                                   "single run writes");
  merge->add_option("dirs", *dirs, "The shards' output folders")->required();
  merge->add_option("--out", *merge_out, "Output directory")->required();
  merge->callback([dirs, merge_out, &runner] {
    runner = [dirs, merge_out] {
      if (auto e = model::merge_sweeps(*dirs, *merge_out, kProjectVersion); !e.empty()) {
        std::cerr << "error: " << e << "\n";
        return e.rfind("cannot", 0) == 0 ? 1 : 2;
      }
      std::printf("merged %zu shards -> %s/results.csv\n", dirs->size(), merge_out->c_str());
      return 0;
    };
  });

  auto r = std::make_shared<RobustArgs>();
  auto* robust = app.add_subcommand("robust",
                                    "Monte Carlo robustness report of a sweep: per controller the metrics' "
                                    "median, p95 and worst, the fraction tracked and the worst point "
                                    "(robust.md, robust.csv)");
  robust->add_option("input", r->input, "A sweep spec (run first, into --out) or a finished sweep's folder")
      ->required();
  robust->add_option("--out", r->out_dir,
                     "Folder of the sweep (with a spec) and of the report (default: the input folder)");
  robust->add_option("--jobs", r->jobs, "Worker threads for the sweep (default: every core)")
      ->check(CLI::Range(1u, 1024u));
  robust->callback([r, &runner] { runner = [r] { return run_robust(*r); }; });
}

}  // namespace smc::app
