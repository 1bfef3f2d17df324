// smc-sim run / compare / check-gains / bench as a user runs them on the preset scenarios: the files a
// run writes, the figures the paper predicts, and how failures are reported (exit codes 2 and 4).
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QSet>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <numbers>
#include "run_smc_sim.h"

#include "model/metrics.h"

namespace {
using Result = SimResult;
Result run(const QStringList& args) {
  return run_smc_sim(args);
}

QString preset(const char* file) {
  return QStringLiteral(SMC_SCENARIOS_DIR "/") + file;
}

QJsonObject read_json(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  QJsonParseError e;
  const auto doc = QJsonDocument::fromJson(f.readAll(), &e);
  return e.error == QJsonParseError::NoError ? doc.object() : QJsonObject{};
}

struct Csv {
  QStringList header;
  QList<QList<double>> rows;
  int column(const QString& name) const { return static_cast<int>(header.indexOf(name)); }
};
Csv read_csv(const QString& path) {
  Csv c;
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return c;
  const auto lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
  if (lines.isEmpty()) return c;
  c.header = lines[0].split(',');
  for (qsizetype k = 1; k < lines.size(); ++k) {
    QList<double> r;
    for (const auto& field : lines[k].split(',')) r << field.toDouble();
    c.rows << r;
  }
  return c;
}

// Half a unit in the last of the 9 significant digits the CSV writes (%.9g) for a value near v.
double csv_rounding(double v) {
  return v == 0.0 ? 0.0 : 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(v))) - 8.0);
}

// A printed real-time factor (rounded to a unit) against the simulated time and the printed wall
// time per run (rounded to ms_half_unit): |factor - sim / wall| within the two roundings.
bool real_time_factor_consistent(double factor, double sim_s, double wall_ms, double ms_half_unit) {
  if (!(factor >= 0 && wall_ms > 0 && std::isfinite(factor) && std::isfinite(wall_ms))) return false;
  const double exact = 1000.0 * sim_s / wall_ms;
  return std::abs(factor - exact) <= 0.5 + exact * ms_half_unit / wall_ms + 1e-9;
}

double max_abs_theta_err_over_positive_time(const Csv& c) {
  const int t = c.column("t [s]"), e = c.column("theta_err [rad]");
  double m = 0.0;
  for (const auto& r : c.rows)
    if (r[t] >= 0.0) m = std::max(m, std::abs(r[e]));
  return m;
}
}  // namespace

class TestSmcSimRun : public QObject {
  Q_OBJECT
 private slots:
  void paperRunWritesSamplesAndReport() {
    QTemporaryDir dir;
    const QString out = dir.filePath("paper");
    const auto r = run({"run", preset("paper.json"), "--out", out});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("(hosm, nominal): completed"), qPrintable(r.out));

    const auto rep = read_json(out + "/run.json");
    QVERIFY2(!rep.isEmpty(), "run.json missing or not JSON");
    QCOMPARE(rep["project_version"].toString(), QStringLiteral(SMC_VERSION));
    QVERIFY(rep["wall_time_s"].toDouble() > 0.0);
    QCOMPARE(rep["outcome"].toObject()["end"].toString(), QStringLiteral("completed"));
    QCOMPARE(rep["verdict"].toString(), QStringLiteral("tracked"));
    const auto sc = rep["scenario"].toObject();
    QCOMPARE(sc["format"].toString(), QStringLiteral("smc-workbench-scenario"));
    QCOMPARE(sc["controller"].toString(), QStringLiteral("hosm"));
    QVERIFY(sc["description"].toString().contains("paper"));  // the preset's, resolved
    const auto metrics = rep["metrics"].toObject();
    QSet<QString> expected_keys;
    for (const auto& f : smc::model::kMetricFields) expected_keys.insert(f.key);
    const auto keys = metrics.keys();
    QCOMPARE(QSet<QString>(keys.begin(), keys.end()), expected_keys);

