// The workbench's screenshot after "Run all controllers": every run's traces drawn, each in its own
// distinct colour (headless; the same test runs on Xvfb as test_ui_workbench_screenshot_xvfb).
#include <QAction>
#include <QSignalSpy>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <vector>

#include "ui/cursors.h"
#include "ui/main_window.h"
#include "ui/plot_panels.h"
#include "ui/stacked_plot.h"

using smc::ui::MainWindow;

namespace {

// Hue difference on the colour circle [deg].
double hue_distance_deg(const QColor& a, const QColor& b) {
  const double d = std::abs(a.hsvHueF() - b.hsvHueF()) * 360.0;
  return std::min(d, 360.0 - d);
}

// Pixels of img with the hue of c (within 6 degrees), at least faintly coloured (a line in c
// antialiased into the white or grey background keeps its hue, only its saturation drops), outside
// the columns in skip_x (the cursor lines, drawn in hues of their own).
int pixels_of_hue(const QImage& img, const QColor& c, const std::vector<int>& skip_x) {
  int n = 0;
  for (int x = 0; x < img.width(); ++x) {
    if (std::any_of(skip_x.begin(), skip_x.end(), [x](int s) { return std::abs(x - s) <= 2; })) continue;
    for (int y = 0; y < img.height(); ++y) {
      const QColor p = QColor::fromRgb(img.pixel(x, y));
      if (p.hsvSaturationF() >= 0.2 && hue_distance_deg(p, c) <= 6.0) ++n;
    }
  }
  return n;
}

}  // namespace

class TestWorkbenchScreenshot : public QObject {
  Q_OBJECT
 private slots:
  void screenshotShowsEveryRunInItsColour() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    w.runAllAction()->trigger();
    QSignalSpy idle(&w, &MainWindow::idle);
    QTRY_VERIFY_WITH_TIMEOUT(!idle.isEmpty(), 60000);
    QCOMPARE(w.runs()->runs().size(), std::size_t{4});
    std::vector<int> ids;
    std::vector<QColor> colours;
    for (const auto& r : w.runs()->runs()) {
      ids.push_back(r->id);
      colours.push_back(r->colour);
    }
    // Distinct colours: hues at least 20 degrees apart, saturated enough to tell them (and a trace
    // blended into the white background keeps its hue).
    for (std::size_t i = 0; i < colours.size(); ++i) {
      QVERIFY2(colours[i].hsvSaturationF() > 0.5, qPrintable(colours[i].name()));
      for (std::size_t j = i + 1; j < colours.size(); ++j)
        QVERIFY2(hue_distance_deg(colours[i], colours[j]) >= 20,
                 qPrintable(colours[i].name() + " vs " + colours[j].name()));
    }
    // The main figure's part of the screenshot, with the runs in `shown` visible; the columns of
    // its cursor lines (their place moves with the axes' labels).
    auto* fig = w.plots()->main_figure();
    const auto* cursors = w.findChild<smc::ui::CursorPanel*>();
    QVERIFY(cursors);
    std::vector<int> cursor_x;
    const auto figure_pixels = [&](const std::vector<bool>& shown) {
      for (std::size_t j = 0; j < ids.size(); ++j) w.runs()->set_visible(ids[j], shown[j]);
      const QImage img = w.screenshot().convertToFormat(QImage::Format_RGB32);
      cursor_x.clear();
      for (int k = 0; k < fig->panel_count(); ++k)
        for (const double t : {cursors->t_a(), cursors->t_b()})
          cursor_x.push_back(
              static_cast<int>(std::lround(fig->panel(k)->axis(QCPAxis::atBottom)->coordToPixel(t))));
      return img.copy(QRect(fig->mapTo(&w, QPoint(0, 0)), fig->size()));
    };
    // A trace along the time axis leaves at least a pixel of its hue per column of the figure in
    // some panel; a legend entry or a stray pixel is a small fraction of that.
    const int drawn = fig->width() / 2, stray = fig->width() / 10;
    const QImage empty = figure_pixels(std::vector<bool>(ids.size(), false));
    for (const auto& c : colours)
      QVERIFY2(pixels_of_hue(empty, c, cursor_x) < stray, qPrintable("no run shown, " + c.name()));
    for (std::size_t i = 0; i < ids.size(); ++i) {
      std::vector<bool> only(ids.size(), false);
      only[i] = true;
      const QImage img = figure_pixels(only);
      for (std::size_t j = 0; j < ids.size(); ++j) {
        const int n = pixels_of_hue(img, colours[j], cursor_x);
        const QString what = QString("run %1 shown, %2: %3 pixels").arg(i).arg(colours[j].name()).arg(n);
        if (j == i)
          qInfo("%s (at least %d; other runs' colours fewer than %d)", qPrintable(what), drawn, stray);
        QVERIFY2(j == i ? n >= drawn : n < stray, qPrintable(what));
      }
    }
  }
};

QTEST_MAIN(TestWorkbenchScreenshot)
#include "test_workbench_screenshot.moc"
