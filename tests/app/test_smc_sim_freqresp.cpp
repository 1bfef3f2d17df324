// `smc-sim freqresp` as a user runs it (issue 13): on a synthetic samples CSV through a known
// first-order lag (bandwidth within one bin of the lag's), on the paper scenario simulated and on
// a run's samples; the files it writes, its summary line, bandwidth and margins equal to what
// model/freq_response computes in-process on the same data (analyse_loop: the CLI's path for
// samples; analyse_samples: the GUI dock's path for a run); bad input refused with exit code 2 and a
// message naming the option.
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "control/excitation.h"
#include "model/freq_response.h"
#include "model/runner.h"
#include "model/scenario_io.h"
#include "model/sinks.h"
#include "run_smc_sim.h"

using namespace smc;

namespace {

// The paper scenario with the overrides `smc-sim freqresp paper --set ...` applies.
model::Scenario paper_with(const std::vector<std::string>& sets) {
  model::Scenario s = model::paper_scenario();
  for (const auto& kv : sets)
    if (auto err = model::apply_scenario_override(s, kv)) qFatal("%s", err->c_str());
  return s;
}

// The lag H(z) = (1 - a) z^-1 / (1 - a z^-1) at f (sampling period T_s).
double lag_gain(double a, double f, double T_s) {
  const std::complex<double> z1 = std::polar(1.0, -2 * std::numbers::pi * f * T_s);
  return std::abs((1 - a) * z1 / (1.0 - a * z1));
}

// Where |lag| = 1/sqrt 2 (bisection; |lag| falls monotonically up to fs/2).
double lag_bandwidth_Hz(double a, double T_s) {
  double lo = 1, hi = 0.5 / T_s;
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (lo + hi);
    (lag_gain(a, m, T_s) > 1 / std::sqrt(2.0) ? lo : hi) = m;
  }
  return lo;
}

struct Synthetic {
  std::vector<double> t, r, y, omega;
};

// i*_qse = d (the paper's chirp at the position ticks), i_qse = the lag of it, omega = 0; written with
// 17 digits, so the test's doubles are the file's.
Synthetic write_lag_csv(const QString& path, const model::Scenario& s, double a, double duration_s) {
  Synthetic x;
  const double T_pos = model::position_period_s(s);
  for (long k = 0; static_cast<double>(k) * T_pos < duration_s; ++k)
    x.t.push_back(static_cast<double>(k) * T_pos);
  x.r = model::excitation_series(s.excite, T_pos, x.t);
  double state = 0;
  QFile out(path);
  if (!out.open(QIODevice::WriteOnly)) qFatal("cannot write %s", qPrintable(path));
  out.write("t [s],i_qse_ref [A],i_qse [A],omega [rad/s]\n");
  for (std::size_t k = 0; k < x.t.size(); ++k) {
    x.y.push_back(state);  // one sample of delay
    x.omega.push_back(0.0);
    state = a * state + (1 - a) * x.r[k];
    out.write(QByteArray::number(x.t[k], 'g', 17) + ',' + QByteArray::number(x.r[k], 'g', 17) + ',' +
              QByteArray::number(x.y[k], 'g', 17) + ",0\n");
  }
  return x;
}

QJsonObject read_json(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(f.readAll()).object();
}

