#include "hardware/telemetry_recorder.h"

#include <unistd.h>

#include <QFile>
#include <QRegularExpression>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "io/csv.h"

namespace smc::hardware {

namespace {

// The firmware id as the body of a JSON string: a quote or newline in it cannot end the comment line.
QByteArray json_escaped(const QByteArray& in) {
  QByteArray out;
  for (const char ch : in) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;  // UTF-8 as it is
    }
  }
  return out;
}

}  // namespace

QString recorded_unit(const QString& unit) {
  QString u = unit;
  return u.replace(QStringLiteral(" ["), QStringLiteral(" ("));
}

bool TelemetryRecorder::open(const QString& path, const std::vector<RecordedChannel>& channels,
                             std::uint32_t tick_Hz, const QString& firmware_id, std::uint64_t first_tick,
                             std::uint64_t expected_samples, const QString& note) {
  close();
  error_.clear();
  path_ = path;
  {
    // Before truncating anything: a recording that cannot fit is refused rather than cut short.
    std::error_code ec;
    const auto dir = std::filesystem::absolute(std::filesystem::path(QFile::encodeName(path).constData()), ec)
                         .parent_path();
    const auto info = std::filesystem::space(dir, ec);
    const std::uint64_t need =
        expected_samples > 0 ? expected_samples * bytes_per_row(channels.size()) + 4096 : kMinFreeReserve;
    if (!ec && info.available < need) {
      error_ = expected_samples > 0
                   ? QStringLiteral(
                         "not enough free space for %1: %2 bytes free, %3 needed (%4 samples x %5 bytes)")
                         .arg(path)
                         .arg(qulonglong{info.available})
                         .arg(qulonglong{need})
                         .arg(qulonglong{expected_samples})
                         .arg(qulonglong{bytes_per_row(channels.size())})
                   : QStringLiteral(
                         "not enough free space for %1: %2 bytes free, %3 needed (the reserve for a "
                         "run of unknown length)")
                         .arg(path)
                         .arg(qulonglong{info.available})
                         .arg(qulonglong{need});
      return false;
    }
  }
  f_ = std::fopen(QFile::encodeName(path).constData(), "w");
  if (!f_) {
    error_ = QStringLiteral("cannot write %1: %2").arg(path, QString::fromLocal8Bit(std::strerror(errno)));
    return false;
  }
  tick_Hz_ = tick_Hz == 0 ? 1 : tick_Hz;
  t0_tick_ = first_tick;
  rows_ = 0;
  QByteArray header = "# smc-workbench hardware recording, format " + QByteArray::number(kRecordingFormat) +
                      ", firmware \"" + json_escaped(firmware_id.toUtf8()) + "\", tick_Hz " +
                      QByteArray::number(tick_Hz_) + ", first_tick " +
                      QByteArray::number(qulonglong{first_tick});
  if (!note.isEmpty()) {
    QByteArray n = note.toUtf8();
    header += ", " + n.replace('\n', ' ').replace('\r', ' ');  // one line, whatever it holds
  }
  header += "\ntick,t [s]";
  for (const auto& c : channels)
    header += "," + QByteArray::fromStdString(io::csv_field(
                        (c.name + QStringLiteral(" [") + recorded_unit(c.unit) + ']').toStdString()));
  header += "\n";
  std::fwrite(header.constData(), 1, static_cast<std::size_t>(header.size()), f_);
  flush();
  return true;
}

void TelemetryRecorder::append(std::uint64_t first_tick, std::uint32_t decimation, std::size_t channel_count,
                               std::size_t sample_count, const float* values, const float* scales) {
  if (!f_) return;
  // The shortest text that reads back to the same float (or double, for a scaled channel): exact,
  // and several times faster than printf's %.9g at 20 kS/s x 12 channels.
  row_.clear();
  io::CsvWriter w(row_);
  for (std::size_t i = 0; i < sample_count; ++i) {
    const std::uint64_t tick = first_tick + i * decimation;
    // Signed: a sample before first_tick (a target that disagrees) gets a negative t, not 2^64 ticks.
    const double dt =
        tick >= t0_tick_ ? static_cast<double>(tick - t0_tick_) : -static_cast<double>(t0_tick_ - tick);
    w.integer(tick).fixed(dt / static_cast<double>(tick_Hz_), 7);
    for (std::size_t c = 0; c < channel_count && c < 64; ++c) {
      const float v = values[i * channel_count + c];
      if (scales[c] == 1.0f)
        w.number(v);
      else
        w.number(static_cast<double>(v) * static_cast<double>(scales[c]));
    }
    w.end_row();
  }
  std::fwrite(row_.data(), 1, row_.size(), f_);
  rows_ += sample_count;
  check_write_error();
}

