#include "hardware/telemetry_recorder.h"

#include <unistd.h>

#include <QFile>
#include <QRegularExpression>
#include <QTextStream>
#include <cerrno>
#include <charconv>
#include <cstring>

namespace smc::hardware {

bool TelemetryRecorder::open(const QString& path, const std::vector<RecordedChannel>& channels,
                             std::uint32_t tick_Hz, const QString& firmware_id) {
  close();
  error_.clear();
  path_ = path;
  f_ = std::fopen(QFile::encodeName(path).constData(), "w");
  if (!f_) {
    error_ = QStringLiteral("cannot write %1: %2").arg(path, QString::fromLocal8Bit(std::strerror(errno)));
    return false;
  }
  tick_Hz_ = tick_Hz == 0 ? 1 : tick_Hz;
  have_t0_ = false;
  rows_ = 0;
  QByteArray header = "# smc-workbench hardware recording, firmware \"" + firmware_id.toUtf8() +
                      "\", tick_Hz " + QByteArray::number(tick_Hz_) + "\ntick,t [s]";
  for (const auto& c : channels) header += "," + c.name.toUtf8() + " [" + c.unit.toUtf8() + "]";
  header += "\n";
  std::fwrite(header.constData(), 1, static_cast<std::size_t>(header.size()), f_);
  flush();
  return true;
}

void TelemetryRecorder::append(std::uint64_t first_tick, std::uint32_t decimation, std::size_t channel_count,
                               std::size_t sample_count, const float* values, const float* scales) {
  if (!f_) return;
  if (!have_t0_) {
    have_t0_ = true;
    t0_tick_ = first_tick;
  }
  // std::to_chars writes the shortest text that reads back to the same float (or double, for a
  // scaled channel): exact, and several times faster than printf's %.9g at 20 kS/s x 12 channels.
  char line[32 + 32 * 64];
  for (std::size_t i = 0; i < sample_count; ++i) {
    const std::uint64_t tick = first_tick + i * decimation;
    const double t = static_cast<double>(tick - t0_tick_) / static_cast<double>(tick_Hz_);
    char* p = line;
    char* const end = line + sizeof line;
    p = std::to_chars(p, end, tick).ptr;
    *p++ = ',';
    p = std::to_chars(p, end, t, std::chars_format::fixed, 7).ptr;
    for (std::size_t c = 0; c < channel_count && c < 64; ++c) {
      *p++ = ',';
      const float v = values[i * channel_count + c];
      p = scales[c] == 1.0f
              ? std::to_chars(p, end, v).ptr
              : std::to_chars(p, end, static_cast<double>(v) * static_cast<double>(scales[c])).ptr;
    }
    *p++ = '\n';
    std::fwrite(line, 1, static_cast<std::size_t>(p - line), f_);
  }
  rows_ += sample_count;
  if (std::ferror(f_) && error_.isEmpty())
    error_ = QStringLiteral("write error on %1: %2").arg(path_, QString::fromLocal8Bit(std::strerror(errno)));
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
  // To the kernel is enough for a host crash; fdatasync also covers a power cut, once a second.
  ::fdatasync(fileno(f_));
}

void TelemetryRecorder::close() {
  if (!f_) return;
  flush();
  std::fclose(f_);
  f_ = nullptr;
}

bool read_recording(const QString& path, Recording& out, QString& error) {
  out = Recording{};
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    error = QStringLiteral("cannot read %1: %2").arg(path, file.errorString());
    return false;
  }
  const QByteArray all = file.readAll();
  QList<QByteArray> lines = all.split('\n');
  // A file that does not end in '\n' was cut mid-line (crash): the last piece is not a row.
  if (!lines.isEmpty() && !lines.back().isEmpty()) {
    out.truncated_last_line = true;
    lines.pop_back();
  } else if (!lines.isEmpty()) {
    lines.pop_back();
  }
  if (lines.size() < 2 || !lines[0].startsWith("# smc-workbench hardware recording")) {
    error = QStringLiteral("%1: not a hardware recording (first line)").arg(path);
    return false;
  }
  static const QRegularExpression meta(QStringLiteral(R"re(firmware "([^"]*)", tick_Hz (\d+))re"));
  const auto m = meta.match(QString::fromUtf8(lines[0]));
  if (!m.hasMatch()) {
    error = QStringLiteral("%1:1: no firmware / tick_Hz").arg(path);
    return false;
  }
  out.firmware_id = m.captured(1);
  out.tick_Hz = m.captured(2).toUInt();
  const QList<QByteArray> head = lines[1].split(',');
  if (head.size() < 2 || head[0] != "tick" || head[1] != "t [s]") {
    error = QStringLiteral("%1:2: the header must start with tick,t [s]").arg(path);
    return false;
  }
  static const QRegularExpression col(QStringLiteral(R"(^(.+) \[(.*)\]$)"));
  for (qsizetype i = 2; i < head.size(); ++i) {
    const auto cm = col.match(QString::fromUtf8(head[i]));
    if (!cm.hasMatch()) {
      error = QStringLiteral("%1:2: column %2 '%3' is not 'name [unit]'")
                  .arg(path)
                  .arg(i + 1)
                  .arg(QString::fromUtf8(head[i]));
      return false;
    }
    out.channels.push_back({cm.captured(1), cm.captured(2)});
  }
  out.columns.assign(out.channels.size(), {});
  for (qsizetype n = 2; n < lines.size(); ++n) {
    const QList<QByteArray> f = lines[n].split(',');
    if (f.size() != head.size()) {
      error =
          QStringLiteral("%1:%2: %3 fields, expected %4").arg(path).arg(n + 1).arg(f.size()).arg(head.size());
      return false;
    }
    bool ok = true;
    out.ticks.push_back(f[0].toULongLong(&ok));
    bool ok_t = true;
    out.t_s.push_back(f[1].toDouble(&ok_t));
    ok = ok && ok_t;
    for (qsizetype c = 2; c < f.size() && ok; ++c) out.columns[c - 2].push_back(f[c].toDouble(&ok));
    if (!ok) {
      error = QStringLiteral("%1:%2: a field is not a number").arg(path).arg(n + 1);
      return false;
    }
  }
  return true;
}

}  // namespace smc::hardware
