#pragma once
// Session files: versioned JSON ("format": "smc-workbench-session", "version": 1).
//
//   { "format": "smc-workbench-session", "version": 1,
//     "scenario": {scenario document of model/scenario_io.h},          <- the scenario panel
//     "runs": [ { "name", "colour": "#rrggbb", "visible", "baseline",
//                 "scenario": {...},                                   <- regeneration recipe
//                 "data": { "t": [...], "theta_ref": [...], ..., "flags": [...] } (optional) } ],
//     "view": { "t_lo_s", "t_hi_s", "tab", "cursor_a_s", "cursor_b_s", "frozen" } }
//
// A run without "data" is re-simulated on open (the simulation is deterministic). A corrupt file,
// a wrong format or a newer version gives an error message, never a crash.
#include <QByteArray>
#include <QColor>
#include <QString>
#include <variant>
#include <vector>

#include "model/sample.h"
#include "model/scenario.h"

namespace smc::ui {

inline constexpr int kSessionFormatVersion = 1;
/// Largest session file read (checked before reading; parsing takes about 3 times the file's size).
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

QByteArray session_to_json(const Session& s, bool with_data);
std::variant<Session, QString> session_from_json(const QByteArray& bytes);
QString save_session_file(const QString& path, const Session& s, bool with_data);
std::variant<Session, QString> load_session_file(const QString& path);

}  // namespace smc::ui