void TelemetryRecorder::check_write_error() {
  if (!f_ || !std::ferror(f_)) return;
  // Disk full (or the like): stop here; what reached the file is a readable, cut-short recording.
  const int err = errno;
  if (error_.isEmpty())
    error_ =
        QStringLiteral("write error on %1: %2; the recording stopped, the rows written before stay readable")
            .arg(path_, QString::fromLocal8Bit(std::strerror(err)));
  std::fclose(f_);
  f_ = nullptr;
}

void TelemetryRecorder::write_end(const RecordingEnd& e) {
  if (!f_) return;
  const auto n = [](std::uint64_t v) { return QByteArray::number(qulonglong{v}); };
  const QByteArray line = "# end \"" + json_escaped(e.end.toUtf8()) + "\", confirmed " +
                          (e.confirmed ? "1" : "0") + ", samples_expected " + n(e.samples_expected) +
                          ", samples_received " + n(e.samples_received) + ", samples_missing " +
                          n(e.samples_missing) + ", frames_expected " + n(e.frames_expected) +
                          ", frames_lost " + n(e.frames_lost) + ", last_tick " + n(e.last_tick) + "\n";
  std::fwrite(line.constData(), 1, static_cast<std::size_t>(line.size()), f_);
  check_write_error();
}

void TelemetryRecorder::flush_if_due(qint64 now_ms) {
  if (!f_) return;
  if (last_flush_ms_ < 0 || now_ms - last_flush_ms_ >= 900) {
    flush();
    last_flush_ms_ = now_ms;
  }
}

void TelemetryRecorder::flush() {
  if (!f_) return;
  std::fflush(f_);
  check_write_error();
  if (!f_) return;
  // To the kernel is enough for a host crash; fdatasync also covers a power cut, once a second.
  ::fdatasync(fileno(f_));
}

void TelemetryRecorder::close() {
  if (!f_) return;
  flush();
  if (!f_) return;
  if (std::fclose(f_) != 0 && error_.isEmpty())
    error_ = QStringLiteral("write error on %1: %2").arg(path_, QString::fromLocal8Bit(std::strerror(errno)));
  f_ = nullptr;
}

namespace {

// The body of a JSON string (between its quotes) decoded, or nullopt when it is not one.
std::optional<QString> json_string_body(const QByteArray& body) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "\"" + std::string.
  std::string text(1, '"');
  text.append(body.constData(), static_cast<std::size_t>(body.size()));
  text.push_back('"');
  const auto doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_string()) return std::nullopt;
  return QString::fromStdString(doc.get<std::string>());
}

// The end line of format 2 ("# end \"...\", confirmed 1, samples_expected N, ..."); nullopt if malformed.
std::optional<RecordingEnd> parse_end_line(const QByteArray& line) {
  static constexpr char kEnd[] = "# end \"";
  if (!line.startsWith(kEnd)) return std::nullopt;
  qsizetype i = sizeof kEnd - 1;
  const qsizetype from = i;
  while (i < line.size() && line[i] != '"') i += line[i] == '\\' ? 2 : 1;
  if (i >= line.size()) return std::nullopt;
  RecordingEnd e;
  const auto end = json_string_body(line.mid(from, i - from));
  if (!end) return std::nullopt;
  e.end = *end;
  static const QRegularExpression kv(QStringLiteral(
      R"(^, confirmed ([01]), samples_expected (\d+), samples_received (\d+), samples_missing (\d+), )"
      R"(frames_expected (\d+), frames_lost (\d+), last_tick (\d+)$)"));
  const auto m = kv.match(QString::fromUtf8(line.mid(i + 1)));
  if (!m.hasMatch()) return std::nullopt;
  bool ok = true;
  const auto num = [&](int k) {
    bool one = false;
    const qulonglong v = m.captured(k).toULongLong(&one);
    ok = ok && one;
    return static_cast<std::uint64_t>(v);
  };
  e.confirmed = m.captured(1) == QLatin1String("1");
  e.samples_expected = num(2);
  e.samples_received = num(3);
  e.samples_missing = num(4);
  e.frames_expected = num(5);
  e.frames_lost = num(6);
  e.last_tick = num(7);
  if (!ok) return std::nullopt;
  return e;
}

