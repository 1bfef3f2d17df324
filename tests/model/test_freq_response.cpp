// The frequency-response excitation (control/excitation.h) and its estimate (model/freq_response.h):
// the PRBS registers are maximal length, the drive adds d to i*_qse, the scenario carries excite.*;
// known discrete linear loops read back their gain within 0.5 dB, their phase within 5 deg over the
// coherent band, the bandwidth and the phase margin's frequency within one bin.
#include <QTest>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "control/drive.h"
#include "control/excitation.h"
#include "model/closed_loop.h"
#include "model/freq_response.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

using namespace smc;
using cd = std::complex<double>;

namespace {

constexpr double kTpos = 2e-4;  // the paper drive's position-tick period (5 kHz)

control::ExciteParams chirp(double f0, double f1) {
  control::ExciteParams p;
  p.signal = static_cast<control::real_t>(control::ExciteSignal::chirp);
  p.amplitude_A = 1.0;
  p.start_s = 0.05;
  p.sweep_s = 1.6;
  p.f0_Hz = f0;
  p.f1_Hz = f1;
  return p;
}

control::ExciteParams prbs(int order, int bit_ticks) {
  control::ExciteParams p;
  p.signal = static_cast<control::real_t>(control::ExciteSignal::prbs);
  p.amplitude_A = 1.0;
  p.start_s = 0.05;
  p.sweep_s = 1.6;
  p.prbs_order = order;
  p.prbs_bit_ticks = bit_ticks;
  return p;
}

std::vector<double> times(double span_s) {
  std::vector<double> t;
  for (long k = 0; static_cast<double>(k) * kTpos < span_s; ++k) t.push_back(static_cast<double>(k) * kTpos);
  return t;
}

// H(z) = (1 - a) z^-1 / (1 - a z^-1) at f: a first-order lag with one sample of delay.
cd lag(double a, double f) {
  const cd z1 = std::polar(1.0, -2 * std::numbers::pi * f * kTpos);
  return (1 - a) * z1 / (1.0 - a * z1);
}

// The f at which |lag| = 1/sqrt 2 (bisection; |lag| falls monotonically up to fs/2).
double lag_bandwidth(double a) {
  double lo = 1, hi = 0.5 / kTpos;
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (lo + hi);
    (std::abs(lag(a, m)) > 1 / std::sqrt(2.0) ? lo : hi) = m;
  }
  return lo;
}

// check_L false: T alone (a PRBS's line spectrum, every 1/period, leaks into the bins between its lines
// by about a degree: enough for L = T / (1 - T) near the crossover, not for T).
void check_points(const model::FreqResponse& r, const std::vector<cd>& want_T, const std::vector<cd>& want_L,
                  bool check_L = true) {
  std::size_t used = 0;
  for (std::size_t k = 0; k < r.f_Hz.size(); ++k) {
    if (!r.coherent[k]) continue;
    ++used;
    const QByteArray text = QStringLiteral("f = %1 Hz").arg(r.f_Hz[k]).toUtf8();
    const char* msg = text.constData();
    QVERIFY2(std::abs(model::gain_dB(r.T[k]) - model::gain_dB(want_T[k])) < 0.5, msg);
    QVERIFY2(std::abs(std::remainder(model::phase_deg(r.T[k]) - model::phase_deg(want_T[k]), 360.0)) < 5.0,
             msg);
    // L from T (current: T / (1 - T)) or S (speed: 1 / S - 1) where |L| is large magnifies their
    // error |L| times: L is checked where |L| < 10 dB, around the crossover the margins are read at.
    if (!check_L || std::abs(want_L[k]) > 3.2) continue;
    QVERIFY2(std::abs(model::gain_dB(r.L[k]) - model::gain_dB(want_L[k])) < 0.5, msg);
    QVERIFY2(std::abs(std::remainder(model::phase_deg(r.L[k]) - model::phase_deg(want_L[k]), 360.0)) < 5.0,
             msg);
  }
  QVERIFY2(used > r.f_Hz.size() / 4, qPrintable(QStringLiteral("%1 coherent points").arg(used)));
}

}  // namespace

class TestFreqResponse : public QObject {
  Q_OBJECT
 private slots:
  void prbsRegistersAreMaximalLength() {
    for (int n = control::kPrbsMinOrder; n <= control::kPrbsMaxOrder; ++n) {
      const std::uint32_t mask = control::prbs_mask(n), start = (1u << n) - 1u;
      std::uint32_t s = start;
      std::uint64_t period = 0;
      do {
        const std::uint32_t lsb = s & 1u;
        s >>= 1;
        if (lsb) s ^= mask;
        ++period;
      } while (s != start && period <= (1u << n));
      QCOMPARE(period, (std::uint64_t{1} << n) - 1);
    }
  }

