// Identification over the link (issue 11, sections 1 and 5): smc-target runs with a machine the host
// does not know (`--set plant.*`: Rs +10 %, Rr +30 %, Lm -15 %, J x2, friction x1.5), `smc-link
// identify` runs the four tests on it over TCP and records each, and `smc-sim identify DIR` fits the
// folder from the paper's values: Rs and Rr within 3 %, Lm within 5 % (J is printed); `smc-link
// upload-estimates` writes the fit's drive estimates with read-back (section 3). And a test that
// faults (overspeed in no_load) stops the sequence with its reason, keeping what was recorded. The
// same through the target's switching inverter with quantised, noisy sensors (section 5), with the
// before/after validation on a run of that machine.
// Commissioning over the link: `smc-link commission` on a target with two installation faults.
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTest>
#include <cmath>
#include <variant>

#include "hardware/telemetry_recorder.h"
#include "io/file.h"
#include "link_fixture.h"
#include "model/scenario_io.h"

using namespace smc;

namespace {

struct Result {
  int code = -1;
  QString out, err;
};

Result run_exe(const QString& exe, const QStringList& args) {
  QProcess p;
  p.start(exe, args);
  Result r;
  if (!p.waitForFinished(120000)) {
    p.kill();
    p.waitForFinished();
    r.err = QStringLiteral("timed out");
    return r;
  }
  r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromUtf8(p.readAllStandardOutput());
  r.err = QString::fromUtf8(p.readAllStandardError());
  return r;
}

QJsonObject read_json(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(f.readAll()).object();
}

// The hidden machine: the paper's (Rs 0.55, Rr 0.75, Lm 0.063, J 0.06, Fc 0.0085, Fs 0.0085,
// Fv 0.000656) perturbed. The host's scenario stays the paper's.
constexpr double kRs = 0.605, kRr = 0.975, kLm = 0.05355, kJ = 0.12;

// The fitted values of identified.json in a fit's directory (NaN for a key it lacks).
struct Recovered {
  double Rs, Rr, Lm, J;
};
Recovered read_identified(const QString& fit_dir) {
  const QJsonObject p =
      read_json(fit_dir + QStringLiteral("/identified.json")).value(QStringLiteral("parameters")).toObject();
  const auto value = [&p](const char* key) {
    return p.value(QLatin1String(key)).toObject().value(QStringLiteral("value")).toDouble(std::nan(""));
  };
  return {value("plant.R_s_Ohm"), value("plant.R_r_Ohm"), value("plant.L_m_H"), value("plant.J_kg_m2")};
}

double rel(double got, double truth) {
  return std::abs(got / truth - 1.0);
}

}  // namespace

class TestLinkIdentify : public QObject {
  Q_OBJECT

 private slots:
  void commissionOverTcpFindsTwoFaults() {
    // The target's installation: phase b's sensor 0.3 A off and a reversed encoder; the host's
    // scenario has neither (smc-link commission, then the verdicts in DIR/commission.json).
    test::LinkFixture fx{true};
    QCOMPARE(fx.start({QStringLiteral("--speed"), QStringLiteral("8"), QStringLiteral("--set"),
                       QStringLiteral("sensors.current_offset_b_A=0.3"), QStringLiteral("--set"),
                       QStringLiteral("sensors.encoder_direction=-1")}),
             QString());
    const QString dir = fx.dir() + QStringLiteral("/commission");
    const Result link =
        run_exe(QStringLiteral(SMC_LINK_EXE),
                {QStringLiteral("commission"), fx.endpoint().to_string(), QStringLiteral("--out"), dir});
    QVERIFY2(link.code == 1,
             qPrintable(QStringLiteral("exit %1\n%2%3").arg(link.code).arg(link.err, link.out)));
    const QJsonObject doc = read_json(dir + QStringLiteral("/commission.json"));
    QCOMPARE(doc.value(QStringLiteral("format")).toString(), QStringLiteral("smc-workbench-commissioning"));
    QVERIFY(!doc.value(QStringLiteral("all_pass")).toBool());
    QHash<QString, QJsonObject> by_name;
    for (const auto& c : doc.value(QStringLiteral("checks")).toArray())
      by_name.insert(c.toObject().value(QStringLiteral("name")).toString(), c.toObject());
    QCOMPARE(by_name.size(), 6);
    const auto verdict = [&](const char* n) {
      return by_name.value(QLatin1String(n)).value(QStringLiteral("verdict")).toString();
    };
    QCOMPARE(verdict("offset_b"), QStringLiteral("fail"));
    QVERIFY(std::abs(by_name.value(QStringLiteral("offset_b")).value(QStringLiteral("measured")).toDouble() -
                     0.3) < 1e-4);
    QCOMPARE(verdict("encoder_direction"), QStringLiteral("fail"));
    QCOMPARE(by_name.value(QStringLiteral("encoder_direction")).value(QStringLiteral("measured")).toDouble(),
             -1.0);
    QCOMPARE(verdict("phase_order"), QStringLiteral("inconclusive"));
    for (const char* n : {"offset_a", "encoder_lines", "pole_pairs"})
      QCOMPARE(verdict(n), QStringLiteral("pass"));
    QVERIFY(link.out.contains(QStringLiteral("set drive.i_offset_b_A = 0.300")));
    QVERIFY(QFile::exists(dir + QStringLiteral("/rotate/recording.csv")));
  }

