#include "ui/display_units.h"

#include <qcustomplot.h>

#include <numbers>

namespace smc::ui {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRpmPerRadPerS = 60.0 / (2.0 * std::numbers::pi);

// Ticks at round values of the shown quantity: the range is scaled, ticked by the plain ticker, and
// the tick positions scaled back to the stored values; the labels are those of the shown values.
class ScaledTicker : public QCPAxisTicker {
 public:
  explicit ScaledTicker(double factor) : factor_(factor) {}
  void generate(const QCPRange& range, const QLocale& locale, QChar formatChar, int precision,
                QVector<double>& ticks, QVector<double>* subTicks, QVector<QString>* tickLabels) override {
    QCPRange shown(range.lower * factor_, range.upper * factor_);
    shown.normalize();
    QCPAxisTicker::generate(shown, locale, formatChar, precision, ticks, subTicks, tickLabels);
    for (double& t : ticks) t /= factor_;
    if (subTicks)
      for (double& t : *subTicks) t /= factor_;
  }

 private:
  double factor_;
};

}  // namespace

QString DisplayUnits::unit(QStringView si_unit) const {
  if (degrees && si_unit == u"rad") return QStringLiteral("deg");
  if (rpm && si_unit == u"rad/s") return QStringLiteral("rpm");
  if (rpm && si_unit == u"rad/s^2") return QStringLiteral("rpm/s");
  return si_unit.toString();
}

double DisplayUnits::factor(QStringView si_unit) const {
  if (degrees && si_unit == u"rad") return kDegPerRad;
  if (rpm && (si_unit == u"rad/s" || si_unit == u"rad/s^2")) return kRpmPerRadPerS;
  return 1.0;
}

QStringView label_unit(const QString& label) {
  const qsizetype close = label.lastIndexOf(u']');
  const qsizetype open = close < 0 ? -1 : label.lastIndexOf(u'[', close);
  if (open < 0) return {};
  return QStringView(label).mid(open + 1, close - open - 1);
}

QString DisplayUnits::label(const QString& text) const {
  const QStringView u = label_unit(text);
  if (u.isNull()) return text;
  const qsizetype at = u.data() - text.data();
  QString out = text;
  out.replace(at, u.size(), unit(u));
  return out;
}

double DisplayUnits::label_factor(const QString& text) const {
  const QStringView u = label_unit(text);
  return u.isNull() ? 1.0 : factor(u);
}

void set_axis_display(QCPAxis* axis, const QString& label, double factor) {
  axis->setLabel(label);
  if (factor == 1.0)
    axis->setTicker(QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
  else
    axis->setTicker(QSharedPointer<QCPAxisTicker>(new ScaledTicker(factor)));
}

}  // namespace smc::ui