    // samples.csv: every column "name [unit]", one row per output tick over [0, T_run).
    const Csv csv = read_csv(out + "/samples.csv");
    QVERIFY(
        csv.header.join(',').startsWith("t [s],theta_ref [rad],theta [rad],omega_ref [rad/s],omega [rad/s],"
                                        "theta_err [rad],omega_err [rad/s],i_qse_ref [A]"));
    static const QRegularExpression with_unit(R"(^\S+ \[[^\]]+\]$)");
    for (const auto& h : csv.header) QVERIFY2(with_unit.match(h).hasMatch(), qPrintable(h));
    const auto drive = sc["drive"].toObject(), sim = sc["sim"].toObject();
    const double f_out_Hz = drive["f_current_Hz"].toDouble() / drive["position_divider"].toDouble() /
                            sim["output_divider"].toDouble();
    QCOMPARE(f_out_Hz, 5000.0);  // the paper scenario's 5 kHz position loop
    const double T_run_s = sim["duration_s"].toDouble();
    const auto n = static_cast<qsizetype>(std::lround(T_run_s * f_out_Hz));
    QCOMPARE(csv.rows.size(), n);  // t = 0, 1/f, ..., T_run - 1/f: the run's end state is not a sample
    QCOMPARE(static_cast<qsizetype>(rep["outcome"].toObject()["samples"].toInt()), n);
    const int t = csv.column("t [s]");
    for (qsizetype k = 0; k < csv.rows.size(); ++k)
      QVERIFY2(std::abs(csv.rows[k][t] - static_cast<double>(k) / f_out_Hz) < 1e-9,
               qPrintable(QString::number(k)));
    for (const auto& row : csv.rows) QCOMPARE(row.size(), csv.header.size());

