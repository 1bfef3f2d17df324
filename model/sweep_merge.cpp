// Joining shards (`smc-sim merge`): the rows of N shards of one spec, interleaved back into point order,
// give exactly the results.csv a single run writes (model/sweep.h).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "io/csv.h"
#include "io/file.h"
#include "model/scenario_io.h"
#include "model/sweep.h"

namespace smc::model {

namespace fs = std::filesystem;
using nlohmann::json;

std::string merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                         const char* project_version) {
  if (dirs.empty()) return "merge needs at least one sweep folder";
  std::vector<SweepRunInfo> infos;
  for (const auto& d : dirs) {
    auto info = read_sweep_info(d);
    if (auto* e = std::get_if<std::string>(&info)) return *e;
    infos.push_back(std::get<SweepRunInfo>(std::move(info)));
  }
  const SweepRunInfo& ref = infos.front();
  const std::size_t n = ref.shard_count;
  std::vector<int> owner(n, -1);
  for (std::size_t i = 0; i < infos.size(); ++i) {
    const auto& in = infos[i];
    if (in.spec_hash != ref.spec_hash)
      return io::quoted(dirs[i]) + " is a sweep of another spec (spec hash " + in.spec_hash + ", '" +
             dirs[0] + "' has " + ref.spec_hash + "): shards of different specs cannot be merged";
    if (in.shard_count != n)
      return io::quoted(dirs[i]) + " is shard " + std::to_string(in.shard_index) + "/" +
             std::to_string(in.shard_count) + ", '" + dirs[0] + "' one of " + std::to_string(n) + " shards";
    if (owner[in.shard_index] >= 0)
      return "shard " + std::to_string(in.shard_index) + "/" + std::to_string(n) + " is given twice ('" +
             dirs[static_cast<std::size_t>(owner[in.shard_index])] + "' and '" + dirs[i] + "')";
    owner[in.shard_index] = static_cast<int>(i);
    if (in.status != "complete" || in.done != in.shard_points)
      return io::quoted(dirs[i]) + " is unfinished (" + std::to_string(in.done) + " of " +
             std::to_string(in.shard_points) + " points): finish it with smc-sim sweep ... --shard " +
             std::to_string(in.shard_index) + "/" + std::to_string(n) + " --resume";
    std::error_code ec;
    if (fs::equivalent(dirs[i], out_dir, ec))
      return "--out must not be one of the shards ('" + dirs[i] + "')";
  }
  for (std::size_t s = 0; s < n; ++s)
    if (owner[s] < 0) return "shard " + std::to_string(s) + "/" + std::to_string(n) + " is missing";

  auto spec_or = sweep_spec_of_dir(dirs[0]);
  if (auto* e = std::get_if<std::string>(&spec_or)) return *e;
  const SweepSpec& spec = std::get<SweepSpec>(spec_or);
  const std::string header = sweep_csv_header(spec);
  const std::size_t status_column = 2 + spec.axes.size();

  std::vector<std::ifstream> in(n);
  for (std::size_t s = 0; s < n; ++s) {
    const fs::path p = fs::path(dirs[static_cast<std::size_t>(owner[s])]) / "results.csv";
    in[s].open(p, std::ios::binary);
    std::string line;
    if (!in[s] || !std::getline(in[s], line) || line + "\n" != header)
      return io::quoted(p.string()) + " does not start with the header of this spec";
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return "cannot create '" + out_dir + "': " + ec.message();
  const fs::path out = fs::path(out_dir) / "results.csv", tmp = out.string() + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return "cannot write '" + tmp.string() + "'";
  bool ok = std::fputs(header.c_str(), f) >= 0;
  std::size_t counts[5] = {};
  std::string line;
  io::CsvRecord rec;
  for (std::size_t k = 0; ok && k < ref.total; ++k) {
    const std::size_t s = k % n;
    const fs::path p = fs::path(dirs[static_cast<std::size_t>(owner[s])]) / "results.csv";
    if (!std::getline(in[s], line)) {
      std::fclose(f);
      fs::remove(tmp, ec);
      return io::quoted(p.string()) + " ends before point " + std::to_string(k);
    }
    io::CsvReader reader(line);
    std::uint64_t index = 0;
    if (!reader.next(rec) || rec.fields.size() <= status_column || !io::parse_u64(rec.fields[0], index) ||
        index != k) {
      std::fclose(f);
      fs::remove(tmp, ec);
      return io::quoted(p.string()) + ": the row of point " + std::to_string(k) + " is missing or damaged";
    }
    for (int i = 0; i < 5; ++i)
      if (rec.fields[status_column] == point_status_name(static_cast<PointStatus>(i))) ++counts[i];
    line += '\n';
    ok = std::fputs(line.c_str(), f) >= 0;
  }
  ok = std::fflush(f) == 0 && ok;
  ok = std::fclose(f) == 0 && ok;
  if (!ok || std::rename(tmp.c_str(), out.c_str()) != 0) return "cannot write '" + out.string() + "'";

  if (auto e = io::write_file_atomic(fs::path(out_dir) / "base.json", scenario_to_json(spec.base));
      !e.empty())
    return e;
  json c = json::object();
  for (int i = 0; i < 5; ++i) c[point_status_name(static_cast<PointStatus>(i))] = counts[i];
  json sources = json::array();
  for (const auto& d : dirs) sources.push_back(d);
  const json doc = {{"format", "smc-workbench-sweep-run"},
                    {"version", 1},
                    {"project_version", project_version},
                    {"status", "complete"},
                    {"spec_hash", ref.spec_hash},
                    {"shard", {{"index", 0}, {"count", 1}}},
                    {"points", {{"total", ref.total}, {"shard", ref.total}, {"done", ref.total}}},
                    {"counts", c},
                    {"merged_from", sources},
                    {"spec", sweep_spec_canonical(spec)}};
  return io::write_file_atomic(fs::path(out_dir) / "sweep.json", doc.dump(2) + "\n");
}

}  // namespace smc::model