  void identifyOverTcpRecoversAHiddenMachine() {
    test::LinkFixture fx{true};
    const QStringList hidden = {QStringLiteral("--set"), QStringLiteral("plant.R_s_Ohm=%1").arg(kRs),
                                QStringLiteral("--set"), QStringLiteral("plant.R_r_Ohm=%1").arg(kRr),
                                QStringLiteral("--set"), QStringLiteral("plant.L_m_H=%1").arg(kLm),
                                QStringLiteral("--set"), QStringLiteral("plant.J_kg_m2=%1").arg(kJ),
                                QStringLiteral("--set"), QStringLiteral("plant.F_c_N_m=0.01275"),
                                QStringLiteral("--set"), QStringLiteral("plant.F_s_N_m=0.01275"),
                                QStringLiteral("--set"), QStringLiteral("plant.F_v_N_m_s_per_rad=0.000984")};
    QCOMPARE(fx.start(QStringList{QStringLiteral("--speed"), QStringLiteral("8")} + hidden), QString());
    const QString dir = fx.dir() + QStringLiteral("/tests");
    const Result link =
        run_exe(QStringLiteral(SMC_LINK_EXE),
                {QStringLiteral("identify"), fx.endpoint().to_string(), QStringLiteral("--out"), dir});
    QVERIFY2(link.code == 0,
             qPrintable(QStringLiteral("exit %1\n%2%3").arg(link.code).arg(link.err, link.out)));
    // Each test: a complete recording at the loop rate and the scenario the host knows.
    const struct {
      const char* name;
      std::size_t samples;
    } tests[] = {{"dc", 2000}, {"ac", 8334}, {"no_load", 5500}, {"coast", 4000}};
    for (const auto& t : tests) {
      const QString sub = dir + QLatin1Char('/') + QLatin1String(t.name);
      hardware::Recording rec;
      QString err;
      QVERIFY2(hardware::read_recording(sub + QStringLiteral("/recording.csv"), rec, err), qPrintable(err));
      QCOMPARE(rec.ticks.size(), t.samples);
      const QJsonObject run = read_json(sub + QStringLiteral("/run.json"));
      QCOMPARE(run.value(QStringLiteral("test")).toString(), QString::fromLatin1(t.name));
      QVERIFY(run.value(QStringLiteral("link")).toObject().value(QStringLiteral("complete")).toBool());
      // The host's scenario, not the hidden machine's.
      QCOMPARE(run.value(QStringLiteral("scenario"))
                   .toObject()
                   .value(QStringLiteral("plant"))
                   .toObject()
                   .value(QStringLiteral("R_r_Ohm"))
                   .toDouble(),
               0.75);
    }
    const QString fit = fx.dir() + QStringLiteral("/fit");
    const Result sim =
        run_exe(QStringLiteral(SMC_SIM_EXE), {QStringLiteral("identify"), dir, QStringLiteral("--out"), fit});
    QVERIFY2(sim.code == 0, qPrintable(sim.err + sim.out));
    qInfo("%s", qPrintable(sim.out));
    const Recovered r = read_identified(fit);
    const double Rs = r.Rs, Rr = r.Rr, Lm = r.Lm, J = r.J;
    qInfo("recovered: Rs %.6g (%+.2f %%), Rr %.6g (%+.2f %%), Lm %.6g (%+.2f %%), J %.6g (%+.2f %%)", Rs,
          100 * (Rs / kRs - 1), Rr, 100 * (Rr / kRr - 1), Lm, 100 * (Lm / kLm - 1), J, 100 * (J / kJ - 1));
    QVERIFY2(rel(Rs, kRs) < 0.03, qPrintable(QStringLiteral("Rs %1").arg(Rs)));
    QVERIFY2(rel(Rr, kRr) < 0.03, qPrintable(QStringLiteral("Rr %1").arg(Rr)));
    QVERIFY2(rel(Lm, kLm) < 0.05, qPrintable(QStringLiteral("Lm %1").arg(Lm)));
    QVERIFY(std::isfinite(J));

    // Section 3: the estimates go to the target's drive with read-back, and read back as written.
    const Result up =
        run_exe(QStringLiteral(SMC_LINK_EXE), {QStringLiteral("upload-estimates"), fx.endpoint().to_string(),
                                               fit + QStringLiteral("/scenario.json")});
    QVERIFY2(up.code == 0, qPrintable(up.err + up.out));
    QVERIFY2(up.err.contains(QStringLiteral("6 parameters written and read back")), qPrintable(up.err));
    std::string text, error;
    QVERIFY(io::read_file((fit + QStringLiteral("/scenario.json")).toStdString(), text, error));
    const auto parsed = model::scenario_from_json(text);
    QVERIFY(std::holds_alternative<model::Scenario>(parsed));
    const control::DriveParams want = model::effective_drive(std::get<model::Scenario>(parsed));
    const Result got =
        run_exe(QStringLiteral(SMC_LINK_EXE), {QStringLiteral("get"), fx.endpoint().to_string(),
                                               QStringLiteral("est_R_r_Ohm"), QStringLiteral("est_L_m_H")});
    QVERIFY2(got.code == 0, qPrintable(got.err));
    QVERIFY2(got.out.contains(
                 QStringLiteral("est_R_r_Ohm = %1").arg(static_cast<double>(want.est_R_r_Ohm), 0, 'g', 17)),
             qPrintable(got.out));
    QVERIFY2(got.out.contains(
                 QStringLiteral("est_L_m_H = %1").arg(static_cast<double>(want.est_L_m_H), 0, 'g', 17)),
             qPrintable(got.out));
    QVERIFY(std::abs(static_cast<double>(want.est_L_m_H) / kLm - 1) <
            0.05);  // the identified one, not the paper's
  }

