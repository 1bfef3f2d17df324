// The Identify dock on the connected target (issue 11 section 4), headless, against the real virtual
// target (smc-target over TCP, tests/hardware/link_fixture.h) whose plant the host does not know
// (`--set plant.R_s_Ohm`, `plant.J_kg_m2`): the "Target" source appears with the connection, short dc
// and coast tests run over the link (recorded to a folder the message names, which reads back as a
// folder of recordings), the fit recovers Rs and J, the estimates upload with read-back; Cancel
// mid-test leaves the link ready; a disconnect stops a running identification with its reason and
// takes the source away.
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTest>
#include <cmath>
#include <filesystem>

#include "../hardware/link_fixture.h"
#include "hardware/ident_plan/ident_plan.h"
#include "identify/recorded_run.h"
#include "ui/ident_dock.h"
#include "ui/main_window.h"
#include "ui/param_form.h"
#include "ui/scenario_panel.h"
#include "ui/target_panel.h"

using smc::control::IdentTest;
using smc::hardware::LinkState;
using smc::ui::IdentDock;
using smc::ui::IdentRunner;
using smc::ui::MainWindow;
using smc::ui::TargetPanel;

namespace {

// The target's machine: the paper's Rs +10 %, J x2 (the paper: 0.55 Ohm, 0.06 kg m^2).
constexpr double kRs = 0.605;
constexpr double kJ = 0.12;
// What the fit must reach: ideal sensors and the average inverter on both sides, so only the link's
// float32 telemetry stands between the target's plant and the fit's model.
constexpr double kTolerance = 0.01;

bool connect_panel(TargetPanel* p, quint16 port) {
  auto* e = p->endpointCombo()->lineEdit();
  e->selectAll();
  QTest::keyClick(e, Qt::Key_Backspace);
  QTest::keyClicks(e, QStringLiteral("127.0.0.1:%1").arg(port));
  p->linkTimeoutSpin()->setValue(2000);  // a loaded test machine: this checks the dock, not link timing
  QTest::mouseClick(p->connectButton(), Qt::LeftButton);
  return QTest::qWaitFor([p] { return p->state() == LinkState::ready; }, 30000);
}

void set_field(IdentDock& dock, const char* key, const char* text) {
  auto* f = dock.testForm()->field(key);
  QVERIFY2(f, key);
  f->setText(text);
}

double estimate(const QTableWidget* t, const QString& key) {
  for (int r = 0; r < t->rowCount(); ++r)
    if (t->item(r, 0)->text() == key) return t->item(r, 2)->text().split(' ').front().toDouble();
  return std::nan("");
}

bool target_choice_enabled(IdentDock* dock) {
  auto* combo = dock->findChild<QComboBox*>("identSource");
  auto* m = qobject_cast<QStandardItemModel*>(combo->model());
  return m && m->item(static_cast<int>(IdentDock::SourceKind::target))->isEnabled();
}

QStringList hidden_machine() {
  return {QStringLiteral("--set"), QStringLiteral("plant.R_s_Ohm=%1").arg(kRs), QStringLiteral("--set"),
          QStringLiteral("plant.J_kg_m2=%1").arg(kJ)};
}

}  // namespace

class TestTargetIdent : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }  // recordings: a test location
  void identifies_the_connected_target();
  void cancel_leaves_the_link_ready_and_a_disconnect_stops_it();
};