  void excitationIsZeroOutsideItsSpanAndBoundedInside() {
    for (const auto& p : {chirp(5, 2000), prbs(10, 1)}) {
      const auto t = times(2.0);
      const auto d = model::excitation_series(p, kTpos, t);
      for (std::size_t k = 0; k < t.size(); ++k) {
        const bool active = t[k] >= 0.05 - 1e-9 && t[k] < 1.65 - 1e-9;
        if (!active) QCOMPARE(d[k], 0.0);
        QVERIFY(std::abs(d[k]) <= 1.0 + 1e-12);
      }
    }
    // The PRBS is +-A and balanced over a period (2^n - 1 bits: one more +A than -A).
    const auto p = prbs(6, 1);
    std::vector<double> t;
    for (int k = 0; k < 63; ++k) t.push_back(0.05 + k * kTpos);
    double sum = 0;
    for (double v : model::excitation_series(p, kTpos, t)) {
      QVERIFY(std::abs(std::abs(v) - 1.0) < 1e-12);
      sum += v;
    }
    QCOMPARE(sum, 1.0);
    QVERIFY(*control::check_excite(chirp(50, 10), control::real_t(kTpos)) != '\0');   // f1 <= f0
    QVERIFY(*control::check_excite(chirp(5, 2600), control::real_t(kTpos)) != '\0');  // above Nyquist
    QCOMPARE(*control::check_excite(chirp(5, 2000), control::real_t(kTpos)), '\0');
  }

  void driveAddsTheExcitationToTheCurrentCommand() {
    // The simulated paper run with a chirp: i*_qse differs from the same run without it by d exactly
    // (until the position loop reacts: the first position tick of the excitation).
    model::Scenario s = model::paper_scenario();
    s.sim.duration_s = 0.2;
    s.excite = chirp(5, 2000);
    const auto excited = [&](bool on) {
      model::Scenario c = s;
      if (!on) c.excite.signal = 0;
      model::ClosedLoop loop(c);
      model::RecorderSink rec;
      loop.run(rec);
      return rec.samples;
    };
    const auto with = excited(true), without = excited(false);
    QCOMPARE(with.size(), without.size());
    std::vector<double> t;
    for (const auto& x : with) t.push_back(x.t_s);
    const auto d = model::excitation_series(s.excite, kTpos, t);
    std::size_t first = 0;
    while (first < d.size() && d[first] == 0.0) ++first;
    QVERIFY(first > 0 && first < d.size());
    QVERIFY(std::abs(with[first].i_qse_ref_A - without[first].i_qse_ref_A - d[first]) < 1e-9);
    QVERIFY(std::abs(with[first - 1].i_qse_ref_A - without[first - 1].i_qse_ref_A) < 1e-12);
  }

  void scenarioCarriesTheGroupOnlyWhenOn() {
    model::Scenario s = model::paper_scenario();
    QVERIFY(model::scenario_to_json(s).find("\"excite\"") == std::string::npos);
    QVERIFY(!model::apply_scenario_override(s, "excite.signal=prbs"));
    QVERIFY(!model::apply_scenario_override(s, "excite.prbs_order=7"));
    const std::string text = model::scenario_to_json(s);
    QVERIFY(text.find("\"excite\"") != std::string::npos);
    auto back = model::scenario_from_json(text);
    QVERIFY(std::holds_alternative<model::Scenario>(back));
    QCOMPARE(std::get<model::Scenario>(back).excite.prbs_order, control::real_t(7));
    const auto e = model::apply_scenario_override(s, "excite.prbs_order=40");
    QVERIFY(e && e->find("excite.prbs_order") != std::string::npos);
    QVERIFY(!model::apply_scenario_override(s, "excite.f0_Hz=100"));
    QVERIFY(!model::apply_scenario_override(s, "excite.f1_Hz=50"));
    QVERIFY(model::validate_scenario(s).empty());                                       // PRBS: f0/f1 unused
    const auto chirp_error = model::apply_scenario_override(s, "excite.signal=chirp");  // f1 below f0
    QVERIFY(chirp_error && chirp_error->find("excite.f1_Hz") != std::string::npos);
  }

