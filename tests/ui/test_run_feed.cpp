// The one sample path (issue 14): every source - a fake one, the simulation, a recording file -
// reaches the run list, the plots and the metrics through the window's RunFeed; a recording written
// by the recorder opens as a run with exactly the samples and metrics the live path computes.
#include <QAction>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMenuBar>
#include <QMimeData>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QUrl>
#include <cmath>

#include "hardware/telemetry_recorder.h"
#include "ui/main_window.h"
#include "ui/plot_panels.h"
#include "ui/recording_source.h"
#include "ui/run_feed.h"
#include "ui/run_list_model.h"
#include "ui/scenario_panel.h"
#include "ui/telemetry_samples.h"

using smc::model::Sample;
using smc::ui::MainWindow;
using smc::ui::RunEnd;
using smc::ui::RunStart;
using smc::ui::SampleSource;

namespace {

class FakeSource : public SampleSource {
 public:
  bool running() const override { return running_; }
  void stop() override { ++stops; }
  void begin(const RunStart& s) {
    running_ = true;
    emit runBegun(s);
  }
  void feed(const std::vector<Sample>& b) { emit samplesArrived(b); }
  void end(const RunEnd& e) {
    running_ = false;
    emit runEnded(e);
  }
  int stops = 0;

 private:
  bool running_ = false;
};

std::vector<Sample> ramp(int n, double t0_s) {
  std::vector<Sample> v(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    Sample& s = v[static_cast<std::size_t>(k)];
    s = {};
    s.t_s = t0_s + k * 2e-4;
    s.theta_err_rad = 0.01 * std::sin(k * 0.01);
    s.omega_err_rad_per_s = 0.1 * std::cos(k * 0.02);
    s.i_qse_ref_A = 2.0 + std::sin(k * 0.05);
    s.s_rad_per_s = 0.5 * std::sin(k * 0.03);
  }
  return v;
}

bool same_double(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

QString first_difference(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  if (a.size() != b.size()) return QStringLiteral("sizes %1 vs %2").arg(a.size()).arg(b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (const auto& c : smc::model::kSampleColumns)
      if (!same_double(a[k].*c.field, b[k].*c.field))
        return QStringLiteral("sample %1 %2: %3 vs %4")
            .arg(k)
            .arg(c.name)
            .arg(a[k].*c.field, 0, 'g', 17)
            .arg(b[k].*c.field, 0, 'g', 17);
    if (a[k].flags != b[k].flags) return QStringLiteral("sample %1 flags").arg(k);
  }
  return {};
}

QString metrics_difference(const smc::model::Metrics& a, const smc::model::Metrics& b) {
  for (const auto& f : smc::model::kMetricFields)
    if (!same_double(a.*f.field, b.*f.field))
      return QStringLiteral("%1: %2 vs %3")
          .arg(f.key)
          .arg(a.*f.field, 0, 'g', 17)
          .arg(b.*f.field, 0, 'g', 17);
  if (a.samples != b.samples) return QStringLiteral("samples %1 vs %2").arg(a.samples).arg(b.samples);
  return {};
}

// A recording as the link writes it (hardware/target_link_runs.cpp): the recorder given the wire's
// floats and scales, block by block; `live` gets what the live path computes from the same blocks
// (TargetLink's value * scale, then ui::append_samples).
struct Written {
  std::vector<Sample> live;
};

Written write_recording(const QString& path, double t0_s, const char* end) {
  using smc::hardware::ChannelInfo;
  const QVector<ChannelInfo> channels = {{"theta_ref", "rad", 1.0f},   {"theta", "rad", 1.0f},
                                         {"omega_ref", "rad/s", 1.0f}, {"omega", "rad/s", 1.0f},
                                         {"i_qse_ref", "A", 1.0f},     {"i_qse", "A", 0.01f},
                                         {"s", "rad/s", 1.0f},         {"wobble", "V", 1.0f}};
  std::vector<smc::hardware::RecordedChannel> rec_channels;
  std::vector<float> scales;
  for (const auto& c : channels) {
    rec_channels.push_back({c.name, c.unit});
    scales.push_back(c.scale);
  }
  const std::uint32_t tick_Hz = 5000, decimation = 2;
  const std::uint64_t first_tick = 12345;
  smc::hardware::TelemetryRecorder rec;
  Written w;
  if (!rec.open(path, rec_channels, tick_Hz, "fake \"fw\"", first_tick)) return w;
  const auto mapping = smc::ui::map_channels(channels);
  const int per_block = 25, n_ch = static_cast<int>(channels.size());
  for (int b = 0; b < 40; ++b) {
    if (b == 7) continue;  // a lost frame: the ticks jump
    const std::uint64_t tick = first_tick + static_cast<std::uint64_t>(b * per_block) * decimation;
    std::vector<float> values(static_cast<std::size_t>(per_block * n_ch));
    for (int i = 0; i < per_block; ++i) {
      const double x = (b * per_block + i) * 1e-2;
      const float row[] = {static_cast<float>(0.1 * x),
                           static_cast<float>(0.1 * x + 1e-3 * std::sin(x)),
                           0.1f,
                           static_cast<float>(0.1 + 0.01 * std::cos(x)),
                           static_cast<float>(3 * std::sin(x)),
                           static_cast<float>(std::round(300 * std::sin(x))),
                           static_cast<float>(0.3 * std::cos(x)),
                           1.0f};
      std::copy(std::begin(row), std::end(row), values.begin() + i * n_ch);
    }
    rec.append(tick, decimation, channels.size(), per_block, values.data(), scales.data());
    smc::hardware::TelemetryBlock block;
    block.first_tick = tick;
    block.decimation = decimation;
    block.channel_count = n_ch;
    block.sample_count = per_block;
    for (std::size_t k = 0; k < values.size(); ++k)
      block.values.push_back(static_cast<double>(values[k]) *
                             static_cast<double>(scales[k % channels.size()]));
    smc::ui::append_samples(mapping, block, first_tick, tick_Hz, t0_s, w.live);
  }
  if (end) {
    smc::hardware::RecordingEnd e;
    e.end = QString::fromLatin1(end);
    rec.write_end(e);
  }
  rec.close();
  return w;
}

}  // namespace

class TestRunFeed : public QObject {
  Q_OBJECT
 private slots:
  void a_fake_source_reaches_the_run_list_plots_and_metrics() {
    MainWindow w(false);
    w.set_quiet(true);
    FakeSource src;
    w.runFeed()->add_source(&src);
    QSignalSpy begun(w.runFeed(), &smc::ui::RunFeed::runBegun);
    RunStart st;
    st.run.scenario = w.scenarioPanel()->scenario();
    st.run.name = "fake";
    src.begin(st);
    QCOMPARE(begun.size(), 1);
    const int id = w.runFeed()->run_of(&src);
    QVERIFY(id > 0);
    const smc::ui::Run* r = w.runs()->find(id);
    QVERIFY(r && !r->complete && r->name == "fake");
    const auto a = ramp(300, 0.0), b = ramp(200, 300 * 2e-4);
    src.feed(a);
    src.feed(b);
    QCOMPARE(r->samples.size(), std::size_t{500});
    QCOMPARE(w.plots()->main_figure()->graphs(id, 0).front()->dataCount(), 500);
    RunEnd e;
    e.end = smc::model::RunOutcome::End::stopped;
    e.reason = "fault: fake";
    src.end(e);
    QVERIFY(r->complete);
    QCOMPARE(r->end_reason, QStringLiteral("fault: fake"));
    std::vector<Sample> all = a;
    all.insert(all.end(), b.begin(), b.end());
    QCOMPARE(metrics_difference(r->metrics, smc::ui::metrics_of(r->scenario, all)), QString());
    QCOMPARE(w.runFeed()->run_of(&src), -1);
  }

