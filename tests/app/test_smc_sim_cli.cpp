// The smc-sim command line as a user runs it: outputs, summary, help and error handling.
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/experiments.h"
#include "model/friction.h"
#include "run_smc_sim.h"

namespace {
using Result = SimResult;
Result run(const QStringList& args) {
  return run_smc_sim(args);
}
}  // namespace

class TestSmcSimCli : public QObject {
  Q_OBJECT
 private slots:
  void dolWritesCsvAndSummary() {
    QTemporaryDir dir;
    const QString csv = dir.filePath("dol.csv");
    const auto r =
        run({"dol", "--line-voltage", "230", "--frequency", "50", "--duration", "1", "--out", csv});
    QCOMPARE(r.code, 0);
    const auto lines = r.out.trimmed().split('\n');
    QCOMPARE(lines.size(), 1);  // one-line JSON summary
    QJsonParseError perr;
    const auto doc = QJsonDocument::fromJson(lines[0].toUtf8(), &perr);
    QCOMPARE(perr.error, QJsonParseError::NoError);
    const auto o = doc.object();
    for (const char* k :
         {"peak_torque_N_m", "peak_current_A", "time_to_95pct_sync_s", "final_speed_rad_per_s"})
      QVERIFY2(o.contains(k), k);
    // The figures are the model's own: run_dol with the same settings, to the 6 digits printed.
    smc::model::DolSettings settings;
    settings.supply = {230.0, 50.0};
    settings.duration_s = 1.0;
    settings.integrator = {smc::model::Method::rk4, 10e-6};  // the CLI's defaults (--method, --step-us)
    const auto model = smc::model::run_dol(smc::model::PlantParams{}, settings, {});
    QVERIFY(std::holds_alternative<smc::model::DolSummary>(model));
    const auto& m = std::get<smc::model::DolSummary>(model);
    QVERIFY(m.time_to_95pct_sync_s.has_value());
    const auto same = [](double printed, double exact) {
      return std::abs(printed - exact) <= 5e-6 * std::abs(exact);
    };
    const double w_final = o["final_speed_rad_per_s"].toDouble();
    const double t95_s = o["time_to_95pct_sync_s"].toDouble();
    QVERIFY2(same(o["peak_torque_N_m"].toDouble(), m.peak_torque_N_m), qPrintable(lines[0]));
    QVERIFY2(same(o["peak_current_A"].toDouble(), m.peak_current_A), qPrintable(lines[0]));
    QVERIFY2(same(t95_s, *m.time_to_95pct_sync_s), qPrintable(lines[0]));
    QVERIFY2(same(w_final, m.final_speed_rad_per_s), qPrintable(lines[0]));
    // ... and the physics of a 3 hp machine started DOL: several times rated torque (14.96 N m) and
    // current (9 A rms) at the peak, up to speed within a second, a little below synchronous speed
    // (2 pi 50 / 2 rad/s) at no load: the steady-state torque at that slip is the friction's there.
    const double w_sync = 2 * std::numbers::pi * 50.0 / 2;
    QVERIFY(o["peak_torque_N_m"].toDouble() > 3 * 14.96);
    QVERIFY(o["peak_current_A"].toDouble() > 3 * 9 * std::numbers::sqrt2);
    QVERIFY(t95_s > 0.05 && t95_s < 1.0);
    QVERIFY(w_final > 0.97 * w_sync && w_final < w_sync);
    const auto steady =
        smc::model::run_locked_steady_state(smc::model::PlantParams{}, settings.supply, 1 - w_final / w_sync);
    QVERIFY(std::holds_alternative<smc::model::SteadyStateResult>(steady));
    const double T_final_N_m = std::get<smc::model::SteadyStateResult>(steady).torque_N_m;
    qInfo("final speed %.6g rad/s: steady-state torque %.4g N m", w_final, T_final_N_m);
    const double T_friction_N_m = smc::model::friction_terms(smc::model::PlantParams{}, w_final).total_N_m();
    QVERIFY2(std::abs(T_final_N_m - T_friction_N_m) < 0.02 * T_friction_N_m,
             qPrintable(QString("%1 vs friction %2 N m").arg(T_final_N_m).arg(T_friction_N_m)));

    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const auto rows = QString::fromUtf8(f.readAll()).trimmed().split('\n');
    QCOMPARE(rows.size(), 1 + 10001);  // header + t = 0 .. 1 s every 100 us
    QVERIFY(rows[0].startsWith(
        "t [s],i_ds [A],i_qs [A],i_dr [A],i_qr [A],i_dm [A],i_qm [A],i_a [A],i_b [A],i_c [A],"
        "omega_r [rad/s],theta_r [rad],T_e [N m]"));
    // The CSV is the same run, sampled as the summary was: its largest |T_e| and phase current are
    // the peaks, and its speed first reaches 95 % of synchronous at t95 (to the CSV's 9 digits).
    double T_max_N_m = 0, i_max_A = 0, t_cross_s = -1;
    for (qsizetype k = 1; k < rows.size(); ++k) {
      const auto c = rows[k].split(',');
      T_max_N_m = std::max(T_max_N_m, std::abs(c[12].toDouble()));
      for (int phase : {7, 8, 9}) i_max_A = std::max(i_max_A, std::abs(c[phase].toDouble()));
      if (t_cross_s < 0 && c[10].toDouble() >= 0.95 * w_sync) t_cross_s = c[0].toDouble();
    }
    const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-8 * std::abs(b); };
    QVERIFY2(close(T_max_N_m, m.peak_torque_N_m),
             qPrintable(QString("%1 vs %2").arg(T_max_N_m).arg(m.peak_torque_N_m)));
    QVERIFY2(close(i_max_A, m.peak_current_A),
             qPrintable(QString("%1 vs %2").arg(i_max_A).arg(m.peak_current_A)));
    QVERIFY2(std::abs(t_cross_s - *m.time_to_95pct_sync_s) < 1e-9,
             qPrintable(QString("%1 vs %2").arg(t_cross_s).arg(*m.time_to_95pct_sync_s)));
    const auto last = rows.back().split(',');
    QCOMPARE(last.size(), 13);
    QCOMPARE(last[0].toDouble(), 1.0);
    QVERIFY(same(last[10].toDouble(), w_final));
  }

  void helpDocumentsOptions() {
    const auto r = run({"dol", "--help"});
    QCOMPARE(r.code, 0);
    for (const char* opt : {"--line-voltage", "--frequency", "--duration", "--out", "--set", "--step-us"})
      QVERIFY2(r.out.contains(opt), opt);
  }

  void badParameterIsRefused() {
    const auto r = run({"dol", "--set", "L_m_H=-1"});
    QVERIFY(r.code != 0);
    QVERIFY2(r.err.contains("L_m_H (Lm) = -1 is below the allowed range (0, 10] H"), qPrintable(r.err));
    QVERIFY(r.out.isEmpty());
    const auto r2 = run({"dol", "--set", "Rc=abc"});
    QVERIFY(r2.code != 0);
    QVERIFY(r2.err.contains("not a number"));
    const auto r3 = run({"dol", "--set", "nonsense=1"});
    QVERIFY(r3.code != 0);
    QVERIFY(r3.err.contains("unknown parameter 'nonsense'"));
  }

  void rcInfinityViaSet() {
    const auto r = run({"dol", "--duration", "0.2", "--set", "Rc=inf"});
    QCOMPARE(r.code, 0);
  }

  void divergenceIsReported() {
    QTemporaryDir dir;
    const auto r = run({"dol", "--duration", "0.2", "--step-us", "30", "--out", dir.filePath("x.csv")});
    QCOMPARE(r.code, 3);
    QVERIFY2(r.err.contains("diverged at t = ") && r.err.contains("stability limit"), qPrintable(r.err));
    QVERIFY(QFile::exists(dir.filePath("x.csv")));  // the samples before the fault are kept
  }

  void schemaDescribesEveryGroup() {
    const auto r = run({"schema"});
    QCOMPARE(r.code, 0);
    QJsonParseError perr;
    const auto doc = QJsonDocument::fromJson(r.out.toUtf8(), &perr);
    QCOMPARE(perr.error, QJsonParseError::NoError);
    const auto props = doc.object()["properties"].toObject();
    for (const char* g : {"plant", "inverter", "sensors", "load", "drive", "gains", "reference", "sim"})
      QVERIFY2(props[g].toObject()["additionalProperties"] == false, g);
    const auto W = props["gains"].toObject()["properties"].toObject()["hosm_W"].toObject();
    QCOMPARE(W["exclusiveMinimum"].toDouble(), 0.0);
    QCOMPARE(W["default"].toDouble(), 8.0);
    // Rc accepts a number above 0 or the string "inf".
    const auto Rc = props["plant"].toObject()["properties"].toObject()["R_c_Ohm"].toObject();
    QCOMPARE(Rc["anyOf"].toArray().size(), 2);
    QCOMPARE(Rc["anyOf"].toArray()[1].toObject()["const"].toString(), QString("inf"));
  }

  void steadyAndParams() {
    const auto r = run({"steady", "--slip", "0.05"});
    QCOMPARE(r.code, 0);
    const auto o = QJsonDocument::fromJson(r.out.trimmed().toUtf8()).object();
    QVERIFY(o["torque_N_m"].toDouble() > 5.0 && o["torque_N_m"].toDouble() < 15.0);
    const auto p = run({"params"});
    QCOMPARE(p.code, 0);
    QVERIFY(p.out.contains("R_c_Ohm") && p.out.contains("(0, inf] Ohm"));
  }
};

QTEST_GUILESS_MAIN(TestSmcSimCli)
#include "test_smc_sim_cli.moc"
