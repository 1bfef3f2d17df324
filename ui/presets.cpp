#include "ui/presets.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <nlohmann/json.hpp>

namespace smc::ui {

QStringList preset_search_dirs() {
  QStringList dirs;
  if (const QString env = qEnvironmentVariable("SMC_SCENARIOS_DIR"); !env.isEmpty()) dirs << env;
  dirs << QDir(QCoreApplication::applicationDirPath()).filePath("../share/smc-workbench/scenarios");
#ifdef SMC_SOURCE_SCENARIOS_DIR
  dirs << QStringLiteral(SMC_SOURCE_SCENARIOS_DIR);
#endif
  return dirs;
}

QString presets_dir() {
  for (const QString& d : preset_search_dirs())
    if (QDir dir(d); dir.exists() && !dir.entryList({"*.json"}, QDir::Files).isEmpty())
      return dir.canonicalPath();
  return {};
}

std::vector<Preset> list_presets() {
  std::vector<Preset> out;
  const QString d = presets_dir();
  if (d.isEmpty()) return out;
  const QDir dir(d);
  for (const QString& f : dir.entryList({"*.json"}, QDir::Files, QDir::Name)) {
    Preset p{f.chopped(5), dir.filePath(f), {}};
    QFile file(p.path);
    if (file.open(QIODevice::ReadOnly)) {
      // A preset that does not parse still appears (opening it gives the scenario reader's message).
      const auto j = nlohmann::json::parse(file.readAll().toStdString(), nullptr, false);
      if (j.is_object() && j.contains("description") && j["description"].is_string())
        p.description = QString::fromStdString(j["description"].get<std::string>());
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace smc::ui
