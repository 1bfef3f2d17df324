#include "ui/param_form.h"

#include <QComboBox>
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
    const QString key = QString::fromUtf8(row.spec->key);
    Item it;
    it.row = row;
    it.symbol = new QLabel(pretty_symbol(row.spec->symbol), this);
    it.unit = new QLabel(QString::fromUtf8(row.spec->unit), this);
    QWidget* editor = nullptr;
    if (const auto choices = param_choices(*row.spec); !choices.empty()) {
      it.combo = new QComboBox(this);
      // The dock stays narrow: the long meanings are elided in the box, whole in the list and tooltip.
      it.combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
      it.combo->setMinimumContentsLength(14);
      for (const auto& c : choices) {
        it.combo->addItem(QStringLiteral("%1: %2").arg(c.value).arg(c.text), c.value);
        it.combo->setItemData(it.combo->count() - 1, c.text, Qt::ToolTipRole);
      }
      editor = it.combo;
    } else {
      it.edit = new QLineEdit(this);
      editor = it.edit;
    }
    const QString tip = param_tooltip(*row.spec);
    it.symbol->setTextFormat(Qt::RichText);
    it.symbol->setToolTip(tip);
    editor->setToolTip(tip);
    it.unit->setToolTip(tip);
    editor->setObjectName(key);
    editor->setAccessibleName(key);
    it.symbol->setBuddy(editor);
    it.message = new QLabel(this);
    it.message->setObjectName(key + "_message");
    it.message->setWordWrap(true);
    it.message->setStyleSheet("color: #b00000;");
    it.message->setVisible(false);
    grid->addWidget(it.symbol, r, 0);
    grid->addWidget(editor, r, 1);
    grid->addWidget(it.unit, r, 2);
    if (sliders && !row.spec->integer) {
      it.slider = new QSlider(Qt::Horizontal, this);
      it.slider->setObjectName(key + "_slider");
      it.slider->setRange(0, kSliderSteps);
      it.slider->setPageStep(kSliderSteps / 20);
      it.slider->setTickPosition(QSlider::TicksBelow);
      it.slider->setTickInterval(kSliderSteps / 2);  // the centre tick: the table's default
      it.slider->setMinimumWidth(90);
      it.span = slider_span(*row.spec, row.spec->default_value);
      grid->addWidget(it.slider, r, 3);
    }
    grid->addWidget(it.message, r + 1, 0, 1, 4);
    r += 2;
    items_.push_back(it);
  }
  grid->setColumnStretch(1, 1);
  grid->setColumnStretch(3, 1);
  for (std::size_t k = 0; k < items_.size(); ++k) {
    if (auto* e = items_[k].edit) {
      connect(e, &QLineEdit::textChanged, this, [this, k] {
        refresh_style(items_[k]);
        if (!from_slider_) sync_slider(items_[k]);  // typed: the knob follows
        emit edited();
      });
      connect(e, &QLineEdit::editingFinished, this, [this, k] { commit(items_[k]); });
    }
    if (auto* c = items_[k].combo)
      connect(c, &QComboBox::currentIndexChanged, this, [this, k] {
        refresh_style(items_[k]);
        emit edited();
        commit(items_[k]);
      });
    if (auto* sl = items_[k].slider)
      connect(sl, &QSlider::valueChanged, this, [this, k](int pos) { on_slider(k, pos); });
  }
}

ParamForm::Span ParamForm::slider_span(const control::ParamSpec& spec, double c) {
  // The closest values inside the range (exclusive ends nudged in by a relative 1e-9).
  const double lo_ok =
      spec.min_inclusive ? spec.min_value : spec.min_value + 1e-9 * std::max(1.0, std::abs(spec.min_value));
  const double hi_ok =
      spec.max_inclusive ? spec.max_value : spec.max_value - 1e-9 * std::max(1.0, std::abs(spec.max_value));
  if (std::isfinite(c) && c > 0 && std::isfinite(lo_ok) && lo_ok >= 0) {
    const double lo = std::max(c / kSliderRatio, lo_ok > 0 ? lo_ok : c / kSliderRatio);
    const double hi = std::min(c * kSliderRatio, hi_ok);
    if (hi > lo && lo > 0) return {lo, hi, true};
  }
  const double m = std::isfinite(c) ? c : 0.0;
  const double half = std::max(1.0, std::abs(m));
  double lo = std::isfinite(lo_ok) ? std::max(lo_ok, m - half) : m - half;
  double hi = std::isfinite(hi_ok) ? std::min(hi_ok, m + half) : m + half;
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
  const double u =
      s.log ? (v > 0 ? std::log(v / s.lo) / std::log(s.hi / s.lo) : 0.0) : (v - s.lo) / (s.hi - s.lo);
  return static_cast<int>(std::lround(std::clamp(u, 0.0, 1.0) * kSliderSteps));
}

QString ParamForm::text_of(const Item& it) const {
  if (it.combo)
    return it.combo->currentIndex() < 0 ? QString() : format_value(it.combo->currentData().toDouble());
  return it.edit->text();
}

