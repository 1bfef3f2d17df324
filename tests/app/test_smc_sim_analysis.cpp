// smc-sim's analysis as a user runs it: `smc-sim spectrum` on a test sinusoid (amplitude within 1 %,
// frequency within one bin), on the paper's sgn and HOSM runs (the chattering), its options and errors;
// the step-response metrics of `smc-sim run` with a step reference.
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <numbers>

#include "run_smc_sim.h"

namespace {

struct Peak {
  bool ok = false;
  double f_Hz = 0, amplitude = 0, resolution_Hz = 0;
};

Peak parse_peak(const QString& out) {
  static const QRegularExpression re(
      R"(resolution ([0-9.eE+-]+) Hz\): peak ([0-9.eE+-]+) Hz, amplitude ([0-9.eE+-]+))");
  const auto m = re.match(out);
  if (!m.hasMatch()) return {};
  return {true, m.captured(2).toDouble(), m.captured(3).toDouble(), m.captured(1).toDouble()};
}

// A samples-like CSV: t [s], theta [rad], i_qse_ref [A] = offset + a cos(2 pi f t + phase).
QString write_tone(const QString& path, double fs, int n, double a, double f) {
  QFile out(path);
  if (!out.open(QIODevice::WriteOnly)) return {};
  out.write("t [s],theta [rad],i_qse_ref [A]\n");
  for (int k = 0; k < n; ++k) {
    const double t = k / fs;
    out.write(QByteArray::number(t, 'g', 17) + ",0," +
              QByteArray::number(0.4 + a * std::cos(2 * std::numbers::pi * f * t + 0.7), 'g', 17) + "\n");
  }
  return path;
}

}  // namespace

