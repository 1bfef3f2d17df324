// The plots' display series (ui/decimation.h): a long run's graphs stay bounded in points and keep
// each bucket's true minimum and maximum (an envelope of a chattering signal); a short run's graphs
// hold exactly its samples.
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "model/sample.h"
#include "ui/decimation.h"
#include "ui/stacked_plot.h"

using smc::model::Sample;
using smc::ui::MinMaxSeries;
using smc::ui::StackedPlot;

namespace {

/// Chattering around a slow sine: alternating sign, pseudo-random amplitude, and rare spikes, so
/// that each bucket's extremes are at varied positions.
double chatter(std::size_t i) {
  std::uint32_t h = static_cast<std::uint32_t>(i) * 2654435761u;
  h ^= h >> 15;
  const double a = 0.05 + 0.1 * static_cast<double>(h % 1000) / 1000.0;
  const double spike = h % 9973 == 0 ? 5.0 : 0.0;
  return std::sin(1e-4 * static_cast<double>(i)) + ((i % 2) ? a : -a) + spike;
}

std::vector<Sample> samples(std::size_t n, std::size_t from = 0) {
  std::vector<Sample> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i].t_s = 2e-4 * static_cast<double>(from + i);
    out[i].s_rad_per_s = chatter(from + i);
    out[i].theta_err_rad = -chatter(from + i);
  }
  return out;
}

std::vector<smc::ui::PanelDef> panels() {
  return {{"s", {{"s", &Sample::s_rad_per_s}}}, {"e", {{"e", &Sample::theta_err_rad}}}};
}

}  // namespace

class TestDecimation : public QObject {
  Q_OBJECT
 private slots:
  void longRunGraphsAreBounded();
  void envelopeHoldsEachBucketsMinAndMax();
  void shortRunGraphsAreExact();
};

void TestDecimation::longRunGraphsAreBounded() {
  // 600 s at 5 kHz would be 3e6; 1e6 samples streamed in 250-sample batches (a live run's frames).
  StackedPlot plot(panels());
  plot.add_run(1, "long", Qt::black);
  const std::size_t n = 1000000, batch = 250;
  for (std::size_t i = 0; i < n; i += batch) plot.append(1, samples(batch, i));
  for (int k = 0; k < plot.panel_count(); ++k) {
    QCPGraph* g = plot.graphs(1, k).front();
    QVERIFY2(static_cast<std::size_t>(g->dataCount()) <= MinMaxSeries::kMaxPoints,
             qPrintable(QString::number(g->dataCount())));
    QVERIFY(g->dataCount() >= static_cast<int>(MinMaxSeries::kMaxPoints / 4));  // not thinned away
    // First and last samples stay: the trace spans the run.
    QCOMPARE(g->data()->constBegin()->key, 0.0);
    QCOMPARE((g->data()->constEnd() - 1)->key, 2e-4 * static_cast<double>(n - 1));
  }
  // The spikes (+5) survive in the envelope.
  bool found = false;
  const QCPRange r = plot.graphs(1, 0).front()->getValueRange(found);
  QVERIFY(found);
  QVERIFY(r.upper > 5.0);
}

void TestDecimation::envelopeHoldsEachBucketsMinAndMax() {
  // A small bound so that buckets merge several times; batches of odd sizes cross bucket edges.
  QCustomPlot plot;
  QCPGraph* g = plot.addGraph();
  const std::size_t bound = 1000;
  MinMaxSeries series(g, bound);
  const std::size_t n = 123457;
  std::vector<double> t(n), v(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 2e-4 * static_cast<double>(i);
    v[i] = chatter(i);
  }
  for (std::size_t i = 0; i < n;) {
    const std::size_t m = std::min<std::size_t>(1 + (i * 7) % 777, n - i);
    series.append(QVector<double>(t.begin() + static_cast<std::ptrdiff_t>(i),
                                  t.begin() + static_cast<std::ptrdiff_t>(i + m)),
                  QVector<double>(v.begin() + static_cast<std::ptrdiff_t>(i),
                                  v.begin() + static_cast<std::ptrdiff_t>(i + m)));
    i += m;
    QVERIFY2(static_cast<std::size_t>(g->dataCount()) <= bound, qPrintable(QString::number(i)));
  }
  QCOMPARE(series.samples(), n);
  const std::size_t b = series.samples_per_bucket();
  QVERIFY(b > 1);
  // Every point is a sample; sample 0 is the first point, then buckets of b samples from sample 1.
  std::vector<QCPGraphData> pts(g->data()->constBegin(), g->data()->constEnd());
  QCOMPARE(pts.front().key, t[0]);
  QCOMPARE(pts.back().key, t[n - 1]);
  for (const auto& p : pts) {
    const auto i = static_cast<std::size_t>(std::llround(p.key / 2e-4));
    QCOMPARE(p.value, v[i]);
  }
  std::size_t checked = 0;
  for (std::size_t first = 1; first < n; first += b) {
    const std::size_t last = std::min(first + b, n) - 1;
    const double lo = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(first),
                                        v.begin() + static_cast<std::ptrdiff_t>(last + 1));
    const double hi = *std::max_element(v.begin() + static_cast<std::ptrdiff_t>(first),
                                        v.begin() + static_cast<std::ptrdiff_t>(last + 1));
    double shown_lo = INFINITY, shown_hi = -INFINITY;
    for (const auto& p : pts)
      if (p.key >= t[first] - 1e-9 && p.key <= t[last] + 1e-9) {
        shown_lo = std::min(shown_lo, p.value);
        shown_hi = std::max(shown_hi, p.value);
      }
    QCOMPARE(shown_lo, lo);
    QCOMPARE(shown_hi, hi);
    ++checked;
  }
  QVERIFY(checked > bound / 4);
}

void TestDecimation::shortRunGraphsAreExact() {
  // The paper's 2 s run: 10 000 samples, every one a point, unchanged.
  StackedPlot plot(panels());
  plot.add_run(1, "paper", Qt::black);
  const auto s = samples(10000);
  for (std::size_t i = 0; i < s.size(); i += 500)
    plot.append(1, std::vector<Sample>(s.begin() + static_cast<std::ptrdiff_t>(i),
                                       s.begin() + static_cast<std::ptrdiff_t>(i + 500)));
  QCPGraph* g = plot.graphs(1, 0).front();
  QCOMPARE(g->dataCount(), 10000);
  auto it = g->data()->constBegin();
  for (std::size_t i = 0; i < s.size(); ++i, ++it) {
    QCOMPARE(it->key, s[i].t_s);
    QCOMPARE(it->value, s[i].s_rad_per_s);
  }
  // At the bound itself it is still exact; one more sample and it is an envelope within the bound.
  QCustomPlot qp;
  QCPGraph* h = qp.addGraph();
  MinMaxSeries series(h, 100);
  QVector<double> t, v;
  for (int i = 0; i < 100; ++i) t << i, v << chatter(static_cast<std::size_t>(i));
  series.append(t, v);
  QCOMPARE(h->dataCount(), 100);
  QCOMPARE(series.samples_per_bucket(), std::size_t{1});
  series.append({100.0}, {chatter(100)});
  QVERIFY(h->dataCount() <= 100);
  QVERIFY(series.samples_per_bucket() > 1);
  QCOMPARE((h->data()->constEnd() - 1)->key, 100.0);
}

QTEST_MAIN(TestDecimation)
#include "test_decimation.moc"
