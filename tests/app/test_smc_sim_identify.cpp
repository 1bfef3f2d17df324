// smc-sim identify as a user runs it: a run of a machine that differs from the paper's (Rr +30 %,
// Lm -15 %, J x2) is fitted from the paper scenario; identified.json, scenario.json and the residuals
// are written and say what they should; bad requests and data exit 2 with a sentence naming why.
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

#include "model/scenario_io.h"
#include "run_smc_sim.h"

namespace {

QJsonObject read_json(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(f.readAll()).object();
}

}  // namespace

class TestSmcSimIdentify : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    // The drive keeps the paper's estimates (est_R_r_Ohm = 0.75 + 0.91^2 * 1 Ohm); the machine differs.
    const SimResult r = run_smc_sim({"run", "paper", "--set", "plant.R_r_Ohm=0.975", "--set",
                                     "plant.L_m_H=0.05355", "--set", "plant.J_kg_m2=0.12", "--set",
                                     "sim.estimates_follow_plant=0", "--set", "drive.est_R_r_Ohm=1.5781",
                                     "--set", "sim.duration_s=1.3", "--out", dir_.filePath("rec")});
    QVERIFY2(r.code == 0, qPrintable(r.err));
  }

  void fitWritesEstimatesAndScenario() {
    const SimResult r =
        run_smc_sim({"identify", dir_.filePath("rec"), "--scenario", "paper", "--out", dir_.filePath("fit")});
    QVERIFY2(r.code == 0, qPrintable(r.err + r.out));
    QVERIFY2(r.out.contains("plant.R_r_Ohm"), qPrintable(r.out));
    const QJsonObject id = read_json(dir_.filePath("fit/identified.json"));
    QCOMPARE(id["format"].toString(), QStringLiteral("smc-workbench-identification"));
    const QJsonObject params = id["parameters"].toObject();
    QCOMPARE(params.size(), 5);  // the default set
    const auto value = [&](const char* key) { return params[key].toObject()["value"].toDouble(); };
    QVERIFY(std::abs(value("plant.R_r_Ohm") / 0.975 - 1) < 0.03);
    QVERIFY(std::abs(value("plant.L_m_H") / 0.05355 - 1) < 0.05);
    QVERIFY(std::abs(value("plant.J_kg_m2") / 0.12 - 1) < 0.03);
    QVERIFY(params["plant.R_r_Ohm"].toObject()["standard_error"].toDouble() > 0);
    QCOMPARE(id["correlation"].toObject()["matrix"].toArray().size(), qsizetype{5});
    // scenario.json: the paper scenario with the identified plant and the drive's estimates from it.
    auto loaded = smc::model::load_scenario_file(dir_.filePath("fit/scenario.json").toStdString());
    QVERIFY(std::holds_alternative<smc::model::Scenario>(loaded));
    const auto& s = std::get<smc::model::Scenario>(loaded);
    QCOMPARE(s.plant.R_r_Ohm, value("plant.R_r_Ohm"));
    QVERIFY(std::abs(static_cast<double>(s.drive.est_R_r_Ohm) - (value("plant.R_r_Ohm") + 0.91 * 0.91)) <
            1e-12);
    QCOMPARE(static_cast<double>(s.drive.est_L_m_H), value("plant.L_m_H"));
    QFile res(dir_.filePath("fit/residuals_1.csv"));
    QVERIFY(res.open(QIODevice::ReadOnly));
    QVERIFY(res.readLine().startsWith("t [s],theta_meas [rad],theta_sim [rad],theta_res [rad]"));
  }

  void badRequestsExitWith2() {
    SimResult r =
        run_smc_sim({"identify", dir_.filePath("rec"), "--fit", "plant.L_lr_H", "--out", dir_.filePath("x")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("not identifiable from terminal data"), qPrintable(r.err));
    QVERIFY(!QFile::exists(dir_.filePath("x/identified.json")));
    // A CSV without its run.json and without --scenario: which scenario ran it is unknown.
    QVERIFY(QFile::copy(dir_.filePath("rec/samples.csv"), dir_.filePath("alone.csv")));
    r = run_smc_sim({"identify", dir_.filePath("alone.csv"), "--out", dir_.filePath("x")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("--scenario FILE"), qPrintable(r.err));
    r = run_smc_sim({"identify", dir_.filePath("nowhere"), "--out", dir_.filePath("x")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("does not exist"), qPrintable(r.err));
  }

 private:
  QTemporaryDir dir_;
};

QTEST_GUILESS_MAIN(TestSmcSimIdentify)
#include "test_smc_sim_identify.moc"
