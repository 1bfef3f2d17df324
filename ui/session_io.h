#pragma once
// Session files: a versioned document ("format": "smc-workbench-session", "version": 2), through
// nlohmann::json (one JSON library; the scenario is model/scenario_io.h's document as a value).
//
//   { "format": "smc-workbench-session", "version": 2,
//     "scenario": {scenario document of model/scenario_io.h},          <- the scenario panel
//     "runs": [ { "name", "colour": "#rrggbb", "visible", "baseline",
//                 "scenario": {...},                                   <- regeneration recipe
//                 "data": { "t": bytes, "theta_ref": bytes, ..., "flags": bytes } (optional) } ],
//     "view": { "t_lo_s", "t_hi_s", "tab", "cursor_a_s", "cursor_b_s", "frozen" } }
//
// Encoding (version 2): a session with run data is CBOR (RFC 8949, nlohmann::json::to_cbor) after the
// 3-byte self-describe tag d9 d9 f7; each data column is a byte string of little-endian doubles
// (flags: little-endian uint32), 8 bytes a value instead of about 20 as JSON text. A session without
// data is indented JSON text. Version 1 files (JSON text, data columns as arrays of numbers) still
// open; either encoding may hold either column form.
// A run without "data" is re-simulated on open (the simulation is deterministic). A corrupt or
// truncated file, a wrong format or a newer version gives an error message, never a crash.
#include <QByteArray>
#include <QColor>
#include <QString>
#include <variant>
#include <vector>

#include "model/sample.h"
#include "model/scenario.h"

namespace smc::ui {

inline constexpr int kSessionFormatVersion = 2;
/// Largest session file read (checked before reading; a version-1 file's DOM is about its size again).
inline constexpr qint64 kMaxSessionFileBytes = qint64(128) << 20;
/// Longest run name and end reason kept from a file (model::kMaxNameChars is the scenario's).
inline constexpr qsizetype kMaxRunNameChars = 200;
inline constexpr qsizetype kMaxEndReasonChars = 1000;

struct SessionRun {
  QString name;
  QColor colour;
  bool visible = true;
  bool baseline = false;
  model::Scenario scenario;
  bool has_data = false;
  std::vector<model::Sample> samples;
  bool hardware = false;  ///< recorded on a target: saved with its data always (it cannot be re-simulated)
  QString end_reason;     ///< e.g. "link lost: ..." for a hardware run that did not complete
};

struct ViewState {
  double t_lo_s = 0.0, t_hi_s = 1.0;
  int tab = 0;
  double cursor_a_s = 0.0, cursor_b_s = 0.0;
  bool frozen = false;
};

struct Session {
  model::Scenario scenario;
  std::vector<SessionRun> runs;
  ViewState view;
};

/// The file's bytes (see above); `with_data` false keeps only hardware runs' data.
QByteArray session_to_bytes(const Session& s, bool with_data);
/// Reads either encoding and version 1 or 2; an error names the member ("runs[2].name") and the rule.
std::variant<Session, QString> session_from_bytes(const QByteArray& bytes);
QString save_session_file(const QString& path, const Session& s, bool with_data);
std::variant<Session, QString> load_session_file(const QString& path);

}  // namespace smc::ui
