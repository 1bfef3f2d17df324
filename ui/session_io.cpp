#include "ui/session_io.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <optional>

#include "model/json_check.h"
#include "model/scenario_io.h"
#include "ui/exporter.h"

namespace smc::ui {
namespace {

constexpr const char* kFormat = "smc-workbench-session";

QJsonObject scenario_object(const model::Scenario& s) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(model::scenario_to_json(s))).object();
}

std::variant<model::Scenario, QString> scenario_from(const QJsonValue& v, const QString& where) {
  if (!v.isObject()) return where + QStringLiteral(": missing scenario");
  const QByteArray text = QJsonDocument(v.toObject()).toJson(QJsonDocument::Compact);
  auto r = model::scenario_from_json(text.toStdString());
  if (auto* e = std::get_if<std::string>(&r)) return where + ": " + QString::fromStdString(*e);
  return std::get<model::Scenario>(std::move(r));
}

QJsonObject data_object(const std::vector<model::Sample>& samples) {
  QJsonObject o;
  for (const auto& c : model::kSampleColumns) {
    QJsonArray a;
    for (const auto& s : samples) a.append(s.*(c.field));
    o.insert(QString::fromLatin1(c.name), a);
  }
  QJsonArray flags;
  for (const auto& s : samples) flags.append(static_cast<double>(s.flags));
  o.insert("flags", flags);
  return o;
}

std::variant<std::vector<model::Sample>, QString> data_from(const QJsonObject& o, const QString& where) {
  const qsizetype n = o.value("t").toArray().size();
  if (static_cast<double>(n) > model::kMaxRunSamples)
    return QStringLiteral("%1: data holds %2 samples; a run has at most %3")
        .arg(where)
        .arg(n)
        .arg(model::kMaxRunSamples);
  std::vector<model::Sample> samples(static_cast<std::size_t>(n), model::Sample{});
  auto column = [&](const char* name, auto&& set) -> QString {
    const QJsonValue v = o.value(QString::fromLatin1(name));
    if (!v.isArray() || v.toArray().size() != n)
      return QStringLiteral("%1: data column '%2' is missing or has the wrong length").arg(where, name);
    const QJsonArray a = v.toArray();
    for (qsizetype i = 0; i < n; ++i) {
      if (!a[i].isDouble()) return QStringLiteral("%1: data column '%2' holds a non-number").arg(where, name);
      set(samples[static_cast<std::size_t>(i)], a[i].toDouble());
    }
    return {};
  };
  for (const auto& c : model::kSampleColumns) {
    const auto field = c.field;
    if (QString e = column(c.name, [field](model::Sample& s, double v) { s.*field = v; }); !e.isEmpty())
      return e;
  }
  // Flags are bits of a 32-bit word: a value outside it (or a fraction) would be undefined to convert.
  bool flags_ok = true;
  if (QString e = column("flags",
                         [&flags_ok](model::Sample& s, double v) {
                           if (!(v >= 0.0 && v <= 4294967295.0 && v == std::floor(v))) {
                             flags_ok = false;
                             return;
                           }
                           s.flags = static_cast<std::uint32_t>(v);
                         });
      !e.isEmpty())
    return e;
  if (!flags_ok)
    return QStringLiteral("%1: data column 'flags' holds a value that is not an integer 0 to 4294967295")
        .arg(where);
  return samples;
}

// A member that is present must have the type the reader expects; absent members take their default.
std::optional<QString> check_type(const QJsonObject& o, const char* key, QJsonValue::Type type,
                                  const QString& where, const char* what) {
  const QJsonValue v = o.value(QLatin1String(key));
  if (v.isUndefined() || v.type() == type) return std::nullopt;
  return QStringLiteral("%1%2 must be %3").arg(where.isEmpty() ? QString() : where + ".", key, what);
}

std::optional<QString> check_run_types(const QJsonObject& o, const QString& where) {
  for (const char* k : {"name", "colour", "end"})
    if (auto e = check_type(o, k, QJsonValue::String, where, "a string")) return e;
  for (const char* k : {"visible", "baseline", "hardware"})
    if (auto e = check_type(o, k, QJsonValue::Bool, where, "true or false")) return e;
  return check_type(o, "data", QJsonValue::Object, where, "an object of columns");
}

std::optional<QString> check_view_types(const QJsonObject& v) {
  for (const char* k : {"t_lo_s", "t_hi_s", "tab", "cursor_a_s", "cursor_b_s"})
    if (auto e = check_type(v, k, QJsonValue::Double, QStringLiteral("view"), "a number")) return e;
  if (auto e = check_type(v, "frozen", QJsonValue::Bool, QStringLiteral("view"), "true or false")) return e;
  const double tab = v.value("tab").toDouble(0.0);
  if (!(tab >= 0.0 && tab <= 100.0 && tab == std::floor(tab)))
    return QStringLiteral("view.tab must be an integer 0 to 100");
  return std::nullopt;
}

}  // namespace

