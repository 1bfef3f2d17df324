// The smc-sim command line as a user runs it: outputs, summary, help and error handling.
#include <QFile>
#include <QJsonDocument>
#include <QJsonArray>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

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
    // A 3 hp machine started DOL: several times rated torque (14.96 N m) and current (9 A rms)
    // at the peak, up to speed within a second, a little below synchronous speed at no load.
    QVERIFY(o["peak_torque_N_m"].toDouble() > 3 * 14.96);
    QVERIFY(o["peak_current_A"].toDouble() > 3 * 9 * 1.414);
    QVERIFY(o["time_to_95pct_sync_s"].toDouble() > 0.05 && o["time_to_95pct_sync_s"].toDouble() < 1.0);
    const double w_final = o["final_speed_rad_per_s"].toDouble();
    QVERIFY(w_final > 0.97 * 157.08 && w_final < 157.08);

    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const auto rows = QString::fromUtf8(f.readAll()).trimmed().split('\n');
    QCOMPARE(rows.size(), 1 + 10001);  // header + t = 0 .. 1 s every 100 us
    QVERIFY(rows[0].startsWith(
        "t [s],i_ds [A],i_qs [A],i_dr [A],i_qr [A],i_dm [A],i_qm [A],i_a [A],i_b [A],i_c [A],"
        "omega_r [rad/s],theta_r [rad],T_e [N m]"));
    const auto last = rows.back().split(',');
    QCOMPARE(last.size(), 13);
    QCOMPARE(last[0].toDouble(), 1.0);
    QVERIFY(std::abs(last[10].toDouble() - w_final) < 1e-3);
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