  void currentLoopOfAKnownLagReadsBack_data() {
    QTest::addColumn<int>("signal");
    QTest::newRow("chirp") << 1;
    QTest::newRow("prbs") << 2;
  }
  void currentLoopOfAKnownLagReadsBack() {
    // i*_qse = u + d with u an unrelated slow command (the position loop), i_qse = lag(i*_qse).
    QFETCH(int, signal);
    const auto p = signal == 1 ? chirp(5, 2000) : prbs(10, 1);
    const double a = 0.7;
    const auto t = times(2.0);
    const auto d = model::excitation_series(p, kTpos, t);
    std::vector<double> r(t.size()), y(t.size(), 0.0), w(t.size(), 0.0);
    for (std::size_t k = 0; k < t.size(); ++k)
      r[k] = d[k] + 0.4 * std::sin(2 * std::numbers::pi * 1.3 * t[k]);
    for (std::size_t k = 1; k < t.size(); ++k) y[k] = a * y[k - 1] + (1 - a) * r[k - 1];
    const auto fr = model::analyse_loop(control::ExciteLoop::current, t, r, y, w, p, kTpos, {});
    QVERIFY2(fr.error.empty(), fr.error.c_str());
    std::vector<cd> T, L;
    for (double f : fr.f_Hz) {
      T.push_back(lag(a, f));
      L.push_back(T.back() / (1.0 - T.back()));
    }
    check_points(fr, T, L, signal == 1);
    QVERIFY(fr.bandwidth.found);
    QVERIFY2(std::abs(fr.bandwidth.f_Hz - lag_bandwidth(a)) < fr.resolution_Hz,
             qPrintable(QStringLiteral("%1 vs %2 Hz").arg(fr.bandwidth.f_Hz).arg(lag_bandwidth(a))));
    // L = (1 - a) / (e^{j theta} - 1): |L| = 1 at sin(theta / 2) = (1 - a) / 2, PM = 90 - theta/2 [deg].
    const double theta = 2 * std::asin((1 - a) / 2);
    QVERIFY(fr.phase_margin.found);
    QVERIFY(std::abs(fr.phase_margin.f_Hz - theta / (2 * std::numbers::pi * kTpos)) < fr.resolution_Hz);
    QVERIFY(std::abs(fr.phase_margin.value - (90 - theta * 90 / std::numbers::pi)) < 5);
    QVERIFY(!fr.gain_margin.found);  // the phase reaches -180 deg only at fs/2
  }

  void speedLoopBrokenAtTheInjectionReadsBack() {
    // u[n] = u[n-1] - k r[n-1], r = u + d: L = -u/r = k z^-1 / (1 - z^-1); omega = lag(r).
    const auto p = chirp(5, 2000);
    const double k = 0.3, a = 0.9;
    const auto t = times(2.0);
    const auto d = model::excitation_series(p, kTpos, t);
    std::vector<double> r(t.size()), w(t.size(), 0.0), i(t.size(), 0.0);
    double u = 0;
    for (std::size_t n = 0; n < t.size(); ++n) {
      if (n > 0) u -= k * r[n - 1];
      r[n] = u + d[n];
      if (n > 0) w[n] = a * w[n - 1] + (1 - a) * r[n - 1];
    }
    const auto fr = model::analyse_loop(control::ExciteLoop::speed, t, r, i, w, p, kTpos, {});
    QVERIFY2(fr.error.empty(), fr.error.c_str());
    std::vector<cd> T, L;
    for (double f : fr.f_Hz) {
      const cd z1 = std::polar(1.0, -2 * std::numbers::pi * f * kTpos);
      L.push_back(k * z1 / (1.0 - z1));
      T.push_back(L.back() / (1.0 + L.back()));
    }
    check_points(fr, T, L);
    for (std::size_t n = 0; n < fr.f_Hz.size(); ++n)
      if (fr.coherent[n])
        QVERIFY2(std::abs(model::gain_dB(fr.G[n]) - model::gain_dB(lag(a, fr.f_Hz[n]))) < 0.5,
                 qPrintable(QStringLiteral("f = %1 Hz: %2 dB").arg(fr.f_Hz[n]).arg(model::gain_dB(fr.G[n]))));
    const double theta = 2 * std::asin(k / 2);
    QVERIFY(fr.phase_margin.found);
    QVERIFY(std::abs(fr.phase_margin.f_Hz - theta / (2 * std::numbers::pi * kTpos)) < fr.resolution_Hz);
    QVERIFY(std::abs(fr.phase_margin.value - (90 - theta * 90 / std::numbers::pi)) < 5);
  }

  void lowCoherenceIsFlagged() {
    // Noise on the output, much larger than the response above 1 kHz: those points are flagged.
    const auto p = chirp(5, 2000);
    const auto t = times(2.0);
    const auto d = model::excitation_series(p, kTpos, t);
    std::vector<double> y(t.size(), 0.0), w(t.size(), 0.0);
    std::uint32_t seed = 12345;
    for (std::size_t k = 1; k < t.size(); ++k) {
      seed = seed * 1664525u + 1013904223u;
      y[k] = 0.95 * y[k - 1] + 0.05 * d[k - 1] + 0.5 * (static_cast<double>(seed >> 8) / 16777216.0 - 0.5);
    }
    const auto fr = model::analyse_loop(control::ExciteLoop::current, t, d, y, w, p, kTpos, {});
    QVERIFY(fr.error.empty());
    std::size_t flagged_high = 0, high = 0;
    for (std::size_t k = 0; k < fr.f_Hz.size(); ++k)
      if (fr.f_Hz[k] > 1000) {
        ++high;
        flagged_high += fr.coherent[k] ? 0 : 1;
        QVERIFY(!fr.coherent[k] || fr.coherence[k] >= 0.8);
      }
    QVERIFY(flagged_high > high / 2);
  }

  void noExcitationIsAnError() {
    const auto t = times(1.0);
    const std::vector<double> z(t.size(), 0.0);
    const auto fr = model::analyse_loop(control::ExciteLoop::current, t, z, z, z, {}, kTpos, {});
    QVERIFY(!fr.error.empty());
  }
};

QTEST_APPLESS_MAIN(TestFreqResponse)
#include "test_freq_response.moc"
