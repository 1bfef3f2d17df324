#include "ui/session_io.h"

#include <QFile>
#include <bit>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>

#include "model/json_check.h"
#include "model/scenario_io.h"
#include "ui/exporter.h"

namespace smc::ui {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "smc-workbench-session";
// CBOR's self-describe tag (RFC 8949 3.4.6): the first bytes of a binary session file.
constexpr unsigned char kCborMagic[3] = {0xd9, 0xd9, 0xf7};

QString qs(const std::string& s) {
  return QString::fromStdString(s);
}

std::variant<model::Scenario, QString> scenario_from(const json& o, const char* key, const QString& where) {
  const auto it = o.find(key);
  if (it == o.end() || !it->is_object()) return where + QStringLiteral(": missing scenario");
  auto r = model::scenario_from_json_value(*it);
  if (auto* e = std::get_if<std::string>(&r)) return where + ": " + qs(*e);
  return std::get<model::Scenario>(std::move(r));
}

// Little-endian bytes of doubles (flags: uint32), whatever the host's byte order.
template <typename U>
void put_le(std::vector<std::uint8_t>& out, U bits) {
  for (std::size_t b = 0; b < sizeof(U); ++b) out.push_back(static_cast<std::uint8_t>(bits >> (8 * b)));
}

template <typename U>
U get_le(const std::uint8_t* p) {
  U v = 0;
  for (std::size_t b = 0; b < sizeof(U); ++b) v |= static_cast<U>(static_cast<U>(p[b]) << (8 * b));
  return v;
}

json data_object(const std::vector<model::Sample>& samples) {
  json o = json::object();
  std::vector<std::uint8_t> bytes;
  for (const auto& c : model::kSampleColumns) {
    bytes.clear();
    bytes.reserve(samples.size() * 8);
    for (const auto& s : samples) put_le(bytes, std::bit_cast<std::uint64_t>(s.*(c.field)));
    o[c.name] = json::binary(bytes);
  }
  bytes.clear();
  for (const auto& s : samples) put_le(bytes, std::uint32_t{s.flags});
  o["flags"] = json::binary(bytes);
  return o;
}

// A column's values: a byte string of little-endian doubles (version 2; `width` 4 for flags' uint32)
// or an array of numbers (version 1). nullopt when the column is neither.
std::optional<std::size_t> column_length(const json& v, std::size_t width) {
  if (v.is_binary()) {
    if (v.get_binary().size() % width != 0) return std::nullopt;
    return v.get_binary().size() / width;
  }
  if (v.is_array()) return v.size();
  return std::nullopt;
}

std::variant<std::vector<model::Sample>, QString> data_from(const json& o, const QString& where) {
  const auto t = o.find("t");
  const std::size_t n = t == o.end() ? 0 : column_length(*t, 8).value_or(0);
  if (static_cast<double>(n) > model::kMaxRunSamples)
    return QStringLiteral("%1: data holds %2 samples; a run has at most %3")
        .arg(where)
        .arg(qulonglong{n})
        .arg(model::kMaxRunSamples);
  std::vector<model::Sample> samples(n, model::Sample{});
  // `set` returns false for a value the column cannot hold.
  auto column = [&](const char* name, std::size_t width, auto&& set) -> QString {
    const auto it = o.find(name);
    if (it == o.end() || column_length(*it, width) != n)
      return QStringLiteral("%1: data column '%2' is missing or has the wrong length").arg(where, name);
    if (it->is_binary()) {
      const std::uint8_t* p = it->get_binary().data();
      for (std::size_t i = 0; i < n; ++i, p += width) {
        const double v = width == 8 ? std::bit_cast<double>(get_le<std::uint64_t>(p))
                                    : static_cast<double>(get_le<std::uint32_t>(p));
        if (!std::isfinite(v))
          return QStringLiteral("%1: data column '%2' holds a value that is not finite (sample %3)")
              .arg(where, name)
              .arg(qulonglong{i});
        set(samples[i], v);
      }
      return {};
    }
    for (std::size_t i = 0; i < n; ++i) {
      const json& v = (*it)[i];
      if (!v.is_number()) return QStringLiteral("%1: data column '%2' holds a non-number").arg(where, name);
      if (!set(samples[i], v.get<double>()))
        return QStringLiteral("%1: data column '%2' holds a value that is not an integer 0 to 4294967295")
            .arg(where, name);
    }
    return {};
  };
  for (const auto& c : model::kSampleColumns) {
    const auto field = c.field;
    if (QString e = column(c.name, 8,
                           [field](model::Sample& s, double v) {
                             s.*field = v;
                             return true;
                           });
        !e.isEmpty())
      return e;
  }
  // Flags are bits of a 32-bit word: a value outside it (or a fraction) would be undefined to convert.
  if (QString e = column("flags", 4,
                         [](model::Sample& s, double v) {
                           if (!(v >= 0.0 && v <= 4294967295.0 && v == std::floor(v))) return false;
                           s.flags = static_cast<std::uint32_t>(v);
                           return true;
                         });
      !e.isEmpty())
    return e;
  return samples;
}

// The JSON type names the messages use for each check.
enum class Type { string, boolean, number, object, array, data };

bool has_type(const json& v, Type t) {
  switch (t) {
    case Type::string:
      return v.is_string();
    case Type::boolean:
      return v.is_boolean();
    case Type::number:
      return v.is_number();
    case Type::object:
      return v.is_object();
    case Type::array:
      return v.is_array();
    case Type::data:
      return v.is_object();
  }
  return false;
}

// A member that is present must have the type the reader expects; absent members take their default.
std::optional<QString> check_type(const json& o, const char* key, Type type, const QString& where,
                                  const char* what) {
  const auto it = o.find(key);
  if (it == o.end() || has_type(*it, type)) return std::nullopt;
  return QStringLiteral("%1%2 must be %3").arg(where.isEmpty() ? QString() : where + ".", key, what);
}

std::optional<QString> check_run_types(const json& o, const QString& where) {
  for (const char* k : {"name", "colour", "end"})
    if (auto e = check_type(o, k, Type::string, where, "a string")) return e;
  for (const char* k : {"visible", "baseline", "hardware"})
    if (auto e = check_type(o, k, Type::boolean, where, "true or false")) return e;
  return check_type(o, "data", Type::data, where, "an object of columns");
}

template <typename T>
T member(const json& o, const char* key, T fallback) {
  const auto it = o.find(key);
  return it == o.end() ? fallback : it->get<T>();
}

std::optional<QString> check_view_types(const json& v) {
  for (const char* k : {"t_lo_s", "t_hi_s", "tab", "cursor_a_s", "cursor_b_s"})
    if (auto e = check_type(v, k, Type::number, QStringLiteral("view"), "a number")) return e;
  if (auto e = check_type(v, "frozen", Type::boolean, QStringLiteral("view"), "true or false")) return e;
  const double tab = member(v, "tab", 0.0);
  if (!(tab >= 0.0 && tab <= 100.0 && tab == std::floor(tab)))
    return QStringLiteral("view.tab must be an integer 0 to 100");
  return std::nullopt;
}

// The document from the file's bytes: CBOR after the magic, else JSON text; checked before it is built.
std::variant<json, QString> parse_document(const QByteArray& bytes) {
  const std::string_view all(bytes.constData(), static_cast<std::size_t>(bytes.size()));
  const bool cbor = all.size() >= 3 && std::memcmp(all.data(), kCborMagic, 3) == 0;
  const std::string_view body = cbor ? all.substr(3) : all;
  // Duplicate keys (a DOM keeps one silently), numbers beyond a double and deep nesting, named by path.
  if (auto e = cbor ? model::check_cbor_bytes(body) : model::check_json_text(body))
    return (e->starts_with("not valid") ? QStringLiteral("not a valid session file (truncated or corrupt): ")
                                        : QStringLiteral("not a valid session file: ")) +
           qs(*e);
  try {
    return cbor ? json::from_cbor(body) : json::parse(body);
  } catch (const json::exception& e) {  // the check above refuses what would throw; a net
    return QStringLiteral("not a valid session file (truncated or corrupt): %1").arg(e.what());
  }
}

std::variant<Session, QString> from_document(const json& doc) {
  if (!doc.is_object()) return QStringLiteral("not a session file: the document is not an object");
  const auto fmt = doc.find("format");
  const std::string format = fmt != doc.end() && fmt->is_string() ? fmt->get<std::string>() : std::string();
  if (format != kFormat)
    return QStringLiteral("not a session file: format is '%1', expected '%2'").arg(qs(format), kFormat);
  const auto ver = doc.find("version");
  const bool integer = ver != doc.end() && (ver->is_number_unsigned() || ver->is_number_integer());
  if (integer && ver->is_number_unsigned() &&
      ver->get<std::uint64_t>() > std::uint64_t{kSessionFormatVersion})
    return QStringLiteral(
               "the session was written by a newer version of the workbench (file version %1, this "
               "version reads up to %2)")
        .arg(qulonglong{ver->get<std::uint64_t>()})
        .arg(kSessionFormatVersion);
  if (!integer || ver->get<std::int64_t>() < 1)
    return QStringLiteral("not a session file: \"version\" must be an integer 1 to %1")
        .arg(kSessionFormatVersion);
  Session s;
  auto sc = scenario_from(doc, "scenario", QStringLiteral("scenario"));
  if (auto* e = std::get_if<QString>(&sc)) return *e;
  s.scenario = std::get<model::Scenario>(std::move(sc));
  if (auto e = check_type(doc, "runs", Type::array, {}, "an array of runs")) return *e;
  if (auto e = check_type(doc, "view", Type::object, {}, "an object")) return *e;
  static const json kNone = json::array();
  const json& runs = doc.contains("runs") ? doc["runs"] : kNone;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const QString where = QStringLiteral("runs[%1]").arg(qulonglong{i});
    const json& o = runs[i];
    if (!o.is_object()) return where + QStringLiteral(" must be an object");
    if (auto e = check_run_types(o, where)) return *e;
    SessionRun r;
    r.name = qs(member(o, "name", std::string()));
    if (r.name.size() > kMaxRunNameChars)
      return QStringLiteral("%1.name is %2 characters long; at most %3 are allowed")
          .arg(where)
          .arg(r.name.size())
          .arg(kMaxRunNameChars);
    r.colour = QColor(qs(member(o, "colour", std::string())));
    r.visible = member(o, "visible", true);
    r.baseline = member(o, "baseline", false);
    r.hardware = member(o, "hardware", false);
    r.end_reason = qs(member(o, "end", std::string()));
    if (r.end_reason.size() > kMaxEndReasonChars)
      return QStringLiteral("%1.end is %2 characters long; at most %3 are allowed")
          .arg(where)
          .arg(r.end_reason.size())
          .arg(kMaxEndReasonChars);
    auto rs = scenario_from(o, "scenario", where);
    if (auto* e = std::get_if<QString>(&rs)) return *e;
    r.scenario = std::get<model::Scenario>(std::move(rs));
    if (const auto d = o.find("data"); d != o.end()) {
      auto data = data_from(*d, where);
      if (auto* e = std::get_if<QString>(&data)) return *e;
      r.samples = std::get<std::vector<model::Sample>>(std::move(data));
      r.has_data = true;
    }
    s.runs.push_back(std::move(r));
  }
  static const json kNoView = json::object();
  const json& v = doc.contains("view") ? doc["view"] : kNoView;
  if (auto e = check_view_types(v)) return *e;
  s.view.t_lo_s = member(v, "t_lo_s", 0.0);
  s.view.t_hi_s = member(v, "t_hi_s", 1.0);
  s.view.tab = static_cast<int>(member(v, "tab", 0.0));
  s.view.cursor_a_s = member(v, "cursor_a_s", 0.0);
  s.view.cursor_b_s = member(v, "cursor_b_s", 0.0);
  s.view.frozen = member(v, "frozen", false);
  return s;
}

}  // namespace

