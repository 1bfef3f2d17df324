#include "ui/presets.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <nlohmann/json.hpp>

namespace smc::ui {

namespace {

QStringList search_dirs(const char* env_var, const char* installed, const char* source_dir) {
  QStringList dirs;
  if (const QString env = qEnvironmentVariable(env_var); !env.isEmpty()) dirs << env;
  dirs << QDir(QCoreApplication::applicationDirPath())
              .filePath(QString("../share/smc-workbench/") + installed);
  if (source_dir != nullptr) dirs << QString::fromUtf8(source_dir);
  return dirs;
}

QString first_dir_with_json(const QStringList& dirs) {
  for (const QString& d : dirs)
    if (QDir dir(d); dir.exists() && !dir.entryList({"*.json"}, QDir::Files).isEmpty())
      return dir.canonicalPath();
  return {};
}

std::vector<Preset> list_json_in(const QString& d) {
  std::vector<Preset> out;
  if (d.isEmpty()) return out;
  const QDir dir(d);
  for (const QString& f : dir.entryList({"*.json"}, QDir::Files, QDir::Name)) {
    Preset p{f.chopped(5), dir.filePath(f), {}};
    QFile file(p.path);
    if (file.open(QIODevice::ReadOnly)) {
      // A preset that does not parse still appears (opening it gives the reader's message).
      const auto j = nlohmann::json::parse(file.readAll().toStdString(), nullptr, false);
      if (j.is_object() && j.contains("description") && j["description"].is_string())
        p.description = QString::fromStdString(j["description"].get<std::string>());
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

QStringList preset_search_dirs() {
#ifdef SMC_SOURCE_SCENARIOS_DIR
  return search_dirs("SMC_SCENARIOS_DIR", "scenarios", SMC_SOURCE_SCENARIOS_DIR);
#else
  return search_dirs("SMC_SCENARIOS_DIR", "scenarios", nullptr);
#endif
}

QString presets_dir() {
  return first_dir_with_json(preset_search_dirs());
}

std::vector<Preset> list_presets() {
  return list_json_in(presets_dir());
}

QStringList sweep_preset_search_dirs() {
#ifdef SMC_SOURCE_SWEEPS_DIR
  return search_dirs("SMC_SWEEPS_DIR", "sweeps", SMC_SOURCE_SWEEPS_DIR);
#else
  return search_dirs("SMC_SWEEPS_DIR", "sweeps", nullptr);
#endif
}

std::vector<Preset> list_sweep_presets() {
  return list_json_in(first_dir_with_json(sweep_preset_search_dirs()));
}

QStringList tune_preset_search_dirs() {
#ifdef SMC_SOURCE_TUNES_DIR
  return search_dirs("SMC_TUNES_DIR", "tunes", SMC_SOURCE_TUNES_DIR);
#else
  return search_dirs("SMC_TUNES_DIR", "tunes", nullptr);
#endif
}

std::vector<Preset> list_tune_presets() {
  return list_json_in(first_dir_with_json(tune_preset_search_dirs()));
}

}  // namespace smc::ui