// Line 1 after "firmware \"": the JSON string body up to its unescaped closing quote, decoded; `end`
// is left after the quote. A recording of an older version with a backslash that is no JSON escape
// is taken literally.
std::optional<QString> read_firmware_id(const QByteArray& line, qsizetype from, qsizetype& end) {
  qsizetype i = from;
  while (i < line.size() && line[i] != '"') i += line[i] == '\\' ? 2 : 1;
  if (i >= line.size()) return std::nullopt;
  end = i + 1;
  const QByteArray body = line.mid(from, i - from);
  if (auto id = json_string_body(body)) return id;
  return QString::fromUtf8(body);
}

}  // namespace

bool read_recording(const QString& path, Recording& out, QString& error) {
  out = Recording{};
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    error = QStringLiteral("cannot read %1: %2").arg(path, file.errorString());
    return false;
  }
  return parse_recording(file.readAll(), path, out, error);
}

bool parse_recording(const QByteArray& all, const QString& path, Recording& out, QString& error) {
  out = Recording{};
  const qsizetype eol1 = all.indexOf('\n');
  const QByteArray first = all.left(eol1 < 0 ? 0 : eol1);
  static constexpr char kMagic[] = "# smc-workbench hardware recording";
  static constexpr char kFirmware[] = ", firmware \"";
  if (eol1 < 0 || !first.startsWith(kMagic)) {
    error = QStringLiteral("%1: not a hardware recording (first line)").arg(path);
    return false;
  }
  // Format 2 names its format; format 1 goes straight on with the firmware.
  qsizetype at = sizeof kMagic - 1;
  out.format = 1;
  static const QRegularExpression fmt(QStringLiteral(R"(^, format (\d{1,3})\b)"));
  if (const auto fm = fmt.match(QString::fromUtf8(first.mid(at))); fm.hasMatch()) {
    out.format = fm.captured(1).toInt();
    if (out.format < 2 || out.format > kRecordingFormat) {
      error = QStringLiteral("%1:1: recording format %2; this build reads formats 1 to %3")
                  .arg(path)
                  .arg(fm.captured(1))
                  .arg(kRecordingFormat);
      return false;
    }
    at += fm.capturedLength(0);
  }
  if (!first.mid(at).startsWith(kFirmware)) {
    error = QStringLiteral("%1:1: no firmware / tick_Hz").arg(path);
    return false;
  }
  qsizetype after = 0;
  const auto id = read_firmware_id(first, at + sizeof kFirmware - 1, after);
  static const QRegularExpression tick(
      QStringLiteral(R"(^, tick_Hz (\d{1,10})\b(, first_tick (\d{1,20}))?)"));
  const auto m = id ? tick.match(QString::fromUtf8(first.mid(after))) : QRegularExpressionMatch();
  bool tick_ok = false;
  const qulonglong tick_Hz = m.hasMatch() ? m.captured(1).toULongLong(&tick_ok) : 0;
  if (!m.hasMatch() || !tick_ok || tick_Hz == 0 || tick_Hz > 0xffffffffULL) {
    error = QStringLiteral("%1:1: no firmware / tick_Hz (an integer 1 to 4294967295)").arg(path);
    return false;
  }
  if (out.format >= 2) {
    bool first_ok = false;
    const qulonglong t0 = m.captured(3).toULongLong(&first_ok);
    if (!first_ok) {
      error = QStringLiteral("%1:1: no first_tick (an integer 0 to 18446744073709551615)").arg(path);
      return false;
    }
    out.first_tick = t0;
  }
  out.firmware_id = *id;
  out.tick_Hz = static_cast<std::uint32_t>(tick_Hz);

  // Line 2 on: the header row (RFC 4180 fields, a quoted one may hold commas, quotes and line
  // breaks), then the rows, then format 2's end line.
  io::CsvOptions opt;
  opt.report_comments = true;
  const std::string_view text(all.constData(), static_cast<std::size_t>(all.size()));
  io::CsvReader reader(text.substr(static_cast<std::size_t>(eol1) + 1), opt);
  io::CsvRecord rec;
  const auto line_of = [](const io::CsvRecord& r) { return static_cast<qulonglong>(r.line + 1); };
  const auto csv_error = [&] {
    const io::CsvError& e = *reader.error();
    error = QStringLiteral("%1:%2: column %3: %4")
                .arg(path)
                .arg(qulonglong{e.line + 1})
                .arg(qulonglong{e.column})
                .arg(QString::fromStdString(e.message));
    return false;
  };
  if (!reader.next(rec) || rec.kind != io::CsvRecord::Kind::row || rec.line != 1 || !rec.terminated ||
      rec.fields.size() < 2 || rec.fields[0] != "tick" || rec.fields[1] != "t [s]") {
    error = QStringLiteral("%1:2: the header must start with tick,t [s]").arg(path);
    return false;
  }
  const std::vector<std::string> head = rec.fields;
  const qulonglong header_line = line_of(rec);
  // The unit follows the last " [" (recorded_unit() keeps " [" out of units); a name may be empty.
  static const QRegularExpression col(QStringLiteral(R"(^(.*) \[(.*)\]$)"),
                                      QRegularExpression::DotMatchesEverythingOption);
  for (std::size_t i = 2; i < head.size(); ++i) {
    const auto cm = col.match(QString::fromStdString(head[i]));
    if (!cm.hasMatch()) {
      error = QStringLiteral("%1:%2: column %3 '%4' is not 'name [unit]'")
                  .arg(path)
                  .arg(header_line)
                  .arg(qulonglong{i + 1})
                  .arg(QString::fromStdString(head[i]));
      return false;
    }
    out.channels.push_back({cm.captured(1), cm.captured(2)});
  }
  out.columns.assign(out.channels.size(), {});
  bool ended = false;  // the end line was read: nothing may follow it
  while (reader.next(rec)) {
    const qulonglong line_no = line_of(rec);
    if (ended) {
      error = QStringLiteral("%1:%2: text after the end line").arg(path).arg(line_no);
      return false;
    }
    // A record that no line break ended is the file's last: cut mid-line (a crash), not a row.
    if (!rec.terminated) {
      out.truncated_last_line = true;
      break;
    }
    if (rec.kind == io::CsvRecord::Kind::comment) {
      // Format 2: the run's end line is the last one (without it the run was cut short).
      if (out.format < 2 || !rec.comment.starts_with("# end ")) {
        error = QStringLiteral("%1:%2: a comment line among the rows (only the end line may be one)")
                    .arg(path)
                    .arg(line_no);
        return false;
      }
      out.end = parse_end_line(QByteArray(rec.comment.data(), static_cast<qsizetype>(rec.comment.size())));
      if (!out.end) {
        error = QStringLiteral(
                    "%1:%2: the end line does not read as '# end \"...\", confirmed 0|1, "
                    "samples_expected N, ...'")
                    .arg(path)
                    .arg(line_no);
        return false;
      }
      ended = true;
      continue;
    }
    if (rec.fields.size() != head.size()) {
      error = QStringLiteral("%1:%2: %3 fields, expected %4")
                  .arg(path)
                  .arg(line_no)
                  .arg(qulonglong{rec.fields.size()})
                  .arg(qulonglong{head.size()});
      return false;
    }
    std::uint64_t row_tick = 0;
    double t = 0.0;
    std::size_t bad = 0;  // 1-based index of the first field that is not a number
    if (!io::parse_u64(rec.fields[0], row_tick)) bad = 1;
    if (bad == 0 && !io::parse_number(rec.fields[1], t)) bad = 2;
    for (std::size_t c = 2; c < rec.fields.size() && bad == 0; ++c) {
      double v = 0.0;
      if (!io::parse_number(rec.fields[c], v))
        bad = c + 1;
      else
        out.columns[c - 2].push_back(v);
    }
    if (bad != 0) {
      error = QStringLiteral("%1:%2: field %3 (%4) '%5' is not a number")
                  .arg(path)
                  .arg(line_no)
                  .arg(qulonglong{bad})
                  .arg(QString::fromStdString(head[bad - 1]), QString::fromStdString(rec.fields[bad - 1]));
      return false;
    }
    out.ticks.push_back(row_tick);
    out.t_s.push_back(t);
  }
  if (reader.error()) return csv_error();
  return true;
}

}  // namespace smc::hardware