void ParamForm::sync_slider(Item& it) {
  if (!it.slider) return;
  const double v = parse_value(text_of(it));
  const bool ok = control::check_param(*it.row.spec, v) == control::ParamCheck::ok && std::isfinite(v);
  it.slider->setEnabled(ok);
  if (!ok) return;
  // The span stays put (around the default) while the value is inside it; a value outside it
  // moves the span to centre on that value, and the knob goes to the middle.
  const Span def = slider_span(*it.row.spec, it.row.spec->default_value);
  const bool in_def = v >= def.lo && v <= def.hi;
  if (in_def)
    it.span = def;
  else if (v < it.span.lo || v > it.span.hi)
    it.span = slider_span(*it.row.spec, v);
  it.slider->setToolTip(tr("Drag to change %1 between %2 and %3 %4 (%5; the centre tick is %6)")
                            .arg(QString::fromUtf8(it.row.spec->key), format_value(it.span.lo),
                                 format_value(it.span.hi), QString::fromUtf8(it.row.spec->unit),
                                 it.span.log ? tr("logarithmic") : tr("linear"),
                                 it.span.log ? format_value(std::sqrt(it.span.lo * it.span.hi))
                                             : format_value((it.span.lo + it.span.hi) / 2)));
  const QSignalBlocker block(it.slider);
  it.slider->setValue(slider_position(it.span, v));
}

void ParamForm::on_slider(std::size_t k, int pos) {
  Item& it = items_[k];
  const double v = slider_value(it.span, pos);
  if (parse_value(it.edit->text()) == v) return;
  from_slider_ = true;                // the text change must not move the slider or its span
  it.edit->setText(format_value(v));  // -> textChanged: validated, applied, edited()
  from_slider_ = false;
  commit(it);
}

void ParamForm::commit(Item& it) {
  const QString t = text_of(it);
  if (t == it.committed_text) return;  // focus left an unchanged field
  it.committed_text = t;
  emit committed();
}

void ParamForm::load(const model::Scenario& s) {
  for (auto& it : items_) {
    const double v = it.row.get(s);
    if (it.combo) {
      const QSignalBlocker block(it.combo);
      it.combo->setCurrentIndex(it.combo->findData(static_cast<int>(v)));
    } else {
      const QSignalBlocker block(it.edit);
      it.edit->setText(format_value(v));
    }
    it.committed_text = text_of(it);
    refresh_style(it);
    sync_slider(it);
  }
}

void ParamForm::apply(model::Scenario& s) const {
  for (const auto& it : items_)
    if (it.shown && check(it).isEmpty()) it.row.set(s, parse_value(text_of(it)));
}

void ParamForm::filter(const std::function<bool(const char*)>& shown) {
  for (auto& it : items_) {
    it.shown = shown(it.row.spec->key);
    it.symbol->setVisible(it.shown);
    if (it.edit) it.edit->setVisible(it.shown);
    if (it.combo) it.combo->setVisible(it.shown);
    it.unit->setVisible(it.shown);
    if (it.slider) it.slider->setVisible(it.shown);
    refresh_style(it);
  }
}

QStringList ParamForm::errors() const {
  QStringList out;
  for (const auto& it : items_)
    if (it.shown)
      if (QString e = check(it); !e.isEmpty()) out << e;
  return out;
}

const ParamForm::Item* ParamForm::find(const char* key) const {
  for (const auto& it : items_)
    if (std::strcmp(it.row.spec->key, key) == 0) return &it;
  return nullptr;
}

QLineEdit* ParamForm::field(const char* key) const {
  return find(key) ? find(key)->edit : nullptr;
}
QComboBox* ParamForm::choice(const char* key) const {
  return find(key) ? find(key)->combo : nullptr;
}
QSlider* ParamForm::slider(const char* key) const {
  return find(key) ? find(key)->slider : nullptr;
}
QLabel* ParamForm::message(const char* key) const {
  return find(key) ? find(key)->message : nullptr;
}

QString ParamForm::check(const Item& it) const {
  const QString text = text_of(it);
  const double v = parse_value(text);
  const auto c = control::check_param(*it.row.spec, v);
  if (c == control::ParamCheck::ok) return {};
  if (c == control::ParamCheck::not_a_number) {
    char range[96];
    control::format_range(*it.row.spec, range, sizeof range);
    const QString hint = decimal_comma_hint(text);
    return QStringLiteral("%1 (%2): '%3' %4; allowed range %5")
        .arg(QString::fromUtf8(it.row.spec->key), QString::fromUtf8(it.row.spec->symbol), text,
             hint.isEmpty() ? tr("is not a number") : tr("is refused: %1").arg(hint),
             QString::fromUtf8(range));
  }
  return QString::fromStdString(model::param_error_message(*it.row.spec, v, c));
}

void ParamForm::refresh_style(Item& it) {
  const QString e = it.shown ? check(it) : QString();
  QWidget* editor = it.edit ? static_cast<QWidget*>(it.edit) : it.combo;
  editor->setStyleSheet(e.isEmpty() ? QString() : QStringLiteral("background: #ffd6d6;"));
  editor->setToolTip(e.isEmpty() ? param_tooltip(*it.row.spec) : e + "\n\n" + param_tooltip(*it.row.spec));
  it.message->setText(e);
  it.message->setVisible(!e.isEmpty());
}

}  // namespace smc::ui