  // Issue 11 section 5: the hidden machine behind the target's switching SVPWM inverter (2 us dead
  // time) with quantised, noisy sensors (2048-line encoder, its speed filtered at 100 Hz as a drive
  // does; 12-bit ADC; white noise of 0.05 A on each phase current, seeded). The host knows its
  // sensors and its dead time, and models the inverter by its period average (inverter.mode
  // pwm-average). Shortened tests over TCP, the fit from the paper's values: Rs, Rr, J within 3 %, Lm
  // within 5 %. Then a run of that machine (the paper's reference, recorded over the link) simulated
  // before (paper plant) and after (identified): the RMS of theta_err and i_qse falls to within a few
  // times the closed-loop noise floor.
  void identifyThroughSwitchingInverterAndNoisySensors() {
    test::LinkFixture fx{true};
    const QStringList sensors = {QStringLiteral("--set"), QStringLiteral("sensors.encoder_lines=2048"),
                                 QStringLiteral("--set"), QStringLiteral("sensors.adc_bits=12"),
                                 QStringLiteral("--set"), QStringLiteral("sensors.speed_filter_Hz=100"),
                                 QStringLiteral("--set"), QStringLiteral("sensors.current_noise_A=0.05")};
    const QStringList hidden = {QStringLiteral("--set"), QStringLiteral("plant.R_s_Ohm=%1").arg(kRs),
                                QStringLiteral("--set"), QStringLiteral("plant.R_r_Ohm=%1").arg(kRr),
                                QStringLiteral("--set"), QStringLiteral("plant.L_m_H=%1").arg(kLm),
                                QStringLiteral("--set"), QStringLiteral("plant.J_kg_m2=%1").arg(kJ),
                                QStringLiteral("--set"), QStringLiteral("plant.F_c_N_m=0.01275"),
                                QStringLiteral("--set"), QStringLiteral("plant.F_s_N_m=0.01275"),
                                QStringLiteral("--set"), QStringLiteral("plant.F_v_N_m_s_per_rad=0.000984"),
                                QStringLiteral("--set"), QStringLiteral("inverter.mode=pwm"),
                                QStringLiteral("--set"), QStringLiteral("sensors.noise_seed=7")};
    QCOMPARE(fx.start(QStringList{QStringLiteral("--speed"), QStringLiteral("8")} + hidden + sensors),
             QString());
    // What the host knows: its inverter's dead time (the default) modelled by the period average, its
    // sensors.
    const QStringList host =
        QStringList{QStringLiteral("--set"), QStringLiteral("inverter.mode=2")} + sensors;
    const QString dir = fx.dir() + QStringLiteral("/tests");
    const Result link = run_exe(
        QStringLiteral(SMC_LINK_EXE),
        QStringList{QStringLiteral("identify"), fx.endpoint().to_string(), QStringLiteral("--out"), dir} +
            host +
            QStringList{QStringLiteral("--set"), QStringLiteral("ident.ac_f1_Hz=5"), QStringLiteral("--set"),
                        QStringLiteral("ident.ac_f2_Hz=20"), QStringLiteral("--set"),
                        QStringLiteral("ident.ac_cycles=2"), QStringLiteral("--set"),
                        QStringLiteral("ident.nl_hold_s=0.25")});
    QVERIFY2(link.code == 0,
             qPrintable(QStringLiteral("exit %1\n%2%3").arg(link.code).arg(link.err, link.out)));
    // A run of the same machine to validate on: the paper's reference, recorded at the loop rate.
    const QString vrun = fx.dir() + QStringLiteral("/run");
    const Result run =
        run_exe(QStringLiteral(SMC_LINK_EXE),
                QStringList{QStringLiteral("run"), fx.endpoint().to_string(), QStringLiteral("paper"),
                            QStringLiteral("--decimation"), QStringLiteral("1"), QStringLiteral("--drive"),
                            QStringLiteral("--out"), vrun} +
                    host);
    QVERIFY2(run.code == 0, qPrintable(QStringLiteral("exit %1\n%2%3").arg(run.code).arg(run.err, run.out)));
    QStringList validate_sets;
    for (qsizetype k = 1; k < host.size(); k += 2)
      validate_sets << QStringLiteral("--validate-set") << host[k];
    const QString fit = fx.dir() + QStringLiteral("/fit");
    const Result sim =
        run_exe(QStringLiteral(SMC_SIM_EXE),
                QStringList{QStringLiteral("identify"), dir, QStringLiteral("--out"), fit,
                            QStringLiteral("--validate"), vrun + QStringLiteral("/recording.csv"),
                            QStringLiteral("--validate-scenario"), QStringLiteral("paper")} +
                    validate_sets);
    QVERIFY2(sim.code == 0, qPrintable(sim.err + sim.out));
    qInfo("%s", qPrintable(sim.out));
    const Recovered r = read_identified(fit);
    const double Rs = r.Rs, Rr = r.Rr, Lm = r.Lm, J = r.J;
    qInfo("recovered: Rs %+.2f %%, Rr %+.2f %%, Lm %+.2f %%, J %+.2f %%", 100 * (Rs / kRs - 1),
          100 * (Rr / kRr - 1), 100 * (Lm / kLm - 1), 100 * (J / kJ - 1));
    QVERIFY2(rel(Rs, kRs) < 0.03, qPrintable(QStringLiteral("Rs %1").arg(Rs)));
    QVERIFY2(rel(Rr, kRr) < 0.03, qPrintable(QStringLiteral("Rr %1").arg(Rr)));
    QVERIFY2(rel(Lm, kLm) < 0.05, qPrintable(QStringLiteral("Lm %1").arg(Lm)));
    QVERIFY2(rel(J, kJ) < 0.03, qPrintable(QStringLiteral("J %1").arg(J)));
    // Before and after: the identified plant predicts the run far better, down to near the noise floor
    // (the RMS between two realisations of the sensors' noise in closed loop).
    const QJsonArray runs =
        read_json(fit + QStringLiteral("/validation.json")).value(QStringLiteral("runs")).toArray();
    QCOMPARE(runs.size(), 1);
    const QJsonObject channels = runs[0].toObject().value(QStringLiteral("channels")).toObject();
    for (const char* c : {"theta_err", "i_qse"}) {
      const QJsonObject ch = channels.value(QLatin1String(c)).toObject();
      const double before = ch.value(QStringLiteral("rms_before")).toDouble(),
                   after = ch.value(QStringLiteral("rms_after")).toDouble(),
                   floor = ch.value(QStringLiteral("noise_floor")).toDouble();
      QVERIFY2(after < 0.2 * before && after < 3 * floor, qPrintable(QStringLiteral("%1: %2 -> %3 (floor %4)")
                                                                         .arg(QLatin1String(c))
                                                                         .arg(before)
                                                                         .arg(after)
                                                                         .arg(floor)));
    }
  }

