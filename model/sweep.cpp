// Running a sweep: points on worker threads, rows handed over in point order (a reorder window), and
// the sweep folder's files (model/sweep.h).
#include "model/sweep.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include <unistd.h>

#include "io/csv.h"
#include "io/file.h"
#include "model/scenario_io.h"

namespace smc::model {

using nlohmann::json;
namespace fs = std::filesystem;

std::size_t run_points(const SweepSpec& spec, std::size_t first, std::size_t stride, unsigned jobs,
                       const std::atomic<bool>* stop,
                       const std::function<bool(std::size_t, const PointResult&)>& on_result) {
  const std::size_t all = spec.point_count();
  if (stride == 0 || first >= all) return 0;
  const std::size_t n = (all - first + stride - 1) / stride;  // points in the sequence
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, n));
  // Results wait here for their turn; a worker takes a point only within the window past the next
  // point to hand over, so memory stays flat in the number of points.
  const std::size_t window = 16 * static_cast<std::size_t>(jobs);
  std::mutex mu;
  std::condition_variable produced, consumed;
  std::map<std::size_t, PointResult> ready;
  std::size_t next = 0, delivered = 0;
  unsigned running = jobs;
  bool abort = false;
  const auto stopping = [&] { return abort || (stop != nullptr && stop->load(std::memory_order_relaxed)); };

  // Without shards a worker takes the controllers of one plant together (they are neighbours in the
  // point order), so its thread builds that plant's tables once (model/exp_stepper.h).
  const std::size_t chunk = stride == 1 ? std::min(spec.controllers.size(), window) : 1;
  const auto worker = [&] {
    for (bool more = true; more;) {
      std::size_t seq = 0, end = 0;
      {
        std::unique_lock lock(mu);
        consumed.wait(lock, [&] { return stopping() || next >= n || next < delivered + window; });
        if (stopping() || next >= n) break;
        seq = next;
        end = next = std::min(n, next + chunk);
      }
      for (; more && seq < end; ++seq) {
        PointResult r = run_point(spec, first + seq * stride, stop);
        // A run cut short by the stop request is no result: it is run again on --resume.
        if (r.report.outcome.end == RunOutcome::End::stopped) {
          more = false;
          break;
        }
        std::lock_guard lock(mu);
        ready.emplace(seq, std::move(r));
        produced.notify_one();
      }
    }
    std::lock_guard lock(mu);
    --running;
    produced.notify_one();
    consumed.notify_all();  // a worker waiting for the window sees the stop too
  };
  std::vector<std::thread> threads;
  threads.reserve(jobs);
  for (unsigned j = 0; j < jobs; ++j) threads.emplace_back(worker);

  while (delivered < n) {
    PointResult r;
    {
      std::unique_lock lock(mu);
      produced.wait(lock, [&] { return ready.count(delivered) != 0 || running == 0; });
      const auto it = ready.find(delivered);
      if (it == ready.end()) break;  // every worker has stopped: a gap, nothing more in order
      r = std::move(it->second);
      ready.erase(it);
    }
    const bool more = on_result(first + delivered * stride, r);
    std::lock_guard lock(mu);
    ++delivered;
    if (!more) abort = true;
    consumed.notify_all();
    if (abort) break;
  }
  {
    std::lock_guard lock(mu);
    abort = true;
    consumed.notify_all();
  }
  for (auto& t : threads) t.join();
  return delivered;
}