class TestSmcSimAnalysis : public QObject {
  Q_OBJECT
 private slots:
  void spectrumReadsATestSinusoid_data() {
    QTest::addColumn<QString>("window");
    for (const char* w : {"hann", "hamming", "blackman-harris", "rectangular"}) QTest::newRow(w) << w;
  }
  void spectrumReadsATestSinusoid() {
    QFETCH(QString, window);
    QTemporaryDir dir;
    const double fs = 5000, a = 3.3, f = 777.7;
    const QString csv = write_tone(dir.filePath("tone.csv"), fs, 6000, a, f);
    const QString out = dir.filePath("spectrum.csv");
    const auto r = run_smc_sim(
        {"spectrum", csv, "--signal", "i_qse_ref_A", "--window", window, "--out", out, "--from", "0.1"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const Peak p = parse_peak(r.out);
    QVERIFY2(p.ok, qPrintable(r.out));
    QVERIFY2(std::abs(p.f_Hz - f) < p.resolution_Hz, qPrintable(r.out));
    QVERIFY2(std::abs(p.amplitude - a) < 0.01 * a, qPrintable(r.out));
    QVERIFY(r.out.contains("5500 samples"));  // --from 0.1 s drops the first 500
    // The CSV: its header names the unit; its largest bin is next to the peak.
    QFile f_out(out);
    QVERIFY(f_out.open(QIODevice::ReadOnly));
    QCOMPARE(f_out.readLine().trimmed(), QByteArray("f [Hz],amplitude [A],psd [A^2/Hz]"));
    double best_f = 0, best_a = -1;
    while (!f_out.atEnd()) {
      const auto cells = f_out.readLine().trimmed().split(',');
      QCOMPARE(cells.size(), 3);
      if (cells[1].toDouble() > best_a) {
        best_a = cells[1].toDouble();
        best_f = cells[0].toDouble();
      }
    }
    QVERIFY(std::abs(best_f - f) < p.resolution_Hz);
    QVERIFY(best_a <= p.amplitude * (1 + 1e-9));  // the refined peak is never below the bins
  }

  void spectrumOfThePaperRuns() {
    // sgn chatters (a limit cycle of +-9 A), HOSM does not: sgn's peak above 20 Hz is tens of times
    // HOSM's; both are read from a run directory with the default signal (i*_qse).
    QTemporaryDir dir;
    Peak peaks[2];
    const char* controllers[] = {"sgn", "hosm"};
    for (int i = 0; i < 2; ++i) {
      const QString run_dir = dir.filePath(controllers[i]);
      const auto r = run_smc_sim({"run", "paper", "--controller", controllers[i], "--out", run_dir});
      QVERIFY2(r.code == 0, qPrintable(r.err));
      const auto s = run_smc_sim({"spectrum", run_dir});
      QVERIFY2(s.code == 0, qPrintable(s.err));
      QVERIFY(s.out.startsWith("i_qse_ref [A], hann window"));
      peaks[i] = parse_peak(s.out);
      QVERIFY2(peaks[i].ok, qPrintable(s.out));
      QVERIFY(peaks[i].f_Hz >= 20.0 && peaks[i].f_Hz <= 2500.0);
    }
    QVERIFY2(peaks[0].amplitude > 20 * peaks[1].amplitude,
             qPrintable(QString("sgn %1 A, hosm %2 A").arg(peaks[0].amplitude).arg(peaks[1].amplitude)));
    // A +-9 A square wave has a fundamental of 4/pi 9 A: sgn's peak cannot exceed it.
    QVERIFY(peaks[0].amplitude <= 4 / std::numbers::pi * 9.0 * 1.01);
  }

  void spectrumErrorsNameTheProblem() {
    QTemporaryDir dir;
    const QString csv = write_tone(dir.filePath("tone.csv"), 1000, 100, 1, 50);
    auto r = run_smc_sim({"spectrum", csv, "--signal", "omega"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("'omega' is not a column") && r.err.contains("i_qse_ref_A"), qPrintable(r.err));
    r = run_smc_sim({"spectrum", csv, "--window", "hanning"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("blackman-harris"), qPrintable(r.err));
    r = run_smc_sim({"spectrum", csv, "--from", "5", "--to", "6"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("fewer than 8 samples"), qPrintable(r.err));
    r = run_smc_sim({"spectrum", dir.filePath("missing")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("cannot read"), qPrintable(r.err));
    QFile bad(dir.filePath("bad.csv"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("t [s],i_qse_ref [A]\n0,1\n0.001,x\n");
    bad.close();
    r = run_smc_sim({"spectrum", bad.fileName()});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("line 3"), qPrintable(r.err));
  }

  void stepMetricsInRunJsonAndSummary() {
    // A 1 rad step for Slotine's controller: the summary line and run.json carry the step metrics; a
    // step run that settles is "tracked" although its error starts at the step (1 rad > 0.5 rad).
    QTemporaryDir dir;
    const QString out = dir.filePath("step");
    const auto r = run_smc_sim({"run", "paper", "--controller", "slotine", "--set", "reference.ref_kind=step",
                                "--set", "reference.step_t0_s=0.1", "--out", out});
    QVERIFY2(r.code == 0, qPrintable(r.err + r.out));
    QVERIFY2(r.out.contains("step response: rise (10-90 %)"), qPrintable(r.out));
    QFile f(out + "/run.json");
    QVERIFY(f.open(QIODevice::ReadOnly));
    const auto doc = QJsonDocument::fromJson(f.readAll()).object();
    QCOMPARE(doc["verdict"].toString(), QStringLiteral("tracked"));
    const auto m = doc["metrics"].toObject();
    for (const char* k :
         {"step_rise_time_s", "step_overshoot_pct", "step_settling_time_s", "step_steady_error_rad"})
      QVERIFY2(m[k].isDouble(), k);
    QVERIFY(m["step_rise_time_s"].toDouble() > 0);
    QVERIFY(m["step_settling_time_s"].toDouble() >= m["step_rise_time_s"].toDouble());
    QVERIFY(std::abs(m["step_steady_error_rad"].toDouble()) < 0.02);  // within the 2 % band of 1 rad
    // The paper's cos1 reference has no step: the keys are there, null (NaN), and nothing is printed.
    const auto c = run_smc_sim({"run", "paper", "--out", dir.filePath("cos1")});
    QCOMPARE(c.code, 0);
    QVERIFY(!c.out.contains("step response"));
    QFile g(dir.filePath("cos1") + "/run.json");
    QVERIFY(g.open(QIODevice::ReadOnly));
    const auto m2 = QJsonDocument::fromJson(g.readAll()).object()["metrics"].toObject();
    QVERIFY(m2.contains("step_rise_time_s") && m2["step_rise_time_s"].isNull());
  }

  void stepThatDoesNotSettleIsReported() {
    // The paper's HOSM gains move a 1 rad step too slowly to settle in 2 s: exit code 4, and why.
    QTemporaryDir dir;
    const auto r =
        run_smc_sim({"run", "paper", "--set", "reference.ref_kind=step", "--out", dir.filePath("hosm")});
    QCOMPARE(r.code, 4);
    QVERIFY2(r.err.contains("did not settle within 2 %"), qPrintable(r.err));
    QVERIFY(r.out.contains("rise (10-90 %) nan s"));
  }
};

QTEST_GUILESS_MAIN(TestSmcSimAnalysis)
#include "test_smc_sim_analysis.moc"