  // The no_load test asks for 60 rad/s; a target limited to 30 rad/s trips (overspeed): the sequence
  // stops there with the fault named, the coast test is not run, and the recordings are kept.
  void aFaultStopsTheSequenceKeepingTheRecordings() {
    test::LinkFixture fx{true};
    QCOMPARE(fx.start({QStringLiteral("--speed"), QStringLiteral("8"),
                       QStringLiteral("--limit-speed-rad-per-s"), QStringLiteral("30")}),
             QString());
    const QString dir = fx.dir() + QStringLiteral("/tests");
    const Result r =
        run_exe(QStringLiteral(SMC_LINK_EXE),
                {QStringLiteral("identify"), fx.endpoint().to_string(), QStringLiteral("--tests"),
                 QStringLiteral("dc,no_load,coast"), QStringLiteral("--set"),
                 QStringLiteral("ident.dc_step_s=0.05"), QStringLiteral("--out"), dir});
    QVERIFY2(r.code == 1, qPrintable(QStringLiteral("exit %1\n%2%3").arg(r.code).arg(r.err, r.out)));
    QVERIFY2(r.err.contains(QStringLiteral("identify stopped: test no_load ended fault: overspeed")),
             qPrintable(r.err));
    QVERIFY2(r.out.contains(QStringLiteral("test dc: completed, 500 samples")), qPrintable(r.out));
    hardware::Recording rec;
    QString err;
    QVERIFY2(hardware::read_recording(dir + QStringLiteral("/no_load/recording.csv"), rec, err),
             qPrintable(err));
    QVERIFY(!rec.ticks.empty());
    const QJsonObject run = read_json(dir + QStringLiteral("/no_load/run.json"));
    QCOMPARE(run.value(QStringLiteral("link")).toObject().value(QStringLiteral("end")).toString(),
             QStringLiteral("fault: overspeed"));
    QVERIFY(!QFile::exists(dir + QStringLiteral("/coast")));
    // The target is left with no test set (the run consumed it).
    const Result get =
        run_exe(QStringLiteral(SMC_LINK_EXE),
                {QStringLiteral("get"), fx.endpoint().to_string(), QStringLiteral("ident.test")});
    QVERIFY2(get.out.contains(QStringLiteral("test = 0")), qPrintable(get.out + get.err));
  }
};

QTEST_GUILESS_MAIN(TestLinkIdentify)
#include "test_link_identify.moc"