    // The report's max |theta_err| is the CSV's, to the CSV's 9 significant digits.
    const double from_csv = max_abs_theta_err_over_positive_time(csv);
    const double reported = metrics["theta_err_max_rad"].toDouble();
    QVERIFY(reported > 0.0);
    QVERIFY2(std::abs(from_csv - reported) <= csv_rounding(reported),
             qPrintable(QString("%1 vs %2").arg(from_csv, 0, 'g', 17).arg(reported, 0, 'g', 17)));
    // Errors are measured minus reference (eq. 9).
    const int th = csv.column("theta [rad]"), ref = csv.column("theta_ref [rad]"),
              e = csv.column("theta_err [rad]");
    for (const auto& row : csv.rows)
      QVERIFY(std::abs(row[e] - (row[th] - row[ref])) <=
              csv_rounding(row[e]) + csv_rounding(row[th]) + csv_rounding(row[ref]) + 1e-15);
  }

  void ppiErrorIsPeakSpeedOverKPP() {
    QTemporaryDir dir;
    const auto r = run({"run", preset("paper.json"), "--controller", "ppi", "--out", dir.path()});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("(ppi, nominal)"), qPrintable(r.out));  // names what ran
    const auto rep = read_json(dir.filePath("run.json"));
    const auto sc = rep["scenario"].toObject();
    QCOMPARE(sc["controller"].toString(), QStringLiteral("ppi"));
    // Without speed feed-forward the position loop lags by omega*/KPP: at the peak speed of the
    // cosine reference, A 2 pi / T, the error is omega_pk / KPP (the paper's 0.12 rad).
    const double A = sc["reference"].toObject()["cos_A_rad"].toDouble();
    const double T = sc["reference"].toObject()["cos_T_s"].toDouble();
    const double KPP = sc["gains"].toObject()["ppi_KPP_per_s"].toDouble();
    QCOMPARE(A, 2.5);
    QCOMPARE(T, 1.3);
    QCOMPARE(KPP, 100.0);
    const double expected = A * 2.0 * std::numbers::pi / T / KPP;
    const double got = rep["metrics"].toObject()["theta_err_max_rad"].toDouble();
    QVERIFY2(std::abs(got - expected) <= 0.1 * expected,
             qPrintable(QString("%1 vs %2").arg(got).arg(expected)));
  }

  void badGainIsRefused() {
    QTemporaryDir dir;
    const QString out = dir.filePath("w");
    const auto r = run({"run", preset("paper.json"), "--set", "gains.hosm_W=-1", "--out", out});
    QVERIFY(r.code != 0);
    QVERIFY2(r.err.contains("gains.hosm_W") && r.err.contains("(0, 10000]"), qPrintable(r.err));
    QVERIFY(!QFile::exists(out + "/run.json"));
  }

  void fullLoadIsReportedAsLost() {
    // The premise: rated torque needs T0/Kt of torque current, Kt = 1.5 p Lm^2/Lr i*_dse (spec 4),
    // more than the 9 A the switching gains (and the HOSM scale) can give.
    const double Kt = 1.5 * 2 * 0.063 * 0.063 / 0.068 * 8.8;
    QVERIFY(14.96 / Kt > 9.0);

    QTemporaryDir dir;
    const QString out = dir.filePath("full");
    const auto r = run(
        {"run", preset("paper.json"), "--condition", "dcload", "--set", "load.T0_N_m=14.96", "--out", out});
    QCOMPARE(r.code, 4);
    QVERIFY2(r.err.contains("tracking lost"), qPrintable(r.err));
    QVERIFY2(r.out.contains("TRACKING LOST"), qPrintable(r.out));  // the summary does not read as a success
    const auto rep = read_json(out + "/run.json");
    QCOMPARE(rep["outcome"].toObject()["end"].toString(), QStringLiteral("completed"));
    QVERIFY(rep["verdict"].toString().startsWith("tracking lost"));
    QCOMPARE(rep["scenario"].toObject()["load"].toObject()["T0_N_m"].toDouble(), 14.96);
    QVERIFY(rep["metrics"].toObject()["theta_err_max_rad"].toDouble() > 0.5);
    QVERIFY(QFile::exists(out + "/samples.csv"));  // the evidence is kept

    // The preset says the same; the default 25 % DC load is held.
    const auto p = run({"run", preset("paper-dcload-full.json"), "--out", dir.filePath("preset")});
    QCOMPARE(p.code, 4);
    QVERIFY(p.err.contains("tracking lost"));
    const auto ok = run({"run", preset("paper-dcload.json"), "--out", dir.filePath("quarter")});
    QVERIFY2(ok.code == 0, qPrintable(ok.err));
    QCOMPARE(read_json(dir.filePath("quarter/run.json"))["verdict"].toString(), QStringLiteral("tracked"));
  }

  void corruptScenarioFileIsRefused() {
    QTemporaryDir dir;
    QFile paper(preset("paper-inertia.json"));
    QVERIFY(paper.open(QIODevice::ReadOnly));
    const QByteArray whole = paper.readAll();
    const QString cut = dir.filePath("cut.json");
    {
      QFile f(cut);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(whole.left(whole.lastIndexOf(',') + 1));  // truncated after a member
    }
    const auto r = run({"run", cut, "--out", dir.filePath("o")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(cut) && r.err.contains("not valid JSON") && r.err.contains("end of input"),
             qPrintable(r.err));
    QVERIFY(!QFile::exists(dir.filePath("o/run.json")));

    const QString bad = dir.filePath("bad.json");
    {
      QFile f(bad);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(R"({"format": "smc-workbench-scenario", "version": 2, "plant": {"J_kg_m2": -0.06}})");
    }
    const auto b = run({"run", bad, "--out", dir.filePath("o")});
    QCOMPARE(b.code, 2);
    QVERIFY2(b.err.contains("plant.J_kg_m2"), qPrintable(b.err));

    const auto m = run({"run", dir.filePath("missing.json"), "--out", dir.filePath("o")});
    QCOMPARE(m.code, 2);
    QVERIFY2(m.err.contains("cannot open"), qPrintable(m.err));
  }

  void compareCsvIsTheMatrix() {
    const auto r = run({"compare", "--format", "csv"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const auto lines = r.out.trimmed().split('\n');
    QCOMPARE(lines.size(), 1 + 4 * 3);
    const auto header = lines[0].split(',');
    QCOMPARE(header.front(), QStringLiteral("controller"));
    QCOMPARE(header[1], QStringLiteral("condition"));
    QCOMPARE(header.back(), QStringLiteral("verdict"));
    QSet<QString> pairs;
    for (qsizetype k = 1; k < lines.size(); ++k) {
      const auto f = lines[k].split(',');
      QCOMPARE(f.size(), header.size());
      pairs.insert(f[0] + "/" + f[1]);
      QVERIFY2(f.back() == "tracked", qPrintable(lines[k]));
    }
    QSet<QString> expected;
    for (const char* c : {"hosm", "sgn", "slotine", "ppi"})
      for (const char* cond : {"nominal", "inertia", "dcload"}) expected.insert(QString(c) + "/" + cond);
    QCOMPARE(pairs, expected);
  }

  void checkGainsFollowsEquation8() {
    // Entered bounds: W > Phi/Gamma_m and lambda^2 >= 4 Phi Gamma_M (W + Phi) / (Gamma_m^3 (W - Phi)).
    const double Phi = 1.0, Gm = 1.0, GM = 1.2, W = 8.0;  // W: the paper's default
    const double lambda_min = std::sqrt(4 * Phi * GM * (W + Phi) / (Gm * Gm * Gm * (W - Phi)));
    const QStringList bounds{"--Phi", "1", "--Gamma-m", "1", "--Gamma-M", "1.2"};
    const auto above = run(
        QStringList{"check-gains", "--set", QString("gains.hosm_lambda=%1").arg(1.02 * lambda_min)} + bounds);
    QVERIFY2(above.code == 0, qPrintable(above.err));
    QVERIFY2(above.out.contains("eq. 8 is satisfied"), qPrintable(above.out));
    const auto below = run(
        QStringList{"check-gains", "--set", QString("gains.hosm_lambda=%1").arg(0.98 * lambda_min)} + bounds);
    QVERIFY2(below.out.contains("eq. 8 is NOT satisfied"), qPrintable(below.out));
    const auto w_low = run({"check-gains", "--Phi", "10", "--Gamma-m", "1"});  // W = 8 < Phi/Gamma_m = 10
    QVERIFY2(
        w_low.out.contains("W = 8") && w_low.out.contains("FAILS") && w_low.out.contains("NOT satisfied"),
        qPrintable(w_low.out));

    // Model bounds: the verdict on W agrees with the bounds it prints.
    const auto est = run({"check-gains", preset("paper.json")});
    QVERIFY2(est.code == 0, qPrintable(est.err));
    static const QRegularExpression bounds_line(R"(Phi = (\S+), Gamma_m = (\S+), Gamma_M)");
    static const QRegularExpression w_line(R"(W = (\S+)\s+(holds|FAILS)\s+\(W > Phi/Gamma_m = (\S+)\))");
    auto b = bounds_line.globalMatch(est.out);
    auto w = w_line.globalMatch(est.out);
    int reports = 0;
    while (b.hasNext() && w.hasNext()) {
      const auto bm = b.next(), wm = w.next();
      const double ratio = bm.captured(1).toDouble() / bm.captured(2).toDouble();
      const double printed = wm.captured(3).toDouble();
      QVERIFY2(std::abs(printed - ratio) <= 1e-3 * ratio, qPrintable(est.out));
      QCOMPARE(wm.captured(2) == "holds", wm.captured(1).toDouble() > printed);
      ++reports;
    }
    QCOMPARE(reports, 2);  // without and with the Coulomb/static term
    QCOMPARE(static_cast<int>(est.out.count("eq. 8 is")), 2);
  }

  void benchPrintsFigures() {
    // Three modes, --runs 3: the default mode 3 runs, the two RK4 modes one each (at least 1, runs / 5).
    // Each line's figures agree with each other: real-time factor = simulated s / median wall s, to
    // the printed rounding (the factor to a unit, the time to 1 us; a loaded machine may print 0x).
    const auto r = run({"bench", "paper", "--runs", "3"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    static const QRegularExpression line_re(
        R"(^paper run, [^:]+: (\d+) runs, median ([0-9.]+) ms wall per ([0-9.e+-]+) s run, (\d+)x real time \(first run ([0-9.]+) ms\)$)",
        QRegularExpression::MultilineOption);
    auto it = line_re.globalMatch(r.out);
    QList<int> runs;
    while (it.hasNext()) {
      const auto m = it.next();
      runs << m.captured(1).toInt();
      const double ms = m.captured(2).toDouble(), sim_s = m.captured(3).toDouble();
      const double speed_up = m.captured(4).toDouble(), first_ms = m.captured(5).toDouble();
      QVERIFY2(ms > 0 && std::isfinite(ms) && first_ms > 0 && std::isfinite(first_ms),
               qPrintable(m.captured(0)));
      QCOMPARE(sim_s, 2.0);  // the paper run
      QVERIFY2(real_time_factor_consistent(speed_up, sim_s, ms, 0.0005), qPrintable(m.captured(0)));
    }
    QCOMPARE(runs, (QList<int>{3, 1, 1}));
    static const QRegularExpression err_re(
        R"(max \|theta\(default\) - theta\(RK4 1 us\)\| = ([0-9.e+-]+) rad; )"
        R"(PWM mode differs from the average model by ([0-9.e+-]+) rad)");
    const auto e = err_re.match(r.out);
    QVERIFY2(e.hasMatch(), qPrintable(r.out));
    // The same figure as test_closed_loop's defaultIntegrationMatchesRk4At1us (README "Performance").
    const double err_rad = e.captured(1).toDouble(), pwm_rad = e.captured(2).toDouble();
    QVERIFY2(err_rad > 0 && err_rad < 1e-5, qPrintable(e.captured(0)));
    QVERIFY2(pwm_rad > err_rad && std::isfinite(pwm_rad), qPrintable(e.captured(0)));
  }

  void benchDolPrintsConsistentFigures() {
    const auto r = run({"bench", "dol", "--runs", "3", "--duration", "0.05", "--step-us", "10"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    static const QRegularExpression re(
        R"(^dol ([0-9.e+-]+) s simulated, RK4 h = ([0-9.e+-]+) us, (\d+) runs: median ([0-9.]+) ms wall )"
        R"(\(min ([0-9.]+), max ([0-9.]+)\), (\d+)x real time, ([0-9.]+) ns per step)");
    const auto m = re.match(r.out);
    QVERIFY2(m.hasMatch(), qPrintable(r.out));
    QCOMPARE(m.captured(1).toDouble(), 0.05);
    QCOMPARE(m.captured(2).toDouble(), 10.0);
    QCOMPARE(m.captured(3).toInt(), 3);
    const double median_ms = m.captured(4).toDouble(), min_ms = m.captured(5).toDouble();
    const double max_ms = m.captured(6).toDouble(), speed_up = m.captured(7).toDouble();
    const double ns_per_step = m.captured(8).toDouble();
    QVERIFY2(min_ms > 0 && min_ms <= median_ms && median_ms <= max_ms && std::isfinite(max_ms),
             qPrintable(m.captured(0)));
    // 0.05 s / 10 us = 5000 steps; all figures to their printed rounding.
    const double steps = 5000;
    QVERIFY2(std::abs(ns_per_step * steps / (median_ms * 1e6) - 1.0) <=
                 0.05 / ns_per_step + 0.005 / median_ms + 1e-9,
             qPrintable(m.captured(0)));
    QVERIFY2(real_time_factor_consistent(speed_up, 0.05, median_ms, 0.005), qPrintable(m.captured(0)));
  }
};

QTEST_GUILESS_MAIN(TestSmcSimRun)
#include "test_smc_sim_run.moc"
