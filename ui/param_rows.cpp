#include "ui/param_rows.h"

#include <QLocale>
#include <QStringList>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace smc::ui {

std::vector<ParamRow> pick(const std::vector<ParamRow>& rows, std::initializer_list<const char*> keys) {
  std::vector<ParamRow> out;
  for (const char* k : keys)
    for (const auto& r : rows)
      if (std::strcmp(r.spec->key, k) == 0) out.push_back(r);
  return out;
}

bool reference_field_applies(const char* key, control::ReferenceKind kind) {
  using K = control::ReferenceKind;
  auto starts = [key](const char* p) { return std::strncmp(key, p, std::strlen(p)) == 0; };
  switch (kind) {
    case K::cos1:
    case K::smooth:
      return starts("cos_");
    case K::step:
      return starts("step_");
    case K::trapezoid:
      return starts("trap_");
    case K::sinusoid:
      return starts("sin_");
    case K::table:
      return false;
  }
  return false;
}

QString pretty_symbol(const char* symbol) {
  static const std::pair<const char*, const char*> greek[] = {
      {"lambda", "&lambda;"}, {"omega", "&omega;"}, {"theta", "&theta;"}, {"delta", "&delta;"},
      {"beta", "&beta;"},     {"rho", "&rho;"},     {"phi", "&phi;"},     {"psi", "&psi;"}};
  QString s = QString::fromUtf8(symbol);
  QString sub;
  const auto us = s.indexOf('_');
  if (us > 0) {
    sub = s.mid(us + 1);
    s = s.left(us);
  }
  for (const auto& [word, entity] : greek) s.replace(QString::fromLatin1(word), QString::fromLatin1(entity));
  if (s.startsWith("KP") || s.startsWith("KI")) {  // KPP -> K_PP, as printed in the paper
    sub = s.mid(1);
    s = s.left(1);
  }
  return sub.isEmpty() ? s : s + "<sub>" + sub + "</sub>";
}

QString param_tooltip(const control::ParamSpec& spec) {
  char range[96];
  control::format_range(spec, range, sizeof range);
  return QStringLiteral("%1\nRange %2. Key %3.")
      .arg(QString::fromUtf8(spec.help), QString::fromUtf8(range), QString::fromUtf8(spec.key));
}

double parse_value(const QString& text) {
  const QString t = text.trimmed();
  if (t.compare("inf", Qt::CaseInsensitive) == 0) return std::numeric_limits<double>::infinity();
  if (t.compare("-inf", Qt::CaseInsensitive) == 0) return -std::numeric_limits<double>::infinity();
  bool ok = false;
  const double v = QLocale::c().toDouble(t, &ok);
  if (!ok && std::isinf(v)) return v;  // a number, beyond double: the range check names it
  return ok ? v : std::numeric_limits<double>::quiet_NaN();
}

QString decimal_comma_hint(const QString& text) {
  const QString t = text.trimmed();
  if (!t.contains(',') || t.count(',') > 1 || t.contains('.')) return {};
  QString point = t;
  point.replace(',', '.');
  if (std::isnan(parse_value(point))) return {};
  return QStringLiteral("use a point as the decimal separator: %1").arg(point);
}

namespace {

// "0: first meaning; 1: second meaning" in the help: every value of the range, in order.
std::vector<ParamChoice> help_choices(const control::ParamSpec& spec) {
  if (!spec.integer || !std::isfinite(spec.min_value) || !std::isfinite(spec.max_value) ||
      spec.max_value - spec.min_value > 8 || !spec.min_inclusive || !spec.max_inclusive)
    return {};
  std::vector<ParamChoice> out;
  // "0: first meaning; 1: second meaning" - in any order; each value of the range exactly once.
  for (const QString& part : QString::fromUtf8(spec.help).split(';')) {
    const QString p = part.trimmed();
    const auto colon = p.indexOf(':');
    if (colon <= 0) return {};
    bool ok = false;
    const int v = p.left(colon).toInt(&ok);
    if (!ok) return {};
    out.push_back({v, p.mid(colon + 1).trimmed()});
  }
  std::sort(out.begin(), out.end(),
            [](const ParamChoice& a, const ParamChoice& b) { return a.value < b.value; });
  const int lo = static_cast<int>(spec.min_value), hi = static_cast<int>(spec.max_value);
  if (static_cast<int>(out.size()) != hi - lo + 1) return {};
  for (int k = 0; k < static_cast<int>(out.size()); ++k)
    if (out[static_cast<std::size_t>(k)].value != lo + k) return {};
  return out;
}

}  // namespace

std::vector<ParamChoice> param_choices(const control::ParamSpec& spec) {
  std::vector<ParamChoice> words = help_choices(spec);
  if (spec.names == nullptr) return words;
  // An enumeration: its names, each with the help's words for it where the help has them.
  std::vector<ParamChoice> out;
  for (std::size_t i = 0; i < spec.names->count; ++i) {
    QString text = QString::fromUtf8(spec.names->names[i]);
    if (words.size() == spec.names->count) text += QStringLiteral(" - ") + words[i].text;
    out.push_back({static_cast<int>(i), text});
  }
  return out;
}

QString format_value(double v) {
  if (std::isinf(v)) return v > 0 ? QStringLiteral("inf") : QStringLiteral("-inf");
  return QString::number(v, 'g', QLocale::FloatingPointShortest);
}

}  // namespace smc::ui