  void deleting_a_run_in_progress_stops_its_source() {
    MainWindow w(false);
    w.set_quiet(true);
    FakeSource src;
    w.runFeed()->add_source(&src);
    RunStart st;
    st.run.scenario = w.scenarioPanel()->scenario();
    src.begin(st);
    const int id = w.runFeed()->run_of(&src);
    src.feed(ramp(10, 0.0));
    w.runs()->remove(id);
    QCOMPARE(src.stops, 1);
    QCOMPARE(w.runFeed()->run_of(&src), -1);
    src.feed(ramp(10, 0.0));  // late samples and end of a deleted run: ignored
    src.end({});
    QVERIFY(w.runs()->runs().empty());
  }

  void the_simulation_goes_through_the_same_feed() {
    MainWindow w(false);
    w.set_quiet(true);
    auto s = w.scenarioPanel()->scenario();
    s.sim.duration_s = 0.2;
    w.scenarioPanel()->setScenario(s);
    QSignalSpy begun(w.runFeed(), &smc::ui::RunFeed::runBegun);
    QSignalSpy added(w.runFeed(), &smc::ui::RunFeed::samplesAdded);
    QSignalSpy ended(w.runFeed(), &smc::ui::RunFeed::runEnded);
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.start_run());
    QTRY_VERIFY_WITH_TIMEOUT(!done.isEmpty(), 60000);
    QCOMPARE(begun.size(), 1);
    QCOMPARE(begun.at(0).at(0).value<SampleSource*>(), static_cast<SampleSource*>(w.simulation()));
    const int id = done.at(0).at(0).toInt();
    QCOMPARE(begun.at(0).at(1).toInt(), id);
    QVERIFY(!added.isEmpty());
    QCOMPARE(ended.size(), 1);
    QCOMPARE(ended.at(0).at(1).toInt(), id);
    const smc::ui::Run* r = w.runs()->find(id);
    QVERIFY(r && r->complete && !r->hardware);
    // The simulation's own metrics (computed on its thread) are those of its samples.
    QCOMPARE(metrics_difference(r->metrics, smc::ui::metrics_of(r->scenario, r->samples)), QString());
  }