namespace {

constexpr const char* kRunFormat = "smc-workbench-sweep-run";

std::size_t shard_points(std::size_t total, std::size_t index, std::size_t count) {
  return index < total ? (total - index + count - 1) / count : 0;
}

std::string sweep_json(const SweepSpec& spec, const std::string& hash, const SweepOptions& o, unsigned jobs,
                       const SweepSummary& s, const char* status, double rate) {
  json counts = json::object();
  for (int i = 0; i < 5; ++i) counts[point_status_name(static_cast<PointStatus>(i))] = s.counts[i];
  const json doc = {{"format", kRunFormat},
                    {"version", 1},
                    {"project_version", o.project_version},
                    {"status", status},
                    {"spec_hash", hash},
                    {"shard", {{"index", o.shard_index}, {"count", o.shard_count}}},
                    {"points", {{"total", spec.point_count()}, {"shard", s.total}, {"done", s.done}}},
                    {"counts", counts},
                    {"jobs", jobs},
                    {"resumed_rows", s.resumed},
                    {"wall_time_s", s.wall_s},
                    {"runs_per_s", rate},
                    {"spec", sweep_spec_canonical(spec)}};
  return doc.dump(2) + "\n";
}

// The kept prefix of an interrupted results.csv: complete rows of the expected indices, in order.
struct Kept {
  std::size_t rows = 0, bytes = 0;
  std::size_t counts[5] = {};
};

Kept complete_rows(const std::string& text, const std::string& header, std::size_t status_column,
                   std::size_t first, std::size_t stride, std::size_t n) {
  Kept k;
  if (text.compare(0, header.size(), header) != 0) return k;
  k.bytes = header.size();
  std::size_t pos = header.size();
  io::CsvRecord rec;
  const std::size_t columns = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  while (k.rows < n) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a torn last line
    const std::string_view line(text.data() + pos, nl + 1 - pos);
    io::CsvReader reader(line);
    std::uint64_t index = 0;
    if (!reader.next(rec) || rec.fields.size() != columns || !io::parse_u64(rec.fields[0], index) ||
        index != first + k.rows * stride)
      break;
    int status = -1;
    for (int i = 0; i < 5; ++i)
      if (rec.fields[status_column] == point_status_name(static_cast<PointStatus>(i))) status = i;
    if (status < 0) break;
    ++k.counts[status];
    ++k.rows;
    pos = nl + 1;
    k.bytes = pos;
  }
  return k;
}

}  // namespace

std::variant<SweepRunInfo, std::string> read_sweep_info(const std::string& dir) {
  const fs::path path = fs::path(dir) / "sweep.json";
  std::string text, error;
  if (!io::read_file(path, text, error, kMaxScenarioFileBytes)) return error;
  try {
    const json doc = json::parse(text);
    if (!doc.is_object() || doc.value("format", "") != kRunFormat)
      return io::quoted(path.string()) + " is not a sweep's sweep.json";
    SweepRunInfo info;
    info.spec_hash = doc.at("spec_hash").get<std::string>();
    info.status = doc.at("status").get<std::string>();
    info.shard_index = doc.at("shard").at("index").get<std::size_t>();
    info.shard_count = doc.at("shard").at("count").get<std::size_t>();
    info.total = doc.at("points").at("total").get<std::size_t>();
    info.shard_points = doc.at("points").at("shard").get<std::size_t>();
    info.done = doc.at("points").at("done").get<std::size_t>();
    info.spec_json = doc.at("spec").dump();
    return info;
  } catch (const std::exception& e) {
    return io::quoted(path.string()) + " cannot be read (" + e.what() + ")";
  }
}

std::variant<SweepSpec, std::string> sweep_spec_of_dir(const std::string& dir) {
  auto info = read_sweep_info(dir);
  if (auto* e = std::get_if<std::string>(&info)) return *e;
  auto spec = sweep_spec_from_json(std::get<SweepRunInfo>(info).spec_json, dir);
  if (auto* e = std::get_if<std::string>(&spec)) return dir + "/sweep.json: spec: " + *e;
  return spec;
}

