// libFuzzer target of hardware recordings (hardware/telemetry_recorder.h). The first byte picks:
//   even: the rest is a recording file for the reader; an accepted one must be consistent (every
//         column as long as the ticks, one column per channel);
//   odd:  the rest, split at NUL bytes, is a firmware id and channel names and units; the recorder
//         writes them with two rows and the reader must give back exactly what was written.
#include <unistd.h>

#include <QByteArray>
#include <QFile>
#include <QList>
#include <QString>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "hardware/telemetry_recorder.h"

using namespace smc::hardware;

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

void check_consistent(const Recording& r) {
  check(r.tick_Hz >= 1 && r.columns.size() == r.channels.size() && r.t_s.size() == r.ticks.size());
  for (const auto& c : r.columns) check(c.size() == r.ticks.size());
}

// In memory where there is a tmpfs: the recorder fdatasyncs on open and close, slow on a disk.
const QString& scratch_path() {
  static const QString path = [] {
    const char* tmp = std::getenv("TMPDIR");
    const char* dir = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : tmp ? tmp : "/tmp";
    return QStringLiteral("%1/smc-fuzz-recording-%2.csv").arg(dir).arg(::getpid());
  }();
  return path;
}

void round_trip(const QByteArray& rest) {
  const QList<QByteArray> parts = rest.split('\0');
  const QString id = QString::fromUtf8(parts[0]);
  std::vector<RecordedChannel> channels;
  for (qsizetype i = 1; i + 1 < parts.size() && channels.size() < 64; i += 2)
    channels.push_back({QString::fromUtf8(parts[i]), QString::fromUtf8(parts[i + 1])});
  TelemetryRecorder rec;
  if (!rec.open(scratch_path(), channels, 5000, id, 7)) return;
  std::vector<float> values(2 * channels.size(), 0.25f), scales(channels.size(), 1.0f);
  rec.append(7, 3, channels.size(), 2, values.data(), scales.data());
  rec.close();
  Recording r;
  QString error;
  check(read_recording(scratch_path(), r, error));
  QFile::remove(scratch_path());
  check_consistent(r);
  check(r.firmware_id == id && r.channels.size() == channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    check(r.channels[c].name == channels[c].name);
    check(r.channels[c].unit == recorded_unit(channels[c].unit));
  }
  check(r.ticks == (std::vector<std::uint64_t>{7, 10}));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const QByteArray rest(reinterpret_cast<const char*>(data + 1), static_cast<qsizetype>(size - 1));
  if ((data[0] & 1) == 0) {
    Recording r;
    QString error;
    if (parse_recording(rest, QStringLiteral("fuzz"), r, error)) check_consistent(r);
  } else {
    round_trip(rest);
  }
  return 0;
}