QByteArray session_to_bytes(const Session& s, bool with_data) {
  json doc;
  doc["format"] = kFormat;
  doc["version"] = kSessionFormatVersion;
  doc["scenario"] = model::scenario_to_json_value(s.scenario);
  json runs = json::array();
  bool binary = false;
  for (const auto& r : s.runs) {
    json o;
    o["name"] = r.name.toStdString();
    o["colour"] = r.colour.name().toStdString();
    o["visible"] = r.visible;
    o["baseline"] = r.baseline;
    o["scenario"] = model::scenario_to_json_value(r.scenario);
    if (r.hardware) o["hardware"] = true;
    if (!r.end_reason.isEmpty()) o["end"] = r.end_reason.toStdString();
    if ((with_data || r.hardware) && r.has_data) {
      o["data"] = data_object(r.samples);
      binary = true;
    }
    runs.push_back(std::move(o));
  }
  doc["runs"] = std::move(runs);
  doc["view"] = {
      {"t_lo_s", s.view.t_lo_s},         {"t_hi_s", s.view.t_hi_s},         {"tab", s.view.tab},
      {"cursor_a_s", s.view.cursor_a_s}, {"cursor_b_s", s.view.cursor_b_s}, {"frozen", s.view.frozen}};
  if (!binary) {  // a recipe only: readable text
    const std::string text = doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
    return QByteArray::fromStdString(text);
  }
  const std::vector<std::uint8_t> cbor = json::to_cbor(doc);
  QByteArray out(reinterpret_cast<const char*>(kCborMagic), 3);
  out.append(reinterpret_cast<const char*>(cbor.data()), static_cast<qsizetype>(cbor.size()));
  return out;
}

std::variant<Session, QString> session_from_bytes(const QByteArray& bytes) {
  auto doc = parse_document(bytes);
  if (auto* e = std::get_if<QString>(&doc)) return *e;
  try {
    return from_document(std::get<json>(doc));
  } catch (const json::exception& e) {  // every access is checked; a net so that no file aborts
    return QStringLiteral("not a valid session file: %1").arg(e.what());
  }
}

QString save_session_file(const QString& path, const Session& s, bool with_data) {
  return write_file_atomic(path, session_to_bytes(s, with_data));
}

std::variant<Session, QString> load_session_file(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return QStringLiteral("cannot open '%1': %2").arg(path, f.errorString());
  if (f.size() > kMaxSessionFileBytes)
    return QStringLiteral("%1: the file is %2 bytes; a session file may be at most %3 bytes (128 MiB)")
        .arg(path)
        .arg(f.size())
        .arg(kMaxSessionFileBytes);
  auto r = session_from_bytes(f.readAll());
  if (auto* e = std::get_if<QString>(&r)) return QStringLiteral("%1: %2").arg(path, *e);
  return r;
}

}  // namespace smc::ui
