#pragma once
// Recording of a hardware run, written as the telemetry arrives so that a crash of the host or a
// disconnect loses at most the last second: every block is written at once (stdio buffer) and the
// file is flushed to the kernel and fdatasync'ed whenever a second has passed since the last flush
// (at 900 ms, checked every 10 ms; flush_if_due() is also called from the link's timer, so an idle link
// flushes too).
//
// Format 2 (CSV, like the simulator's samples.csv):
//   # smc-workbench hardware recording, format 2, firmware "smc-target 0.2.0", tick_Hz 5000, first_tick 12345
//     [, more fields: a capture adds , capture 1, trigger "theta_ref rising 0.5", pre 100, post 400]
//   tick,t [s],theta_ref [rad],theta [rad],...       <- one column per telemetry channel
//   12345,0.0000000,0.1,...                          <- t = (tick - first_tick) / tick_Hz
//   # end "completed", confirmed 1, samples_expected 10000, samples_received 10000, samples_missing 0,
//     frames_expected 477, frames_lost 0, last_tick 22344      <- one line, when the run ended
// first_tick is the run's first sample (the target's), so a lost first frame does not move t = 0; the
// end line is the run's accounting (RunSummary); a file without it was cut short (crash, kill).
// Format 1 (no "format", no first_tick, no end line; t = 0 at the first row) is still read.
// The firmware id is the body of a JSON string (\" \\ \n \uXXXX escaped; UTF-8 as it is); a column
// header holding a comma, quote, '#', line break or outer blanks is quoted as RFC 4180 ("a,b [V]", ""
// for a quote; io/csv.h reads and writes the rows); the
// unit is what follows the header's last " [", so " [" in a unit is written " (" (recorded_unit()).
// Values: the shortest decimal text that reads back to the same float32 (scale 1) or double.
// read_recording() parses such a file; a last line cut short by a crash is ignored (and reported).
// Space: open() refuses when the file system has less free space than the recording needs
// (bytes_per_row() x the expected samples when known, else kMinFreeReserve); a write error during
// the recording (disk full) closes it with error() set, and the rows written before stay readable.
#include <QByteArray>
#include <QString>
#include <QStringList>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace smc::hardware {

struct RecordedChannel {
  QString name;
  QString unit;
};

inline constexpr int kRecordingFormat = 2;

/// The last line of a format-2 recording: how the run ended and what was missing.
struct RecordingEnd {
  QString end;             ///< RunSummary::end
  bool confirmed = false;  ///< the target's RUN_END gave the counts
  std::uint64_t samples_expected = 0, samples_received = 0, samples_missing = 0;
  std::uint64_t frames_expected = 0, frames_lost = 0;
  std::uint64_t last_tick = 0;
  friend bool operator==(const RecordingEnd&, const RecordingEnd&) = default;
};

class TelemetryRecorder {
 public:
  /// Free space required when the number of samples is not known (a run until stop).
  static constexpr std::uint64_t kMinFreeReserve = 64ull << 20;
  /// Upper estimate of one row: tick and t, then up to 16 characters per channel.
  static constexpr std::uint64_t bytes_per_row(std::size_t channels) { return 40 + 16 * channels; }

  TelemetryRecorder() = default;
  ~TelemetryRecorder() { close(); }
  TelemetryRecorder(const TelemetryRecorder&) = delete;
  TelemetryRecorder& operator=(const TelemetryRecorder&) = delete;

  /// Creates (truncates) the file and writes the header; false with error() set on failure.
  /// `first_tick`: the run's first sample, t = 0. `expected_samples`: 0 when unknown. Refuses (false,
  /// error() naming the free and the needed bytes) when the file system has too little free space.
  /// `note`: more "key value" fields for the first line after first_tick (a capture's trigger; the
  /// reader skips them, so every reader of format 2 reads the file).
  bool open(const QString& path, const std::vector<RecordedChannel>& channels, std::uint32_t tick_Hz,
            const QString& firmware_id, std::uint64_t first_tick, std::uint64_t expected_samples = 0,
            const QString& note = {});
  /// Writes the end line (call once, before close()).
  void write_end(const RecordingEnd& end);
  /// Appends samples: sample i at tick first_tick + i * decimation, values sample-major. A write
  /// error closes the recording (is_open() false, error() says why and how many rows it holds).
  void append(std::uint64_t first_tick, std::uint32_t decimation, std::size_t channel_count,
              std::size_t sample_count, const float* values, const float* scales);
  /// Flushes if a second has passed since the last flush (now_ms: a monotonic clock).
  void flush_if_due(qint64 now_ms);
  void flush();
  void close();
  bool is_open() const { return f_ != nullptr; }
  const QString& path() const { return path_; }
  const QString& error() const { return error_; }
  std::uint64_t rows() const { return rows_; }

 private:
  void check_write_error();
  std::FILE* f_ = nullptr;
  QString path_;
  QString error_;
  std::uint32_t tick_Hz_ = 1;
  std::uint64_t t0_tick_ = 0;
  std::uint64_t rows_ = 0;
  qint64 last_flush_ms_ = -1;
  std::string row_;  // append()'s text, reused
};

/// The unit as a recording's header holds it: " [" becomes " (" (which the reader could not split).
QString recorded_unit(const QString& unit);

struct Recording {
  int format = 0;  ///< 1 or 2
  QString firmware_id;
  std::uint32_t tick_Hz = 0;
  std::optional<std::uint64_t> first_tick;  ///< format 2: t = 0 (format 1: the first row)
  std::optional<RecordingEnd> end;          ///< format 2, the run ended: its accounting
  std::vector<RecordedChannel> channels;
  std::vector<std::uint64_t> ticks;
  std::vector<double> t_s;
  std::vector<std::vector<double>> columns;  ///< columns[c][row]
  bool truncated_last_line = false;          ///< a partial last line (crash mid-write) was skipped
};

/// Parses a recording; on failure returns false with `error` naming the line and the problem.
bool read_recording(const QString& path, Recording& out, QString& error);
/// The same over the file's bytes (`path` names it in messages).
bool parse_recording(const QByteArray& bytes, const QString& path, Recording& out, QString& error);

}  // namespace smc::hardware