QByteArray session_to_json(const Session& s, bool with_data) {
  QJsonObject doc;
  doc.insert("format", kFormat);
  doc.insert("version", kSessionFormatVersion);
  doc.insert("scenario", scenario_object(s.scenario));
  QJsonArray runs;
  for (const auto& r : s.runs) {
    QJsonObject o;
    o.insert("name", r.name);
    o.insert("colour", r.colour.name());
    o.insert("visible", r.visible);
    o.insert("baseline", r.baseline);
    o.insert("scenario", scenario_object(r.scenario));
    if (r.hardware) o.insert("hardware", true);
    if (!r.end_reason.isEmpty()) o.insert("end", r.end_reason);
    if ((with_data || r.hardware) && r.has_data) o.insert("data", data_object(r.samples));
    runs.append(o);
  }
  doc.insert("runs", runs);
  doc.insert("view", QJsonObject{{"t_lo_s", s.view.t_lo_s},
                                 {"t_hi_s", s.view.t_hi_s},
                                 {"tab", s.view.tab},
                                 {"cursor_a_s", s.view.cursor_a_s},
                                 {"cursor_b_s", s.view.cursor_b_s},
                                 {"frozen", s.view.frozen}});
  return QJsonDocument(doc).toJson(with_data ? QJsonDocument::Compact : QJsonDocument::Indented);
}

std::variant<Session, QString> session_from_json(const QByteArray& bytes) {
  // Duplicate keys (Qt keeps one silently), numbers beyond a double and deep nesting, named by path.
  if (auto e =
          model::check_json_text(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size()))))
    return (e->starts_with("not valid JSON")
                ? QStringLiteral("not a valid session file (truncated or corrupt): ")
                : QStringLiteral("not a valid session file: ")) +
           QString::fromStdString(*e);
  QJsonParseError err{};
  const QJsonDocument d = QJsonDocument::fromJson(bytes, &err);
  if (err.error != QJsonParseError::NoError)
    return QStringLiteral("not a valid session file (truncated or corrupt): %1 at byte %2")
        .arg(err.errorString())
        .arg(err.offset);
  if (!d.isObject()) return QStringLiteral("not a session file: the document is not a JSON object");
  const QJsonObject doc = d.object();
  if (doc.value("format").toString() != kFormat)
    return QStringLiteral("not a session file: format is '%1', expected '%2'")
        .arg(doc.value("format").toString(), kFormat);
  const int version = doc.value("version").toInt(-1);
  if (version > kSessionFormatVersion)
    return QStringLiteral(
               "the session was written by a newer version of the workbench (file version %1, this "
               "version reads up to %2)")
        .arg(version)
        .arg(kSessionFormatVersion);
  if (version < 1)
    return QStringLiteral("not a session file: \"version\" must be an integer 1 to %1")
        .arg(kSessionFormatVersion);
  Session s;
  auto sc = scenario_from(doc.value("scenario"), "scenario");
  if (auto* e = std::get_if<QString>(&sc)) return *e;
  s.scenario = std::get<model::Scenario>(std::move(sc));
  if (auto e = check_type(doc, "runs", QJsonValue::Array, {}, "an array of runs")) return *e;
  if (auto e = check_type(doc, "view", QJsonValue::Object, {}, "an object")) return *e;
  const QJsonArray runs = doc.value("runs").toArray();
  for (qsizetype i = 0; i < runs.size(); ++i) {
    const QString where = QStringLiteral("runs[%1]").arg(i);
    if (!runs[i].isObject()) return where + QStringLiteral(" must be an object");
    const QJsonObject o = runs[i].toObject();
    if (auto e = check_run_types(o, where)) return *e;
    SessionRun r;
    r.name = o.value("name").toString();
    if (r.name.size() > kMaxRunNameChars)
      return QStringLiteral("%1.name is %2 characters long; at most %3 are allowed")
          .arg(where)
          .arg(r.name.size())
          .arg(kMaxRunNameChars);
    r.colour = QColor(o.value("colour").toString());
    r.visible = o.value("visible").toBool(true);
    r.baseline = o.value("baseline").toBool(false);
    r.hardware = o.value("hardware").toBool(false);
    r.end_reason = o.value("end").toString();
    if (r.end_reason.size() > kMaxEndReasonChars)
      return QStringLiteral("%1.end is %2 characters long; at most %3 are allowed")
          .arg(where)
          .arg(r.end_reason.size())
          .arg(kMaxEndReasonChars);
    auto rs = scenario_from(o.value("scenario"), where);
    if (auto* e = std::get_if<QString>(&rs)) return *e;
    r.scenario = std::get<model::Scenario>(std::move(rs));
    if (o.contains("data")) {
      auto data = data_from(o.value("data").toObject(), where);
      if (auto* e = std::get_if<QString>(&data)) return *e;
      r.samples = std::get<std::vector<model::Sample>>(std::move(data));
      r.has_data = true;
    }
    s.runs.push_back(std::move(r));
  }
  const QJsonObject v = doc.value("view").toObject();
  if (auto e = check_view_types(v)) return *e;
  s.view.t_lo_s = v.value("t_lo_s").toDouble(0.0);
  s.view.t_hi_s = v.value("t_hi_s").toDouble(1.0);
  s.view.tab = v.value("tab").toInt(0);
  s.view.cursor_a_s = v.value("cursor_a_s").toDouble(0.0);
  s.view.cursor_b_s = v.value("cursor_b_s").toDouble(0.0);
  s.view.frozen = v.value("frozen").toBool(false);
  return s;
}

QString save_session_file(const QString& path, const Session& s, bool with_data) {
  return write_file_atomic(path, session_to_json(s, with_data));
}

std::variant<Session, QString> load_session_file(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return QStringLiteral("cannot open '%1': %2").arg(path, f.errorString());
  if (f.size() > kMaxSessionFileBytes)
    return QStringLiteral("%1: the file is %2 bytes; a session file may be at most %3 bytes (128 MiB)")
        .arg(path)
        .arg(f.size())
        .arg(kMaxSessionFileBytes);
  auto r = session_from_json(f.readAll());
  if (auto* e = std::get_if<QString>(&r)) return QStringLiteral("%1: %2").arg(path, *e);
  return r;
}

}  // namespace smc::ui