void TestTargetIdent::identifies_the_connected_target() {
  smc::test::LinkFixture fx(true);
  QCOMPARE(fx.start(QStringList{QStringLiteral("--speed"), QStringLiteral("2"),
                                QStringLiteral("--watchdog-ms"), QStringLiteral("2000")} +
                    hidden_machine()),
           QString());
  MainWindow w(false);
  w.set_quiet(true);
  w.show();
  TargetPanel* p = w.targetPanel();
  auto* dock = w.findChild<IdentDock*>();
  QVERIFY(p && dock);
  QVERIFY(!dock->has_target_source());
  QVERIFY(!target_choice_enabled(dock));

  QVERIFY(connect_panel(p, fx.endpoint().tcp_port));
  QTRY_VERIFY_WITH_TIMEOUT(dock->has_target_source(), 5000);
  QVERIFY(target_choice_enabled(dock));
  dock->set_source(IdentDock::SourceKind::target);
  dock->set_tests({IdentTest::dc, IdentTest::coast});
  set_field(*dock, "dc_step_s", "0.1");
  set_field(*dock, "cd_accel_s", "0.15");
  set_field(*dock, "cd_coast_s", "0.1");
  dock->set_fit_keys({"plant.R_s_Ohm", "plant.J_kg_m2"});
  // What the host believes: the paper's machine, not the target's.
  QVERIFY(std::abs(w.scenarioPanel()->scenario().plant.R_s_Ohm - kRs) > 0.04);

  QVERIFY2(dock->run(), qPrintable(dock->messageLabel()->text()));
  QVERIFY2(dock->messageLabel()->text().contains("recorded to"), qPrintable(dock->messageLabel()->text()));
  // The tests own the link meanwhile: the panel's own run and gains upload wait.
  QVERIFY(p->identifying());
  QVERIFY(!p->startButton()->isEnabled());
  QVERIFY(!p->applyButton()->isEnabled());
  QTRY_VERIFY_WITH_TIMEOUT(!dock->runner().running(), 60000);
  QVERIFY2(dock->runner().result().has_value(), qPrintable(dock->messageLabel()->text()));
  const QString msg = dock->messageLabel()->text();
  QVERIFY2(msg.contains("identified 2 parameters from 2 tests") && msg.contains("recordings are in"),
           qPrintable(msg));
  const double Rs = estimate(dock->estimatesTable(), "plant.R_s_Ohm");
  const double J = estimate(dock->estimatesTable(), "plant.J_kg_m2");
  const auto& plant = dock->runner().result()->plant;
  qInfo("target's Rs %.9g (truth %.9g), J %.9g (truth %.9g); %d iterations, %.2f s of fit", plant.R_s_Ohm,
        kRs, plant.J_kg_m2, kJ, dock->runner().result()->iterations, dock->runner().result()->wall_s);
  QVERIFY2(std::abs(Rs / kRs - 1) < kTolerance, qPrintable(QString::number(Rs, 'g', 8)));
  QVERIFY2(std::abs(J / kJ - 1) < kTolerance, qPrintable(QString::number(J, 'g', 8)));
  // The identification's runs are not hardware runs of the run list; the panel is free again.
  QCOMPARE(p->hardware_run(), -1);
  QTRY_VERIFY_WITH_TIMEOUT(!p->identifying(), 5000);
  QVERIFY(p->startButton()->isEnabled());

  // The folder the message names holds smc-link identify's layout: it re-fits later as a folder.
  const QString dir = msg.section("recordings are in ", 1).section(" (", 0, 0);
  for (const char* test : {"dc", "coast"}) {
    const auto sub = std::filesystem::path(dir.toStdString()) / test;
    QVERIFY2(std::filesystem::exists(sub / "recording.csv") && std::filesystem::exists(sub / "run.json"),
             qPrintable(QString::fromStdString(sub.string())));
    auto loaded = smc::identify::load_recorded_run(sub.string(), nullptr);
    QVERIFY(std::holds_alternative<smc::identify::RecordedRun>(loaded));
  }

  // The identified estimates to the target, read back.
  QTRY_VERIFY_WITH_TIMEOUT(dock->uploadButton()->isEnabled(), 5000);
  QTest::mouseClick(dock->uploadButton(), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(dock->messageLabel()->text().startsWith("estimates uploaded"), 20000);
  QVERIFY2(dock->messageLabel()->text().contains("slip gain"), qPrintable(dock->messageLabel()->text()));
  QVERIFY(p->last_upload().ok);
  // Every drive.est_* (as `smc-link upload-estimates` writes them), with the identified Rs among them.
  const auto upload = smc::hardware::estimate_assignments(*dock->identified());
  QCOMPARE(p->last_upload().written, static_cast<int>(upload.values.size()));
  QVERIFY(std::abs(static_cast<double>(dock->identified()->drive.est_R_s_Ohm) / Rs - 1) < 1e-3);
}

void TestTargetIdent::cancel_leaves_the_link_ready_and_a_disconnect_stops_it() {
  smc::test::LinkFixture fx(true);
  QCOMPARE(fx.start(QStringList{QStringLiteral("--watchdog-ms"), QStringLiteral("2000")} + hidden_machine()),
           QString());
  MainWindow w(false);
  w.set_quiet(true);
  w.show();
  TargetPanel* p = w.targetPanel();
  auto* dock = w.findChild<IdentDock*>();
  QVERIFY(connect_panel(p, fx.endpoint().tcp_port));
  QTRY_VERIFY_WITH_TIMEOUT(dock->has_target_source(), 5000);
  dock->set_source(IdentDock::SourceKind::target);
  dock->set_tests({IdentTest::coast});
  set_field(*dock, "cd_coast_s", "30");  // far longer than the test waits: it is cancelled mid-run

  // Cancel once the test's telemetry reaches the dock live.
  QVERIFY2(dock->run(), qPrintable(dock->messageLabel()->text()));
  QTRY_VERIFY_WITH_TIMEOUT(!dock->runner().traces().empty() && dock->runner().traces()[0].t_s.size() > 100,
                           20000);
  QVERIFY(!dock->runner().traces()[0].complete);
  QVERIFY(dock->runner().status().phase == IdentRunner::Phase::acquiring);
  dock->cancel();
  QTRY_VERIFY_WITH_TIMEOUT(!dock->runner().running(), 10000);
  QVERIFY(dock->runner().cancelled());
  QVERIFY2(dock->messageLabel()->text().startsWith("cancelled (what was recorded is in"),
           qPrintable(dock->messageLabel()->text()));
  QTRY_VERIFY_WITH_TIMEOUT(p->state() == LinkState::ready && !p->identifying(), 10000);
  QVERIFY(p->startButton()->isEnabled());
  QVERIFY(dock->has_target_source());

  // Again, and disconnect mid-test: the identification stops with the reason; no target source.
  QVERIFY2(dock->run(), qPrintable(dock->messageLabel()->text()));
  QTRY_VERIFY_WITH_TIMEOUT(p->state() == LinkState::running, 20000);
  QTest::mouseClick(p->disconnectButton(), Qt::LeftButton);
  QTRY_VERIFY_WITH_TIMEOUT(!dock->runner().running(), 10000);
  const QString msg = dock->messageLabel()->text();
  QVERIFY2(msg.contains("target: test coast ended link lost: disconnected by the user"), qPrintable(msg));
  QVERIFY(!dock->has_target_source());
  QVERIFY(!target_choice_enabled(dock));
  QVERIFY(!dock->run());
  QVERIFY2(dock->messageLabel()->text().contains("connect"), qPrintable(dock->messageLabel()->text()));
}

QTEST_MAIN(TestTargetIdent)
#include "test_target_ident.moc"
