// Session files and hardware runs: a hardware run cannot be re-simulated, so its data is saved even in
// a "recipe" session (without data), its flag and end reason survive, and a hardware entry without
// data is never turned into a simulation on load.
#include <QTest>

#include "ui/session_io.h"

using namespace smc;
using namespace smc::ui;

namespace {

SessionRun run_of(bool hardware, int n) {
  SessionRun r;
  r.name = hardware ? QStringLiteral("HW hosm") : QStringLiteral("#1 hosm");
  r.colour = QColor(Qt::red);
  r.scenario = model::paper_scenario();
  r.has_data = true;
  r.hardware = hardware;
  if (hardware) r.end_reason = QStringLiteral("link lost: no data from the target for 61 ms");
  for (int i = 0; i < n; ++i) {
    model::Sample s{};
    s.t_s = 2e-4 * i;
    s.theta_err_rad = 1e-3 * i;
    r.samples.push_back(s);
  }
  return r;
}

}  // namespace

class TestSessionHardware : public QObject {
  Q_OBJECT
 private slots:
  void recipe_session_keeps_hardware_data() {
    Session s;
    s.scenario = model::paper_scenario();
    s.runs = {run_of(false, 5), run_of(true, 7)};
    const QByteArray recipe = session_to_bytes(s, false);
    auto loaded = session_from_bytes(recipe);
    QVERIFY2(std::holds_alternative<Session>(loaded), qPrintable(std::get<QString>(loaded)));
    const Session& l = std::get<Session>(loaded);
    QCOMPARE(l.runs.size(), std::size_t{2});
    QVERIFY(!l.runs[0].has_data);  // simulated: re-simulated from its scenario on load
    QVERIFY(!l.runs[0].hardware);
    QVERIFY(l.runs[1].hardware);
    QVERIFY(l.runs[1].has_data);
    QCOMPARE(l.runs[1].samples.size(), std::size_t{7});
    QCOMPARE(l.runs[1].samples[6].theta_err_rad, 6e-3);
    QCOMPARE(l.runs[1].end_reason, QStringLiteral("link lost: no data from the target for 61 ms"));
  }

  void full_session_round_trips_the_flag() {
    Session s;
    s.scenario = model::paper_scenario();
    s.runs = {run_of(true, 3)};
    auto loaded = session_from_bytes(session_to_bytes(s, true));
    QVERIFY(std::holds_alternative<Session>(loaded));
    QVERIFY(std::get<Session>(loaded).runs[0].hardware);
    QCOMPARE(std::get<Session>(loaded).runs[0].samples.size(), std::size_t{3});
  }
};

QTEST_GUILESS_MAIN(TestSessionHardware)
#include "test_session_hardware.moc"
