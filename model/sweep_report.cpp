#include "model/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string_view>

#include "io/csv.h"
#include "io/file.h"
#include "model/metrics.h"

namespace smc::model {

namespace {

bool larger_is_worse(std::size_t metric) {
  return std::string_view(kMetricFields[metric].key) != "time_in_boundary_s";
}

// Nearest rank: the smallest value with at least q of the values at or below it.
double quantile(const std::vector<double>& sorted, double q) {
  const auto n = sorted.size();
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
  return sorted[std::min(n - 1, rank == 0 ? 0 : rank - 1)];
}

MetricDistribution distribution(std::vector<double> v, bool larger_worse) {
  MetricDistribution d;
  d.n = v.size();
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  const auto n = v.size();
  d.median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  d.p95 = quantile(v, larger_worse ? 0.95 : 0.05);
  d.worst = larger_worse ? v.back() : v.front();
  return d;
}

int severity(PointStatus s) {
  return s == PointStatus::diverged || s == PointStatus::tripped ? 2 : s == PointStatus::untracked ? 1 : 0;
}

// A Markdown table cell: '|' escaped.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

std::variant<RobustReport, std::string> robust_report(const SweepSpec& spec, const std::string& dir) {
  const auto path = std::filesystem::path(dir) / "results.csv";
  std::string text, error;
  if (!io::read_file(path, text, error)) return error;
  io::CsvReader reader(text);
  io::CsvRecord rec;
  const std::string header = sweep_csv_header(spec);
  if (text.compare(0, header.size(), header) != 0 || !reader.next(rec))
    return io::quoted(path.string()) + " does not start with the header of this sweep's spec";
  const std::size_t columns = rec.fields.size(), n_axes = spec.axes.size();
  const std::size_t status_col = 2 + n_axes, metric_col = status_col + 3;

  RobustReport r;
  std::vector<std::vector<std::vector<double>>> values(
      spec.controllers.size(), std::vector<std::vector<double>>(std::size(kMetricFields)));
  for (const auto c : spec.controllers) {
    ControllerRobustness cr;
    cr.controller = c;
    r.controllers.push_back(cr);
  }
  std::vector<int> worst_severity(spec.controllers.size(), -1);
  while (reader.next(rec)) {
    const std::string where = io::quoted(path.string()) + " line " + std::to_string(rec.line);
    if (rec.fields.size() != columns)
      return where + ": " + std::to_string(rec.fields.size()) + " fields, not " + std::to_string(columns);
    std::uint64_t index = 0;
    if (!io::parse_u64(rec.fields[0], index) || index >= spec.point_count())
      return where + ": not a point index of this sweep";
    const SweepPoint p = sweep_point(spec, index);
    const auto ci = static_cast<std::size_t>(
        std::find(spec.controllers.begin(), spec.controllers.end(), p.controller) - spec.controllers.begin());
    int status = -1;
    for (int s = 0; s < 5; ++s)
      if (rec.fields[status_col] == point_status_name(static_cast<PointStatus>(s))) status = s;
    if (status < 0) return where + ": unknown status '" + rec.fields[status_col] + "'";
    auto& cr = r.controllers[ci];
    ++cr.points;
    ++cr.counts[status];
    ++r.rows;
    const auto st = static_cast<PointStatus>(status);
    if (st == PointStatus::invalid) continue;
    double m[std::size(kMetricFields)] = {};
    for (std::size_t k = 0; k < std::size(kMetricFields); ++k)
      if (!io::parse_number(rec.fields[metric_col + k], m[k]))
        return where + ": " + kMetricFields[k].key + " is not a number";
    if (st == PointStatus::tracked || st == PointStatus::untracked)
      for (std::size_t k = 0; k < std::size(kMetricFields); ++k) values[ci][k].push_back(m[k]);
    // The worst point: the most severe status, then the largest max |theta_err| (the first on a tie).
    const int sev = severity(st);
    if (!cr.has_worst || sev > worst_severity[ci] ||
        (sev == worst_severity[ci] && m[0] > cr.worst_theta_err_max_rad)) {
      cr.has_worst = true;
      worst_severity[ci] = sev;
      cr.worst_index = index;
      cr.worst_status = rec.fields[status_col];
      cr.worst_cause = rec.fields.back();
      cr.worst_theta_err_max_rad = m[0];
      cr.worst_values.assign(rec.fields.begin() + 2, rec.fields.begin() + static_cast<long>(status_col));
    }
  }
  if (reader.error()) return io::quoted(path.string()) + ": " + reader.error()->text();
  r.complete = r.rows == spec.point_count();
  for (std::size_t ci = 0; ci < r.controllers.size(); ++ci) {
    auto& cr = r.controllers[ci];
    cr.tracked_fraction = cr.points > 0
                              ? static_cast<double>(cr.counts[static_cast<int>(PointStatus::tracked)]) /
                                    static_cast<double>(cr.points)
                              : 0.0;
    for (std::size_t k = 0; k < std::size(kMetricFields); ++k)
      cr.metrics.push_back(distribution(std::move(values[ci][k]), larger_is_worse(k)));
  }
  return r;
}

std::string robust_markdown(const SweepSpec& spec, const RobustReport& r, const std::string& dir) {
  std::string md = "# Robustness report: " + spec.name + "\n\n";
  if (!spec.description.empty()) md += spec.description + "\n\n";
  md += std::to_string(spec.point_count()) + " points: " + std::to_string(spec.controllers.size()) +
        " controller(s) x " + std::to_string(spec.grid_size()) + " grid point(s) x " +
        std::to_string(spec.draws) + " draw(s), seed " + std::to_string(spec.seed) + "; estimates " +
        (spec.estimates_frozen    ? "nominal (the drive keeps the base plant's estimates)"
         : spec.estimates_nominal ? "as in the base scenario"
                                  : "following the plant") +
        ". From `" + dir + "/results.csv`" +
        (r.complete ? "" : " (INCOMPLETE: " + std::to_string(r.rows) + " rows)") + ".\n\n";
  if (!spec.axes.empty()) {
    md += "Axes: ";
    for (std::size_t i = 0; i < spec.axes.size(); ++i) {
      const auto& a = spec.axes[i];
      md += std::string(i ? ", " : "") + "`" + a.key.path() + "` (" +
            kAxisKindNames[static_cast<int>(a.kind)] + (a.relative ? ", relative" : "") + ")";
    }
    md += ".\n\n";
  }
  md += "| controller | points | tracked | untracked | diverged | tripped | invalid | tracked fraction |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.controllers) {
    md += std::string("| ") + control::controller_name(c.controller) + " | " + std::to_string(c.points);
    for (const auto n : c.counts) md += " | " + std::to_string(n);
    md += " | " + fmt(100.0 * c.tracked_fraction) + " % |\n";
  }
  md +=
      "\nDistributions over the points that ran to the end (tracked or untracked); p95: the value 95 % of "
      "them do at least as well as; worst: the worst value (for time in the boundary layer the smallest).\n";
  for (const auto& c : r.controllers) {
    md += std::string("\n## ") + control::controller_name(c.controller) + "\n\n";
    md += "| metric | unit | median | p95 | worst |\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < c.metrics.size(); ++k) {
      const auto& d = c.metrics[k];
      md += "| " + cell(kMetricFields[k].label) + " | " + kMetricFields[k].unit + " | " +
            (d.n ? fmt(d.median) + " | " + fmt(d.p95) + " | " + fmt(d.worst) : std::string("- | - | -")) +
            " |\n";
    }
    if (!c.has_worst) continue;
    md += "\nWorst point: #" + std::to_string(c.worst_index) + " (" + c.worst_status + ", max |theta_err| " +
          fmt(c.worst_theta_err_max_rad) + " rad)";
    for (std::size_t i = 0; i < spec.axes.size() && i < c.worst_values.size(); ++i)
      md += std::string(i ? ", " : ": ") + "`" + spec.axes[i].key.path() + "` = " + c.worst_values[i];
    md += c.worst_cause.empty() ? ".\n" : ". " + c.worst_cause + "\n";
    const SweepPoint p = sweep_point(spec, c.worst_index);
    md += "\n    " +
          point_command(spec, p, dir + "/base.json", dir + "/point-" + std::to_string(c.worst_index)) + "\n";
  }
  return md;
}

std::string robust_csv(const RobustReport& r) {
  std::string out;
  io::CsvWriter w(out);
  w.field("controller").field("points");
  for (int s = 0; s < 5; ++s) w.field(point_status_name(static_cast<PointStatus>(s)));
  w.field("tracked_fraction").field("worst_index");
  for (const auto& f : kMetricFields)
    w.field(std::string(f.key) + "_median")
        .field(std::string(f.key) + "_p95")
        .field(std::string(f.key) + "_worst");
  w.end_row();
  for (const auto& c : r.controllers) {
    w.field(control::controller_name(c.controller)).integer(static_cast<std::uint64_t>(c.points));
    for (const auto n : c.counts) w.integer(static_cast<std::uint64_t>(n));
    w.number(c.tracked_fraction);
    if (c.has_worst)
      w.integer(static_cast<std::uint64_t>(c.worst_index));
    else
      w.field("");
    for (const auto& d : c.metrics) {
      if (d.n == 0) {
        w.field("").field("").field("");
      } else {
        w.number(d.median).number(d.p95).number(d.worst);
      }
    }
    w.end_row();
  }
  return out;
}

}  // namespace smc::model
