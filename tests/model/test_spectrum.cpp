// The spectrum (model/spectrum.h): the FFT against a direct DFT, Parseval for the PSD, and a test
// sinusoid's amplitude (within 1 %) and frequency (within one bin) read back through every window,
// on and between bins, with a second, weaker tone and noise present.
#include <QTest>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "model/spectrum.h"

using namespace smc::model;

namespace {

std::vector<double> tone(std::size_t n, double fs, double a, double f, double phase, double offset = 0.0) {
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k)
    x[k] = offset + a * std::cos(2 * std::numbers::pi * f * static_cast<double>(k) / fs + phase);
  return x;
}

}  // namespace

class TestSpectrum : public QObject {
  Q_OBJECT
 private slots:
  void fftMatchesDirectDft() {
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    const std::size_t n = 64;
    std::vector<double> re(n), im(n);
    for (auto& v : re) v = g(rng);
    const auto x = re;
    fft_radix2(re, im);
    for (std::size_t k = 0; k < n; ++k) {
      std::complex<double> d{0, 0};
      for (std::size_t j = 0; j < n; ++j)
        d += x[j] *
             std::polar(1.0, -2 * std::numbers::pi * static_cast<double>(k * j) / static_cast<double>(n));
      QVERIFY(std::abs(d - std::complex<double>(re[k], im[k])) < 1e-9);
    }
  }

  void windowNamesRoundTrip() {
    for (std::size_t i = 0; i < kWindowCount; ++i) {
      const auto w = static_cast<Window>(i);
      QCOMPARE(parse_window(window_name(w)), std::optional<Window>(w));
    }
    QVERIFY(!parse_window("hanning"));
  }

  void psdIntegratesToTheVariance() {
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0.0, 2.0);
    std::vector<double> x(4000);
    for (auto& v : x) v = g(rng);
    double mean = 0, var = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(x.size());
    for (double v : x) var += (v - mean) * (v - mean);
    var /= static_cast<double>(x.size());
    // Rectangular window: Parseval holds exactly (the padded bins interpolate, their sum scales).
    const auto s = spectrum(x, 1000.0, Window::rectangular);
    double p = 0;
    for (double v : s.psd) p += v;
    p *= s.fs_Hz / static_cast<double>(s.n_fft);
    QVERIFY2(std::abs(p - var) < 1e-9 * var, qPrintable(QString("%1 vs %2").arg(p).arg(var)));
  }

  void sinusoidReadsItsAmplitudeAndFrequency_data() {
    QTest::addColumn<int>("window");
    QTest::addColumn<double>("f_Hz");
    for (std::size_t i = 0; i < kWindowCount; ++i)
      for (double f : {500.0, 123.45, 1234.56, 2499.0 / 1.3}) {
        const QByteArray tag = QByteArray(kWindowNames[i]) + " " + QByteArray::number(f);
        QTest::newRow(tag.constData()) << static_cast<int>(i) << f;
      }
  }
  void sinusoidReadsItsAmplitudeAndFrequency() {
    QFETCH(int, window);
    QFETCH(double, f_Hz);
    const double fs = 5000.0, a = 2.7;
    const std::size_t n = 5000;
    auto x = tone(n, fs, a, f_Hz, 0.3, 1.5);
    // A second tone 10x weaker far away, and noise: the peak is still the first tone's.
    const auto y = tone(n, fs, 0.27, 60.0, 1.1);
    std::mt19937 rng(11);
    std::normal_distribution<double> g(0.0, 0.05);
    for (std::size_t k = 0; k < n; ++k) x[k] += y[k] + g(rng);
    const auto w = static_cast<Window>(window);
    const auto s = spectrum(x, fs, w);
    QCOMPARE(s.resolution_Hz, fs / static_cast<double>(n));
    const auto p = dominant_peak(x, s, w, kDefaultPeakMinHz);
    QVERIFY(p.found);
    QVERIFY2(std::abs(p.f_Hz - f_Hz) < s.resolution_Hz, qPrintable(QString::number(p.f_Hz, 'g', 10)));
    QVERIFY2(std::abs(p.amplitude - a) < 0.01 * a, qPrintable(QString::number(p.amplitude, 'g', 10)));
    // Below the floor only the weaker tone is left.
    const auto low = dominant_peak(x, s, w, 0.0);
    QVERIFY(low.found);
    QVERIFY(std::abs(low.f_Hz - f_Hz) < s.resolution_Hz);  // the strong tone dominates overall too
  }

  void windowScallopingIsCorrected() {
    // Half a bin off: the Hann bins read up to 15 % low; the refined peak does not.
    const double fs = 1000.0;
    const std::size_t n = 1000;
    const auto x = tone(n, fs, 1.0, 100.5, 0.0);
    const auto s = spectrum(x, fs, Window::hann);
    const auto p = dominant_peak(x, s, Window::hann, 0.0);
    QVERIFY(std::abs(p.amplitude - 1.0) < 1e-3);
    QVERIFY(std::abs(p.f_Hz - 100.5) < 1e-3);
  }

  void nyquistAlternation() {
    // +-9 A every sample (a signum chattering at fs/2) reads 9 A at fs/2.
    std::vector<double> x(1000);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = k % 2 ? -9.0 : 9.0;
    const auto s = spectrum(x, 5000.0, Window::hann);
    const auto p = dominant_peak(x, s, Window::hann, kDefaultPeakMinHz);
    QVERIFY(p.found);
    QVERIFY(std::abs(p.f_Hz - 2500.0) < s.resolution_Hz);
    QVERIFY2(std::abs(p.amplitude - 9.0) < 0.09, qPrintable(QString::number(p.amplitude)));
  }

  void rangeSelectsTheSamples() {
    const double fs = 2000.0;
    std::vector<double> t(4000), x(4000);
    for (std::size_t k = 0; k < t.size(); ++k) {
      t[k] = static_cast<double>(k) / fs;
      // 100 Hz in the first second, 300 Hz in the second.
      x[k] = std::sin(2 * std::numbers::pi * (t[k] < 1.0 ? 100.0 : 300.0) * t[k]);
    }
    const auto first = analyse_trace(t, x, 0.0, 0.999, Window::hann);
    const auto second = analyse_trace(t, x, 1.0, 2.0, Window::hann);
    QVERIFY(std::abs(first.peak.f_Hz - 100.0) < first.spectrum.resolution_Hz);
    QVERIFY(std::abs(second.peak.f_Hz - 300.0) < second.spectrum.resolution_Hz);
    QCOMPARE(second.t_first_s, 1.0);
    QVERIFY(!analyse_trace(t, x, 5.0, 6.0, Window::hann).peak.found);  // no samples: no peak
    QVERIFY(!analyse_trace(t, x, 0.0, 0.002, Window::hann).peak.found);
  }
};

QTEST_APPLESS_MAIN(TestSpectrum)
#include "test_spectrum.moc"
