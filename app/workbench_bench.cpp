// smc-workbench-bench: figures for the workbench GUI (issue 4, "Performance"). Not a pass/fail
// test: it drives the real main window headless (QT_QPA_PLATFORM=offscreen works) and prints
//   (a) live tuning: a gain typed into the editor (auto re-run on) -> the finished live paper run
//       replotted in the main figure (QCustomPlot::afterReplot), median / min / max of N trials
//   (b) frames per second of the main figure (4 panels) with 8 paper runs overlaid: N forced
//       replots (rpImmediateRefresh)
//   (c) responsiveness while a paper run streams at real-time pacing: a second thread posts an
//       event to the UI thread every 10 ms; latency = handled - posted (median, p95, max)
//   (d) memory: bytes per stored sample (the Run's samples + every plot's data containers) and the
//       process RSS (VmRSS) empty and with 8 paper runs loaded
//   smc-workbench-bench [--trials N] [--frames N]
#include <QAction>
#include <QApplication>
#include <QCommandLineParser>
#include <QEventLoop>
#include <QFile>
#include <QLineEdit>
#include <QTimer>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>

#include "ui/main_window.h"
#include "ui/plot_panels.h"
#include "ui/run_feed.h"
#include "ui/scenario_panel.h"

using smc::ui::MainWindow;
using Clock = std::chrono::steady_clock;