  void a_recording_opens_as_the_live_run_it_recorded() {
    QTemporaryDir dir;
    MainWindow w(false);
    w.set_quiet(true);
    auto s = w.scenarioPanel()->scenario();
    const QString path = dir.filePath("run-1.csv");
    const Written written = write_recording(path, smc::model::start_time_s(s), "completed");
    QCOMPARE(written.live.size(), std::size_t{39 * 25});
    QSignalSpy begun(w.runFeed(), &smc::ui::RunFeed::runBegun);
    QCOMPARE(w.open_recording(path), QString());
    QCOMPARE(begun.size(), 1);
    const int id = begun.at(0).at(1).toInt();
    const smc::ui::Run* r = w.runs()->find(id);
    QVERIFY(r && r->complete && r->hardware);
    QCOMPARE(r->name, QStringLiteral("REC run-1"));
    QVERIFY2(r->end_reason.isEmpty(), qPrintable(r->end_reason));
    QCOMPARE(first_difference(r->samples, written.live), QString());
    QCOMPARE(metrics_difference(r->metrics, smc::ui::metrics_of(s, written.live)), QString());
    QCOMPARE(w.plots()->main_figure()->graphs(id, 0).front()->dataCount(),
             static_cast<int>(written.live.size()));

    // A run that ended early keeps its reason; a file cut short says so.
    const QString lost = dir.filePath("lost.csv"), cut = dir.filePath("cut.csv");
    write_recording(lost, smc::model::start_time_s(s), "link lost: no byte for 2000 ms");
    write_recording(cut, smc::model::start_time_s(s), nullptr);
    QCOMPARE(w.open_recording(lost), QString());
    QCOMPARE(w.runs()->runs().back()->end_reason, QStringLiteral("link lost: no byte for 2000 ms"));
    QCOMPARE(w.open_recording(cut), QString());
    QVERIFY2(w.runs()->runs().back()->end_reason.startsWith("cut short"),
             qPrintable(w.runs()->runs().back()->end_reason));
  }

  void a_format_1_recording_still_opens() {
    QTemporaryDir dir;
    MainWindow w(false);
    w.set_quiet(true);
    const QString path = dir.filePath("old.csv");
    {
      QFile f(path);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(
          "# smc-workbench hardware recording, firmware \"smc-target 0.2.0\", tick_Hz 5000\n"
          "tick,t [s],theta_ref [rad],theta [rad],i_qse_ref [A]\n"
          "7,0.0000000,0.5,0.25,-1.25\n9,0.0004000,0.25,0.5,nan\n");
    }
    QCOMPARE(w.open_recording(path), QString());
    const smc::ui::Run& r = *w.runs()->runs().back();
    QCOMPARE(r.samples.size(), std::size_t{2});
    const double t0 = smc::model::start_time_s(w.scenarioPanel()->scenario());
    QCOMPARE(r.samples[0].t_s, t0);  // format 1: t = 0 at the first row
    QCOMPARE(r.samples[1].t_s, t0 + 2.0 / 5000.0);
    QCOMPARE(r.samples[0].theta_err_rad, -0.25);  // derived: measured - reference
    QVERIFY(std::isnan(r.samples[1].i_qse_ref_A));
    QVERIFY(std::isnan(r.samples[0].omega_rad_per_s));  // not recorded: not measured
    QVERIFY2(r.end_reason.startsWith("end not recorded"), qPrintable(r.end_reason));  // format 1: no end line
  }

  void a_bad_recording_is_refused_by_name() {
    QTemporaryDir dir;
    MainWindow w(false);
    w.set_quiet(true);
    const QString path = dir.filePath("bad.csv");
    {
      QFile f(path);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("tick,t [s],foo [V]\n1,0,2\n");
    }
    const QString e = w.open_recording(path);
    QVERIFY2(e.contains("bad.csv"), qPrintable(e));
    QVERIFY(w.runs()->runs().empty());
    QVERIFY(!w.open_recording(dir.filePath("missing.csv")).isEmpty());
  }

  void file_menu_and_drop_open_a_recording() {
    QTemporaryDir dir;
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    bool found = false;
    for (QAction* a : w.menuBar()->actions())
      if (a->menu())
        for (QAction* b : a->menu()->actions()) found |= b->text() == QStringLiteral("Open recording...");
    QVERIFY(found);
    const QString path = dir.filePath("dropped.csv");
    write_recording(path, smc::model::start_time_s(w.scenarioPanel()->scenario()), "completed");
    QMimeData mime;
    mime.setUrls({QUrl::fromLocalFile(path)});
    QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(QPointF(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &drop);
    QCOMPARE(w.runs()->runs().size(), std::size_t{1});
    QCOMPARE(w.runs()->runs().back()->name, QStringLiteral("REC dropped"));
    QMimeData other;
    other.setUrls({QUrl::fromLocalFile(dir.filePath("scenario.json"))});
    QDragEnterEvent enter2(QPoint(10, 10), Qt::CopyAction, &other, Qt::LeftButton, Qt::NoModifier);
    enter2.ignore();
    QApplication::sendEvent(&w, &enter2);
    QVERIFY(!enter2.isAccepted());
  }
};

QTEST_MAIN(TestRunFeed)
#include "test_run_feed.moc"