// freqresp.json's bandwidth and margins equal r's (the same doubles: nlohmann writes them round-trip).
void check_json_equals(const QJsonObject& j, const model::FreqResponse& r) {
  QCOMPARE(j["format"].toString(), QStringLiteral("smc-sim freqresp"));
  QCOMPARE(j["summary"].toString().toStdString(), model::freq_response_summary(r));
  QCOMPARE(j["bandwidth_Hz"].isNull(), !r.bandwidth.found);
  if (r.bandwidth.found) QCOMPARE(j["bandwidth_Hz"].toDouble(), r.bandwidth.f_Hz);
  const QJsonValue gm = j["gain_margin"], pm = j["phase_margin"];
  QCOMPARE(gm.isNull(), !r.gain_margin.found);
  QCOMPARE(pm.isNull(), !r.phase_margin.found);
  if (r.gain_margin.found) {
    QCOMPARE(gm["f_Hz"].toDouble(), r.gain_margin.f_Hz);
    QCOMPARE(gm["value_dB"].toDouble(), r.gain_margin.value);
  }
  if (r.phase_margin.found) {
    QCOMPARE(pm["f_Hz"].toDouble(), r.phase_margin.f_Hz);
    QCOMPARE(pm["value_deg"].toDouble(), r.phase_margin.value);
  }
  QCOMPARE(j["resolution_Hz"].toDouble(), r.resolution_Hz);
  QCOMPARE(static_cast<std::size_t>(j["segments"].toInt()), r.segments);
}

// freqresp.csv: its header, one row per bin of r, its frequencies r's.
void check_csv(const QString& path, const model::FreqResponse& r) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::ReadOnly));
  QVERIFY(f.readLine().startsWith("f [Hz],T gain [dB],T phase [deg],L gain [dB],L phase [deg],coherence"));
  std::size_t rows = 0;
  while (!f.atEnd()) {
    const auto cells = f.readLine().trimmed().split(',');
    QVERIFY(rows < r.f_Hz.size());
    QVERIFY(std::abs(cells[0].toDouble() - r.f_Hz[rows]) <= 1e-6 * r.f_Hz[rows]);
    ++rows;
  }
  QCOMPARE(rows, r.f_Hz.size());
}

}  // namespace

class TestSmcSimFreqresp : public QObject {
  Q_OBJECT
 private slots:
  void knownLagFromASamplesCsv() {
    // No run.json beside the file: the paper scenario's excitation with --set; the current loop T is the
    // lag (i*_qse = d: no position controller), so the bandwidth is the lag's within one bin.
    QTemporaryDir dir;
    const double a = 0.8;
    const std::vector<std::string> sets = {"excite.signal=chirp"};
    const model::Scenario s = paper_with(sets);
    const Synthetic x = write_lag_csv(dir.filePath("lag.csv"), s, a, 1.8);
    const QString out = dir.filePath("fr");
    const auto run = run_smc_sim({"freqresp", dir.filePath("lag.csv"), "--set", "excite.signal=chirp",
                                  "--loop", "current", "--out", out});
    QVERIFY2(run.code == 0, qPrintable(run.err));
    const auto r = model::analyse_loop(control::ExciteLoop::current, x.t, x.r, x.y, x.omega, s.excite,
                                       model::position_period_s(s), {});
    QVERIFY2(r.error.empty(), r.error.c_str());
    QCOMPARE(run.out.trimmed().toStdString(), model::freq_response_summary(r));
    check_json_equals(read_json(out + "/freqresp.json"), r);
    check_csv(out + "/freqresp.csv", r);
    QVERIFY(r.bandwidth.found);
    const double want = lag_bandwidth_Hz(a, model::position_period_s(s));
    QVERIFY2(std::abs(r.bandwidth.f_Hz - want) < r.resolution_Hz,
             qPrintable(QStringLiteral("%1 Hz, the lag's %2 Hz").arg(r.bandwidth.f_Hz).arg(want)));
  }