SweepSummary run_sweep(const SweepSpec& spec, const SweepOptions& o) {
  SweepSummary sum;
  const auto t0 = std::chrono::steady_clock::now();
  if (o.shard_count == 0 || o.shard_index >= o.shard_count) {
    sum.error = "--shard I/N needs 0 <= I < N (got " + std::to_string(o.shard_index) + "/" +
                std::to_string(o.shard_count) + ")";
    return sum;
  }
  const unsigned jobs = o.jobs != 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const fs::path dir(o.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    sum.error = "cannot create '" + o.out_dir + "': " + ec.message();
    return sum;
  }
  const std::string hash = sweep_spec_hash(spec);
  const std::string header = sweep_csv_header(spec);
  const std::size_t first = o.shard_index, stride = o.shard_count;
  sum.total = shard_points(spec.point_count(), first, stride);
  const fs::path csv_path = dir / "results.csv";

  // What the folder holds already.
  auto prior = read_sweep_info(o.out_dir);
  const auto* info = std::get_if<SweepRunInfo>(&prior);
  const bool same = info != nullptr && info->spec_hash == hash && info->shard_index == o.shard_index &&
                    info->shard_count == o.shard_count;
  if (o.resume && !same) {
    sum.error = info == nullptr
                    ? "nothing to resume in '" + o.out_dir + "' (" + std::get<std::string>(prior) + ")"
                    : io::quoted(o.out_dir) + " holds a sweep of another spec or shard (spec hash " +
                          info->spec_hash + ", shard " + std::to_string(info->shard_index) + "/" +
                          std::to_string(info->shard_count) + "); it cannot be resumed with this one";
    return sum;
  }
  if (!o.resume && same && info->status != "complete") {
    sum.error = io::quoted(o.out_dir) + " holds an unfinished run of this sweep (" +
                std::to_string(info->done) + " of " + std::to_string(info->shard_points) +
                " points): add --resume to finish it, or remove the folder";
    return sum;
  }
  Kept kept;
  if (o.resume) {
    std::string text, error;
    if (io::read_file(csv_path, text, error))
      kept = complete_rows(text, header, 2 + spec.axes.size(), first, stride, sum.total);
    if (kept.rows == 0) kept.bytes = 0;
  }
  sum.resumed = sum.done = kept.rows;
  std::copy(std::begin(kept.counts), std::end(kept.counts), std::begin(sum.counts));

  if (auto e = io::write_file_atomic(dir / "base.json", scenario_to_json(spec.base)); !e.empty()) {
    sum.error = e;
    return sum;
  }
  if (auto e = io::write_file_atomic(dir / "sweep.json", sweep_json(spec, hash, o, jobs, sum, "running", 0));
      !e.empty()) {
    sum.error = e;
    return sum;
  }
  // results.csv: the kept rows (cut after the last complete one) or a new file with the header.
  std::FILE* f = nullptr;
  if (kept.bytes > 0) {
    fs::resize_file(csv_path, kept.bytes, ec);
    if (!ec) f = std::fopen(csv_path.c_str(), "ab");
  } else {
    f = std::fopen(csv_path.c_str(), "wb");
    if (f != nullptr && std::fputs(header.c_str(), f) < 0) ec = std::make_error_code(std::errc::io_error);
  }
  if (f == nullptr || ec) {
    sum.error = "cannot write " + io::quoted(csv_path.string()) + (ec ? ": " + ec.message() : "");
    if (f != nullptr) std::fclose(f);
    return sum;
  }

  std::string buffer;
  bool write_failed = false;
  auto last_flush = std::chrono::steady_clock::now(), last_progress = last_flush;
  const auto flush = [&] {
    if (!buffer.empty() && std::fwrite(buffer.data(), 1, buffer.size(), f) != buffer.size())
      write_failed = true;
    buffer.clear();
    if (std::fflush(f) != 0) write_failed = true;
  };
  const auto progress = [&](std::chrono::steady_clock::time_point now) {
    if (o.progress)
      o.progress(
          {sum.done, sum.total, sum.done - sum.resumed, std::chrono::duration<double>(now - t0).count()});
  };
  run_points(spec, first + kept.rows * stride, stride, jobs, o.stop,
             [&](std::size_t k, const PointResult& r) {
               buffer += sweep_csv_row(spec, sweep_point(spec, k), r);
               ++sum.counts[static_cast<int>(r.status)];
               ++sum.done;
               const auto now = std::chrono::steady_clock::now();
               if (buffer.size() > (1u << 16) || now - last_flush > std::chrono::milliseconds(500)) {
                 flush();
                 last_flush = now;
               }
               if (now - last_progress > std::chrono::milliseconds(200)) {
                 progress(now);
                 last_progress = now;
               }
               return !write_failed;
             });
  flush();
  if (::fsync(fileno(f)) != 0) write_failed = true;
  if (std::fclose(f) != 0) write_failed = true;
  const auto t1 = std::chrono::steady_clock::now();
  sum.wall_s = std::chrono::duration<double>(t1 - t0).count();
  progress(t1);
  sum.interrupted = sum.done < sum.total;
  if (write_failed) sum.error = "cannot write '" + csv_path.string() + "' (disk full?)";
  const double rate = sum.wall_s > 0 ? static_cast<double>(sum.done - sum.resumed) / sum.wall_s : 0.0;
  if (auto e = io::write_file_atomic(
          dir / "sweep.json",
          sweep_json(spec, hash, o, jobs, sum, sum.interrupted ? "interrupted" : "complete", rate));
      !e.empty() && sum.error.empty())
    sum.error = e;
  return sum;
}

}  // namespace smc::model
