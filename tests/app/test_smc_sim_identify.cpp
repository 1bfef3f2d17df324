// smc-sim identify as a user runs it: a run of a machine that differs from the paper's (Rr +30 %,
// Lm -15 %, J x2) is fitted from the paper scenario; identified.json, scenario.json and the residuals
// are written and say what they should; bad requests and data exit 2 with a sentence naming why.
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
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
    // Ideal sensors and no configured noise: no information bound, and a sentence that says so.
    QVERIFY(params["plant.R_r_Ohm"].toObject()["crlb"].isNull());
    QVERIFY(id["crlb_note"].toString().contains("ideal"));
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

  // The before/after comparison ("Done when"): a quantised recording of the machine (2048-line
  // encoder, 12-bit ADC) is fitted; another run of the same machine (another amplitude) is simulated
  // as it ran with the paper's plant and with the identified one. After is far closer, at the
  // closed-loop noise level; the information bound is in identified.json.
  void validateComparesBeforeAndAfter() {
    const QStringList machine{"--set", "plant.R_r_Ohm=0.975",      "--set", "plant.L_m_H=0.05355",
                              "--set", "plant.J_kg_m2=0.12",       "--set", "sim.estimates_follow_plant=0",
                              "--set", "drive.est_R_r_Ohm=1.5781", "--set", "sensors.encoder_lines=2048",
                              "--set", "sensors.adc_bits=12"};
    SimResult r = run_smc_sim(QStringList{"run", "paper"} + machine +
                              QStringList{"--set", "sim.duration_s=1.3", "--out", dir_.filePath("qrec")});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    r = run_smc_sim(QStringList{"run", "paper"} + machine +
                    QStringList{"--set", "sim.duration_s=1", "--set", "reference.cos_A_rad=1.5", "--out",
                                dir_.filePath("qval")});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    r = run_smc_sim({"identify", dir_.filePath("qrec"), "--scenario", "paper", "--set",
                     "sensors.encoder_lines=2048", "--set", "sensors.adc_bits=12", "--validate",
                     dir_.filePath("qval"), "--out", dir_.filePath("qfit")});
    QVERIFY2(r.code == 0, qPrintable(r.err + r.out));
    QVERIFY2(r.out.contains("validation on"), qPrintable(r.out));
    const QJsonObject v = read_json(dir_.filePath("qfit/validation.json"));
    QCOMPARE(v["format"].toString(), QStringLiteral("smc-workbench-validation"));
    const QJsonObject ch = v["runs"].toArray().first().toObject()["channels"].toObject();
    for (const char* c : {"theta_err", "i_qse"}) {
      const QJsonObject o = ch[c].toObject();
      const double before = o["rms_before"].toDouble(), after = o["rms_after"].toDouble();
      const double noise = std::max(o["noise_sd"].toDouble(), o["noise_floor"].toDouble());
      qInfo("%s: RMS before %.3g, after %.3g, noise %.3g (sensor %.3g, closed loop %.3g)", c, before, after,
            noise, o["noise_sd"].toDouble(), o["noise_floor"].toDouble());
      QVERIFY2(after < before / 5, c);
      QVERIFY2(after < 5 * noise, c);
    }
    const QJsonObject id = read_json(dir_.filePath("qfit/identified.json"));
    const double bound = id["parameters"].toObject()["plant.J_kg_m2"].toObject()["crlb"].toDouble();
    QVERIFY(bound > 0 && bound < 0.01);
  }

  // --run-tests: the standstill tests on a machine with another rotor resistance, then the fit.
  void runTestsThenFit() {
    const QString out = dir_.filePath("tests");
    const SimResult r = run_smc_sim({"identify", "--run-tests", "--tests", "dc,ac", "--set",
                                     "ident.ac_cycles=2", "--machine-set", "plant.R_r_Ohm=0.975", "--fit",
                                     "plant.R_s_Ohm,plant.L_ls_H,plant.L_m_H,plant.R_r_Ohm", "--out", out});
    QVERIFY2(r.code == 0, qPrintable(r.err + r.out));
    for (const char* t : {"dc", "ac"}) {
      QVERIFY(QFile::exists(out + "/" + t + "/samples.csv"));
      const QJsonObject run = read_json(out + "/" + t + "/run.json");
      // run.json holds the scenario as the user knows it: the paper's rotor, the test.
      const QJsonObject sc = run["scenario"].toObject();
      QCOMPARE(sc["plant"].toObject()["R_r_Ohm"].toDouble(), 0.75);
      QCOMPARE(sc["ident"].toObject()["test"].toString(), QString::fromLatin1(t));
    }
    const QJsonObject id = read_json(out + "/identified.json");
    const double rr = id["parameters"].toObject()["plant.R_r_Ohm"].toObject()["value"].toDouble();
    QVERIFY2(std::abs(rr / 0.975 - 1) < 1e-3, qPrintable(QString::number(rr)));
    // The scenario to use next is not a test any more.
    const QJsonObject next = read_json(out + "/scenario.json");
    QVERIFY(!next.contains("ident"));
    QCOMPARE(next["plant"].toObject()["R_r_Ohm"].toDouble(), rr);
    const SimResult bad = run_smc_sim({"identify", "--run-tests", "--tests", "spin", "--out", out});
    QCOMPARE(bad.code, 2);
    QVERIFY2(bad.err.contains("'spin' is not a test"), qPrintable(bad.err));
    const SimResult noise = run_smc_sim({"identify", "--run-tests", "--noise", "phase=1", "--out", out});
    QCOMPARE(noise.code, 2);
    QVERIFY2(noise.err.contains("--noise phase=1"), qPrintable(noise.err));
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