  void paperCurrentLoopSimulatedAndFromItsSamples() {
    // Simulated by smc-sim and in-process (the dock's analyse_samples on the run's samples): the same
    // numbers; then the run's samples.csv read back by freqresp (with its run.json): the same bandwidth
    // and margins within one bin (the CSV rounds the samples).
    QTemporaryDir dir;
    const std::vector<std::string> sets = {"excite.signal=chirp", "excite.loop=current"};
    const model::Scenario s = paper_with(sets);
    model::RecorderSink rec;
    const auto report = model::run_scenario(s, &rec);
    QVERIFY(report.outcome.end != model::RunOutcome::End::diverged);
    const auto r = model::analyse_samples(control::ExciteLoop::current, rec.samples, s.excite,
                                          model::position_period_s(s), {});
    QVERIFY2(r.error.empty(), r.error.c_str());
    QVERIFY(r.bandwidth.found && r.phase_margin.found && r.gain_margin.found);

    const QString sim_out = dir.filePath("sim");
    const auto sim = run_smc_sim({"freqresp", "paper", "--loop", "current", "--out", sim_out});
    QVERIFY2(sim.code == 0, qPrintable(sim.err));
    QCOMPARE(sim.out.trimmed().toStdString(), model::freq_response_summary(r));
    QVERIFY(sim.out.startsWith("current loop, "));
    check_json_equals(read_json(sim_out + "/freqresp.json"), r);
    check_csv(sim_out + "/freqresp.csv", r);
    const auto scenario = read_json(sim_out + "/freqresp.json")["scenario"].toObject();
    QCOMPARE(scenario["excite"].toObject()["signal"].toString(), QStringLiteral("chirp"));

    const QString run_dir = dir.filePath("run");
    const auto run = run_smc_sim({"run", "paper", "--set", "excite.signal=chirp", "--out", run_dir});
    QVERIFY2(run.code == 0, qPrintable(run.err));
    const QString fr_out = dir.filePath("fr");
    const auto fr = run_smc_sim({"freqresp", run_dir, "--out", fr_out});
    QVERIFY2(fr.code == 0, qPrintable(fr.err));
    const auto j = read_json(fr_out + "/freqresp.json");
    QCOMPARE(j["loop"].toString(), QStringLiteral("current"));
    QVERIFY2(std::abs(j["bandwidth_Hz"].toDouble() - r.bandwidth.f_Hz) < r.resolution_Hz, qPrintable(fr.out));
    QVERIFY2(std::abs(j["phase_margin"]["f_Hz"].toDouble() - r.phase_margin.f_Hz) < r.resolution_Hz,
             qPrintable(fr.out));
    QVERIFY2(std::abs(j["gain_margin"]["f_Hz"].toDouble() - r.gain_margin.f_Hz) < r.resolution_Hz,
             qPrintable(fr.out));
  }

  void badInputIsRefusedByName() {
    QTemporaryDir dir;
    const model::Scenario s = paper_with({"excite.signal=chirp"});
    write_lag_csv(dir.filePath("lag.csv"), s, 0.8, 1.8);
    const QString csv = dir.filePath("lag.csv");
    struct Case {
      QStringList args;
      const char* names;  ///< the error names this
    };
    const Case cases[] = {
        {{"--set", "excite.signal=chirp", "--window", "hanning"}, "--window"},
        {{"--set", "excite.signal=chirp", "--loop", "position"}, "--loop"},
        {{"--signal", "noise"}, "--signal"},
        {{"--set", "excite.f1_Hz=-3"}, "excite.f1_Hz"},
        {{"--set", "excite.signal=chirp", "--min-coherence", "1.5"}, "--min-coherence"},
        {{"--set", "excite.signal=chirp", "--segment", "4"}, "--segment"},
        {{"--set", "excite.signal=chirp", "--scenario", dir.filePath("missing.json")}, "missing.json"},
        {{}, "excite.signal"},  // no run.json, no --set: the paper's excitation is off
    };
    for (const auto& c : cases) {
      const auto r = run_smc_sim(QStringList{"freqresp", csv} + c.args);
      const QString what = c.args.join(' ') + ": " + r.err;
      QVERIFY2(r.code == 2, qPrintable(what));
      QVERIFY2(r.err.contains(c.names), qPrintable(what));
    }
    const auto missing = run_smc_sim({"freqresp", dir.filePath("none.csv"), "--set", "excite.signal=chirp"});
    QCOMPARE(missing.code, 2);
    QVERIFY2(missing.err.contains("none.csv"), qPrintable(missing.err));
    QVERIFY(!QFile::exists(dir.filePath("fr")));
  }
};

QTEST_GUILESS_MAIN(TestSmcSimFreqresp)
#include "test_smc_sim_freqresp.moc"
