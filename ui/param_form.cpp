#include "ui/param_form.h"

#include <QGridLayout>
#include <QLabel>
#include <QLineEdit>
#include <cstring>

#include "model/param_table.h"

namespace smc::ui {

ParamForm::ParamForm(std::vector<ParamRow> rows, QWidget* parent) : QWidget(parent) {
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
    ++r;
    items_.push_back(it);
  }
  grid->setColumnStretch(1, 1);
  for (std::size_t k = 0; k < items_.size(); ++k)
    connect(items_[k].edit, &QLineEdit::textChanged, this, [this, k] {
      refresh_style(items_[k]);
      emit edited();
    });
}

void ParamForm::load(const model::Scenario& s) {
  for (auto& it : items_) {
    const QSignalBlocker block(it.edit);
    it.edit->setText(format_value(it.row.get(s)));
    refresh_style(it);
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
