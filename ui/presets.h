#pragma once
// Presets: the scenario files of resources/scenarios (*.json), listed for the Presets menu, and the
// sweep specs of resources/sweeps, listed in the Sweep dock. Searched, first existing directory wins:
//   $SMC_SCENARIOS_DIR / $SMC_SWEEPS_DIR                          (override, e.g. for a user's own set)
//   <executable dir>/../share/smc-workbench/scenarios | sweeps    (installed: cmake --install)
//   SMC_SOURCE_SCENARIOS_DIR / SMC_SOURCE_SWEEPS_DIR              (compile definitions: the source
//                                                                  tree's resources, for development)
#include <QString>
#include <QStringList>
#include <vector>

namespace smc::ui {

struct Preset {
  QString name;  ///< file name without .json, e.g. "paper-dcload"
  QString path;
  QString description;  ///< the document's "description" (empty if none or unreadable)
};

QStringList preset_search_dirs();
/// The directory presets come from (empty when none exists).
QString presets_dir();
/// The presets of presets_dir(), sorted by name.
std::vector<Preset> list_presets();

QStringList sweep_preset_search_dirs();
/// The sweep presets (resources/sweeps), sorted by name.
std::vector<Preset> list_sweep_presets();
QStringList tune_preset_search_dirs();
/// The tuning presets (resources/tunes; $SMC_TUNES_DIR overrides), sorted by name.
std::vector<Preset> list_tune_presets();

}  // namespace smc::ui
