#pragma once
// Scenario presets: the scenario files of resources/scenarios (*.json), listed for the Presets menu.
// Searched, first existing directory wins:
//   $SMC_SCENARIOS_DIR                                  (override, e.g. for a user's own set)
//   <executable dir>/../share/smc-workbench/scenarios   (installed: cmake --install)
//   SMC_SOURCE_SCENARIOS_DIR                            (compile definition: the source tree's
//                                                        resources/scenarios, for development)
#include <QString>
#include <QStringList>
#include <vector>

namespace smc::ui {

struct Preset {
  QString name;         ///< file name without .json, e.g. "paper-dcload"
  QString path;
  QString description;  ///< the document's "description" (empty if none or unreadable)
};

QStringList preset_search_dirs();
/// The directory presets come from (empty when none exists).
QString presets_dir();
/// The presets of presets_dir(), sorted by name.
std::vector<Preset> list_presets();

}  // namespace smc::ui
