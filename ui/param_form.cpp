#include "ui/param_form.h"

#include <QGridLayout>
#include <QLabel>
#include <QLineEdit>
#include <QSlider>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "model/param_table.h"

namespace smc::ui {

ParamForm::ParamForm(std::vector<ParamRow> rows, QWidget* parent, bool sliders) : QWidget(parent) {
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(0, 0, 0, 0);
  grid->setVerticalSpacing(2);
  int r = 0;
  for (auto& row : rows) {
    Item it{row, new QLabel(pretty_symbol(row.spec->symbol), this), new QLineEdit(this),
            new QLabel(QString::fromUtf8(row.spec->unit), this)};
    const QString tip = param_tooltip(*row.spec);
    it.symbol->setTextFormat(Qt::RichText);
    it.symbol->setToolTip(tip);
    it.edit->setToolTip(tip);
    it.unit->setToolTip(tip);
    it.edit->setObjectName(QString::fromUtf8(row.spec->key));
    it.edit->setAccessibleName(QString::fromUtf8(row.spec->key));
    it.symbol->setBuddy(it.edit);
    grid->addWidget(it.symbol, r, 0);
    grid->addWidget(it.edit, r, 1);
    grid->addWidget(it.unit, r, 2);
    if (sliders && !row.spec->integer) {
      it.slider = new QSlider(Qt::Horizontal, this);
      it.slider->setObjectName(QString::fromUtf8(row.spec->key) + "_slider");
      it.slider->setRange(0, kSliderSteps);
      it.slider->setPageStep(kSliderSteps / 20);
      it.slider->setMinimumWidth(70);
      it.slider->setToolTip(tr("Drag to change %1 (logarithmic, two decades around the value; the span re-centres "
                               "when you let go)").arg(QString::fromUtf8(row.spec->key)));
      grid->addWidget(it.slider, r, 3);
    }
    ++r;
    items_.push_back(it);
  }
  grid->setColumnStretch(1, 1);
  grid->setColumnStretch(3, 1);
  for (std::size_t k = 0; k < items_.size(); ++k) {
    connect(items_[k].edit, &QLineEdit::textChanged, this, [this, k] {
      refresh_style(items_[k]);
      // Typed (not dragged): the slider follows, its span re-centred on the new value.
      if (!from_slider_) sync_slider(items_[k], true);
      emit edited();
    });
    if (auto* sl = items_[k].slider) {
      connect(sl, &QSlider::valueChanged, this, [this, k](int pos) { on_slider(k, pos); });
      connect(sl, &QSlider::sliderReleased, this, [this, k] { sync_slider(items_[k], true); });
    }
  }
}

ParamForm::Span ParamForm::slider_span(const control::ParamSpec& spec, double v) {
  // The closest values inside the range (exclusive ends nudged in by a relative 1e-9).
  const double lo_ok = spec.min_inclusive ? spec.min_value : spec.min_value + 1e-9 * std::max(1.0, std::abs(spec.min_value));
  const double hi_ok = spec.max_inclusive ? spec.max_value : spec.max_value - 1e-9 * std::max(1.0, std::abs(spec.max_value));
  if (std::isfinite(v) && v > 0 && std::isfinite(lo_ok) && lo_ok >= 0) {
    const double lo = std::max(v / 10.0, lo_ok > 0 ? lo_ok : v / 10.0);
    const double hi = std::min(v * 10.0, hi_ok);
    if (hi > lo && lo > 0) return {lo, hi, true};
  }
  const double c = std::isfinite(v) ? v : 0.0;
  const double half = std::max(1.0, std::abs(c));
  double lo = std::isfinite(lo_ok) ? std::max(lo_ok, c - half) : c - half;
  double hi = std::isfinite(hi_ok) ? std::min(hi_ok, c + half) : c + half;
  if (!(hi > lo)) hi = lo + 1.0;
  return {lo, hi, false};
}

double ParamForm::slider_value(const Span& s, int pos) {
  const double u = std::clamp(static_cast<double>(pos) / kSliderSteps, 0.0, 1.0);
  double v = s.log ? s.lo * std::pow(s.hi / s.lo, u) : s.lo + u * (s.hi - s.lo);
  v = QString::number(v, 'g', 4).toDouble();  // 4 significant digits: values one would type
  return std::clamp(v, s.lo, s.hi);
}

int ParamForm::slider_position(const Span& s, double v) {
  if (!std::isfinite(v)) return 0;
  const double u = s.log ? (v > 0 ? std::log(v / s.lo) / std::log(s.hi / s.lo) : 0.0) : (v - s.lo) / (s.hi - s.lo);
  return static_cast<int>(std::lround(std::clamp(u, 0.0, 1.0) * kSliderSteps));
}

void ParamForm::sync_slider(Item& it, bool recentre) {
  if (!it.slider) return;
  const double v = parse_value(it.edit->text());
  const bool ok = control::check_param(*it.row.spec, v) == control::ParamCheck::ok && std::isfinite(v);
  it.slider->setEnabled(ok);
  if (!ok) return;
  if (recentre) it.span = slider_span(*it.row.spec, v);
  const QSignalBlocker block(it.slider);
  it.slider->setValue(slider_position(it.span, v));
}

void ParamForm::on_slider(std::size_t k, int pos) {
  Item& it = items_[k];
  const double v = slider_value(it.span, pos);
  if (parse_value(it.edit->text()) == v) return;
  from_slider_ = true;  // the text change must not move the slider or re-centre its span
  it.edit->setText(format_value(v));  // -> textChanged: validated, applied, edited()
  from_slider_ = false;
}

void ParamForm::load(const model::Scenario& s) {
  for (auto& it : items_) {
    const QSignalBlocker block(it.edit);
    it.edit->setText(format_value(it.row.get(s)));
    refresh_style(it);
    sync_slider(it, true);
  }
}

void ParamForm::apply(model::Scenario& s) const {
  for (const auto& it : items_)
    if (it.shown && check(it).isEmpty()) it.row.set(s, parse_value(it.edit->text()));
}

void ParamForm::filter(const std::function<bool(const char*)>& shown) {
  for (auto& it : items_) {
    it.shown = shown(it.row.spec->key);
    it.symbol->setVisible(it.shown);
    it.edit->setVisible(it.shown);
    it.unit->setVisible(it.shown);
    if (it.slider) it.slider->setVisible(it.shown);
  }
}

QStringList ParamForm::errors() const {
  QStringList out;
  for (const auto& it : items_)
    if (it.shown)
      if (QString e = check(it); !e.isEmpty()) out << e;
  return out;
}

QLineEdit* ParamForm::field(const char* key) const {
  for (const auto& it : items_)
    if (std::strcmp(it.row.spec->key, key) == 0) return it.edit;
  return nullptr;
}

QSlider* ParamForm::slider(const char* key) const {
  for (const auto& it : items_)
    if (std::strcmp(it.row.spec->key, key) == 0) return it.slider;
  return nullptr;
}

QString ParamForm::check(const Item& it) const {
  const QString text = it.edit->text();
  const double v = parse_value(text);
  const auto c = control::check_param(*it.row.spec, v);
  if (c == control::ParamCheck::ok) return {};
  if (c == control::ParamCheck::not_a_number) {
    char range[96];
    control::format_range(*it.row.spec, range, sizeof range);
    return QStringLiteral("%1 (%2): '%3' is not a number; allowed range %4")
        .arg(QString::fromUtf8(it.row.spec->key), QString::fromUtf8(it.row.spec->symbol), text,
             QString::fromUtf8(range));
  }
  return QString::fromStdString(model::param_error_message(*it.row.spec, v, c));
}

void ParamForm::refresh_style(Item& it) {
  const QString e = check(it);
  it.edit->setStyleSheet(e.isEmpty() ? QString() : QStringLiteral("QLineEdit { background: #ffd6d6; }"));
  it.edit->setToolTip(e.isEmpty() ? param_tooltip(*it.row.spec) : e + "\n\n" + param_tooltip(*it.row.spec));
}

}  // namespace smc::ui