namespace {

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct Stats {
  double median = 0, p95 = 0, min = 0, max = 0, mean = 0;
  std::size_t n = 0;
};

Stats stats_of(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.p95 = v[std::min(n - 1, static_cast<std::size_t>(0.95 * static_cast<double>(n)))];
  s.min = v.front();
  s.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(n);
  return s;
}

long rss_kib() {
  QFile f("/proc/self/status");
  if (!f.open(QIODevice::ReadOnly)) return -1;
  for (const QByteArray& line : f.readAll().split('\n'))
    if (line.startsWith("VmRSS:")) return line.mid(6).trimmed().split(' ').front().toLong();
  return -1;
}

// Runs the event loop until `done` is set (by a slot) or the timeout passes; false on timeout.
bool spin_until(const std::function<bool()>& done, int timeout_ms) {
  const auto until = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!done()) {
    if (Clock::now() > until) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    if (!done()) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

void settle(MainWindow& w) {
  spin_until([&] { return !w.running(); }, 60000);
  for (int k = 0; k < 20; ++k) QCoreApplication::processEvents();
}

bool load_paper_runs(MainWindow& w, int n) {
  w.set_pacing(smc::ui::Pacing::as_fast_as_possible);
  bool idle = false;
  auto c = QObject::connect(&w, &MainWindow::idle, [&] { idle = true; });
  for (int k = 0; k < n; k += 4) {
    idle = false;
    if (!w.run_all_controllers()) return false;
    if (!spin_until([&] { return idle; }, 120000)) return false;
  }
  QObject::disconnect(c);
  settle(w);
  return true;
}

struct LiveTuning {
  Stats total, to_start, run, to_replot, drawing, all_replots, replots, full;
  int timeouts = 0;
};

// One trial: type a new hosm_W into the editor; time to the main figure's afterReplot following
// the live run's runFinished.
LiveTuning live_tuning(MainWindow& w, int trials) {
  LiveTuning out;
  QLineEdit* field = w.findChild<QLineEdit*>("hosm_W");
  auto* fig = w.plots()->main_figure();
  w.set_pacing(smc::ui::Pacing::as_fast_as_possible);
  w.autoRerunAction()->setChecked(true);
  std::vector<double> total, to_start, run, to_replot, drawing, all, replots, full;
  for (int i = 0; i < trials + 1; ++i) {  // trial 0 warms up
    settle(w);
    const double W = 8.0 + 0.125 * (i % 16 + 1);
    Clock::time_point t0, t_start{}, t_fin{}, t_draw{}, t_plot{}, t_all{};
    bool finished = false, drawing_started = false, plotted = false, all_done = false;
    int frames = 0;  // main-figure replots from the edit to the last queued one
    const int full0 = fig->full_replots();
    int full_n = 0;
    auto c1 = QObject::connect(&w, &MainWindow::runStarted, [&](int) { t_start = Clock::now(); });
    // The run's end in the feed (samples, metrics, tables done); its last replot follows at once.
    auto c2 = QObject::connect(w.runFeed(), &smc::ui::RunFeed::runEnded, [&](smc::ui::SampleSource*, int id) {
      const auto* r = w.runs()->find(id);
      if (r && r->live && r->complete && r->scenario.gains.hosm_W == W) {
        t_fin = Clock::now();
        finished = true;
      }
    });
    auto c4 = QObject::connect(fig, &QCustomPlot::beforeReplot, [&] {
      if (!finished || drawing_started) return;
      t_draw = Clock::now();
      drawing_started = true;
    });
    auto c3 = QObject::connect(fig, &QCustomPlot::afterReplot, [&] {
      if (!all_done) ++frames;
      if (!finished || plotted) return;
      t_plot = Clock::now();
      plotted = true;
      // Queued after every replot already queued (other tabs): when it runs, all are done.
      QTimer::singleShot(0, fig, [&] {
        full_n = fig->full_replots() - full0;
        t_all = Clock::now();
        all_done = true;
      });
    });
    t0 = Clock::now();
    field->setText(QString::number(W));  // as typed: textChanged -> the editor's edited()
    emit field->editingFinished();       // then Return: committed() -> the live re-run
    const bool ok = spin_until([&] { return all_done; }, 10000);
    QObject::disconnect(c1);
    QObject::disconnect(c2);
    QObject::disconnect(c3);
    QObject::disconnect(c4);
    if (!ok) {
      ++out.timeouts;
      continue;
    }
    if (i == 0) continue;
    total.push_back(ms_between(t0, t_plot));
    to_start.push_back(ms_between(t0, t_start));
    run.push_back(ms_between(t_start, t_fin));
    to_replot.push_back(ms_between(t_fin, t_plot));
    drawing.push_back(ms_between(t_draw, t_plot));
    all.push_back(ms_between(t0, t_all));
    replots.push_back(frames);
    full.push_back(full_n);
  }
  w.autoRerunAction()->setChecked(false);
  settle(w);
  out.total = stats_of(total);
  out.to_start = stats_of(to_start);
  out.run = stats_of(run);
  out.to_replot = stats_of(to_replot);
  out.drawing = stats_of(drawing);
  out.all_replots = stats_of(all);
  out.replots = stats_of(replots);
  out.full = stats_of(full);
  return out;
}

struct Fps {
  Stats frame_ms;
  double fps = 0;
  double draw_ms = 0;  ///< QCustomPlot::replotTime(): drawing into the buffers, without the blit
  int width = 0, height = 0, graphs = 0;
};

Fps frames(MainWindow& w, int n) {
  Fps out;
  w.plots()->setCurrentIndex(0);
  auto* fig = w.plots()->main_figure();
  settle(w);
  for (int k = 0; k < 5; ++k) fig->replot(QCustomPlot::rpImmediateRefresh);
  std::vector<double> dt;
  std::vector<double> draw;
  const auto t_begin = Clock::now();
  for (int k = 0; k < n; ++k) {
    const auto t = Clock::now();
    fig->replot(QCustomPlot::rpImmediateRefresh);
    dt.push_back(ms_between(t, Clock::now()));
    draw.push_back(fig->replotTime(false));
  }
  const double total_ms = ms_between(t_begin, Clock::now());
  out.frame_ms = stats_of(dt);
  out.fps = 1000.0 * n / total_ms;
  out.draw_ms = stats_of(draw).median;
  out.width = fig->width();
  out.height = fig->height();
  out.graphs = fig->graphCount();
  return out;
}

struct Responsive {
  Stats latency;
  Stats timer_interval;  ///< a 10 ms QTimer on the UI thread: intervals between its ticks
  double live_fps = 0;   ///< main-figure replots per wall second while streaming
  double wall_s = 0;
};

Responsive responsiveness(MainWindow& w) {
  Responsive out;
  settle(w);
  w.set_pacing(smc::ui::Pacing::real_time);
  std::vector<double> latency, intervals;
  int replots = 0;
  QObject receiver;
  auto c = QObject::connect(w.plots()->main_figure(), &QCustomPlot::afterReplot, [&] { ++replots; });
  QTimer tick;
  tick.setTimerType(Qt::PreciseTimer);
  tick.setInterval(10);
  Clock::time_point last{};
  QObject::connect(&tick, &QTimer::timeout, [&] {
    const auto now = Clock::now();
    if (last != Clock::time_point{}) intervals.push_back(ms_between(last, now));
    last = now;
  });
  std::atomic<bool> stop{false};
  bool idle = false;
  auto ci = QObject::connect(&w, &MainWindow::idle, [&] { idle = true; });
  const auto t0 = Clock::now();
  w.start_run();
  tick.start();
  std::thread poster([&] {
    auto next = Clock::now();
    while (!stop.load()) {
      next += std::chrono::milliseconds(10);
      std::this_thread::sleep_until(next);
      const auto posted = Clock::now();
      QMetaObject::invokeMethod(
          &receiver, [&latency, posted] { latency.push_back(ms_between(posted, Clock::now())); },
          Qt::QueuedConnection);
    }
  });
  spin_until([&] { return idle; }, 60000);
  out.wall_s = ms_between(t0, Clock::now()) / 1000.0;
  stop.store(true);
  poster.join();
  tick.stop();
  for (int k = 0; k < 10; ++k) QCoreApplication::processEvents();
  QObject::disconnect(c);
  QObject::disconnect(ci);
  w.set_pacing(smc::ui::Pacing::as_fast_as_possible);
  out.latency = stats_of(latency);
  out.timer_interval = stats_of(intervals);
  out.live_fps = replots / out.wall_s;
  return out;
}

struct Memory {
  std::size_t sample_bytes = 0;  ///< sizeof(model::Sample), in Run::samples
  int graphs = 0;                ///< QCPGraph per run over every time figure
  int curves = 0;                ///< QCPCurve per run (phase portrait)
  std::size_t per_sample = 0;    ///< stored bytes per sample of one run
  long samples_per_run = 0;
};

Memory memory_layout(MainWindow& w) {
  Memory m;
  m.sample_bytes = sizeof(smc::model::Sample);
  const auto& runs = w.runs()->runs();
  if (runs.empty()) return m;
  const int id = runs.front()->id;
  m.samples_per_run = static_cast<long>(runs.front()->samples.size());
  for (auto* f : w.plots()->time_figures())
    for (int k = 0; k < f->panel_count(); ++k) m.graphs += static_cast<int>(f->graphs(id, k).size());
  m.curves = w.plots()->phase_points(id) > 0 ? 1 : 0;
  m.per_sample = m.sample_bytes + static_cast<std::size_t>(m.graphs) * sizeof(QCPGraphData) +
                 static_cast<std::size_t>(m.curves) * sizeof(QCPCurveData);
  return m;
}

void print_stats(const char* what, const Stats& s, const char* target = "") {
  std::printf("  %-44s median %8.2f  p95 %8.2f  min %8.2f  max %8.2f  (n=%zu) %s\n", what, s.median, s.p95,
              s.min, s.max, s.n, target);
}

void print_live(const char* title, const LiveTuning& l) {
  std::printf("(a) live tuning [ms], %s:\n", title);
  print_stats("edit -> main figure replotted", l.total,
              l.total.median <= 50 ? "target <= 50: met" : "target <= 50: MISSED");
  print_stats("  edit -> run started (debounce)", l.to_start);
  print_stats("  run started -> finished (sim + drain)", l.run);
  print_stats("  finished -> replotted", l.to_replot);
  print_stats("    of which the replot itself", l.drawing);
  print_stats("edit -> every queued replot done", l.all_replots);
  print_stats("main-figure replots per edit [count]", l.replots);
  print_stats("  of which full (every graph) [count]", l.full);
  if (l.timeouts) std::printf("  %d trial(s) timed out\n", l.timeouts);
}

void print_resp(const char* title, const Responsive& r) {
  std::printf("(c) responsiveness while a paper run streams at real-time pacing, %s (%.2f s wall):\n", title,
              r.wall_s);
  print_stats("posted event latency [ms]", r.latency,
              r.latency.max <= 50 ? "target <= 50: met" : "target <= 50: MISSED");
  print_stats("10 ms UI timer interval [ms]", r.timer_interval);
  std::printf("  main figure replots while streaming: %.1f per second\n", r.live_fps);
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName("smc-workbench-bench");
  QCommandLineParser cli;
  cli.setApplicationDescription(
      "Benchmark of the SMC Workbench GUI (prints figures; headless with QT_QPA_PLATFORM=offscreen)");
  cli.addHelpOption();
  const QCommandLineOption trials_opt("trials", "Trials of the live-tuning measurement (default 21).", "N",
                                      "21");
  const QCommandLineOption frames_opt("frames", "Forced replots for the frame rate (default 100).", "N",
                                      "100");
  cli.addOptions({trials_opt, frames_opt});
  cli.process(app);
  const int trials = std::max(1, cli.value(trials_opt).toInt());
  const int nframes = std::max(1, cli.value(frames_opt).toInt());

  MainWindow w(false);
  w.set_quiet(true);
  w.resize(1400, 900);
  w.show();
  settle(w);
  std::printf("smc-workbench-bench: platform %s, window %dx%d, Qt %s, QCustomPlot %s, %u hardware threads\n",
              qPrintable(QGuiApplication::platformName()), w.width(), w.height(), qVersion(),
              QCUSTOMPLOT_VERSION_STR, std::thread::hardware_concurrency());

  const long rss_empty = rss_kib();
  if (!load_paper_runs(w, 8)) {
    std::fprintf(stderr, "smc-workbench-bench: the paper runs did not finish\n");
    return 1;
  }
  const long rss_8 = rss_kib();
  const Memory mem = memory_layout(w);
  const Fps fps = frames(w, nframes);
  const Responsive resp8 = responsiveness(w);
  const LiveTuning live8 = live_tuning(w, trials);
  w.clear_runs();
  settle(w);
  const LiveTuning live0 = live_tuning(w, trials);
  w.clear_runs();
  const Responsive resp0 = responsiveness(w);

  std::printf("\n");
  print_live("no other run shown", live0);
  print_live("8 paper runs overlaid", live8);
  std::printf("(b) main figure, 4 panels x 8 paper runs (%d graphs, %dx%d px), %d forced replots:\n",
              fps.graphs, fps.width, fps.height, nframes);
  print_stats("frame (rpImmediateRefresh) [ms]", fps.frame_ms);
  std::printf("  %.1f frames per second (%s); QCustomPlot draw time %.2f ms/frame\n", fps.fps,
              fps.fps >= 30 ? "target >= 30: met" : "target >= 30: MISSED", fps.draw_ms);
  print_resp("8 paper runs overlaid", resp8);
  print_resp("no other run shown", resp0);
  std::printf("(d) memory:\n");
  std::printf("  sizeof(model::Sample) %zu B; per run %d QCPGraph x %zu B + %d QCPCurve x %zu B\n",
              mem.sample_bytes, mem.graphs, sizeof(QCPGraphData), mem.curves, sizeof(QCPCurveData));
  std::printf("  => %zu B per stored sample; a paper run (%ld samples) %.2f MB, 8 runs %.1f MB\n",
              mem.per_sample, mem.samples_per_run,
              static_cast<double>(mem.per_sample) * static_cast<double>(mem.samples_per_run) / 1e6,
              8.0 * static_cast<double>(mem.per_sample) * static_cast<double>(mem.samples_per_run) / 1e6);
  std::printf("  VmRSS empty %.1f MB, with 8 paper runs %.1f MB (+%.1f MB)\n",
              static_cast<double>(rss_empty) / 1024.0, static_cast<double>(rss_8) / 1024.0,
              static_cast<double>(rss_8 - rss_empty) / 1024.0);

  std::printf("\n| measure | figure | target |\n|---|---|---|\n");
  std::printf("| live tuning, edit -> replotted (median, no other run) | %.1f ms | <= 50 ms |\n",
              live0.total.median);
  std::printf("| live tuning, edit -> replotted (median, 8 runs shown) | %.1f ms | <= 50 ms |\n",
              live8.total.median);
  std::printf("| frame rate, 4 panels x 8 runs | %.1f fps (%.2f ms/frame median) | >= 30 fps |\n", fps.fps,
              fps.frame_ms.median);
  std::printf("| input latency while streaming (median / max, 8 runs shown) | %.2f / %.2f ms | <= 50 ms |\n",
              resp8.latency.median, resp8.latency.max);
  std::printf("| input latency while streaming (median / max, alone) | %.2f / %.2f ms | <= 50 ms |\n",
              resp0.latency.median, resp0.latency.max);
  std::printf("| bytes per stored sample | %zu B | - |\n", mem.per_sample);
  std::printf("| RSS empty / 8 paper runs | %.1f / %.1f MB | - |\n", static_cast<double>(rss_empty) / 1024.0,
              static_cast<double>(rss_8) / 1024.0);
  return 0;
}
