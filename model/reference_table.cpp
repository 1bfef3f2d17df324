#include "model/reference_table.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <type_traits>

#include "io/csv.h"

namespace smc::model {

// The view points straight into the vectors; a float real_t would need real_t storage here.
static_assert(std::is_same_v<control::real_t, double>, "OwnedReferenceTable stores double columns");

control::ReferenceTable OwnedReferenceTable::view() const {
  control::ReferenceTable v;
  v.t_s = t.data();
  v.theta_rad = theta.data();
  v.omega_rad_per_s = omega.size() == t.size() ? omega.data() : nullptr;
  v.alpha_rad_per_s2 = alpha.size() == t.size() ? alpha.data() : nullptr;
  v.count = t.size();
  return v;
}

namespace {

constexpr const char* kColumnNames[4] = {"t [s]", "theta [rad]", "omega [rad/s]", "alpha [rad/s^2]"};

std::string at_line(std::size_t line, const std::string& what) {
  return "line " + std::to_string(line) + ": " + what;
}

std::string fmt(double v) {
  return io::format_number(v);
}

// 'text' (built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string).
std::string quoted(std::string_view text) {
  std::string q(1, '\'');
  q.append(text);
  q.push_back('\'');
  return q;
}

std::optional<double> parse_number(std::string_view s) {
  double v = 0.0;
  if (!io::parse_finite(s, v)) return std::nullopt;
  return v;
}

// Monotone-safe slopes: the second-order three-point slope at interior nodes, zero at local extrema of
// the data and limited to 3 min(|secant left|, |secant right|) (Hyman 1983); that box lies inside the
// Fritsch-Carlson monotonicity region, so the Hermite interpolant stays monotone wherever the data are.
// (A harmonic-mean PCHIP would be as safe but flattens the slope next to every extremum.)
std::vector<double> monotone_slopes(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> h(n - 1), delta(n - 1), d(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = t[i + 1] - t[i];
    delta[i] = (y[i + 1] - y[i]) / h[i];
  }
  if (n == 2) {
    d[0] = d[1] = delta[0];
    return d;
  }
  const auto limit = [](double s, double bound) { return std::clamp(s, -bound, bound); };
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (delta[k - 1] * delta[k] <= 0.0) continue;  // local extremum or flat: zero slope, no overshoot
    const double centred = (h[k] * delta[k - 1] + h[k - 1] * delta[k]) / (h[k - 1] + h[k]);
    d[k] = limit(centred, 3.0 * std::min(std::abs(delta[k - 1]), std::abs(delta[k])));
  }
  // Non-centred three-point ends, limited the same way so the end intervals stay monotone.
  const auto end_slope = [&limit](double h0, double h1, double d0, double d1) {
    const double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    return s * d0 <= 0.0 ? 0.0 : limit(s, 3.0 * std::abs(d0));
  };
  d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
  d[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  return d;
}

// Node accelerations of the cubic Hermite interpolant of (theta, omega): one-sided second derivatives
// 6 dy/h^2 - (4 m0 + 2 m1)/h (right of node i) and -6 dy/h^2 + (2 m0 + 4 m1)/h (left of node i+1).
std::vector<double> hermite_alpha(const std::vector<double>& t, const std::vector<double>& y,
                                  const std::vector<double>& w) {
  const std::size_t n = t.size();
  std::vector<double> a(n, 0.0);
  std::vector<int> sides(n, 0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    const double dy = y[i + 1] - y[i];
    a[i] += 6.0 * dy / (h * h) - (4.0 * w[i] + 2.0 * w[i + 1]) / h;
    a[i + 1] += -6.0 * dy / (h * h) + (2.0 * w[i] + 4.0 * w[i + 1]) / h;
    ++sides[i];
    ++sides[i + 1];
  }
  for (std::size_t i = 0; i < n; ++i) a[i] /= sides[i];
  return a;
}

// The mean-value check of the header: the first interval where y's increment is not explained by its
// derivative column dy, or nullopt.
std::optional<std::string> check_derivative(const std::vector<double>& t, const std::vector<double>& y,
                                            const std::vector<double>& dy,
                                            const std::vector<std::size_t>& lines, const char* y_name,
                                            const char* dy_name) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  const double range_tol = kTableRangeTol * (*hi - *lo);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double h = t[i + 1] - t[i];
    const double inc = y[i + 1] - y[i];
    const double motion = h * std::max({std::abs(dy[i]), std::abs(dy[i + 1]), std::abs(inc / h)});
    const double tol = kTableRelTol * motion + range_tol + 1e-12;
    const double low = h * std::min(dy[i], dy[i + 1]) - tol;
    const double high = h * std::max(dy[i], dy[i + 1]) + tol;
    if (inc < low || inc > high)
      return at_line(lines[i + 1], std::string(dy_name) + " is inconsistent with " + y_name + ": " + y_name +
                                       " changes by " + fmt(inc) + " from line " + std::to_string(lines[i]) +
                                       ", but " + dy_name + " over the interval allows only [" + fmt(low) +
                                       ", " + fmt(high) +
                                       "] (trapezoid rule: " + fmt(0.5 * h * (dy[i] + dy[i + 1])) + ")");
  }
  return std::nullopt;
}

constexpr double kColumnBounds[4] = {kTableMaxAbsTime_s, kTableMaxAbsTheta_rad, kTableMaxAbsOmega_rad_per_s,
                                     kTableMaxAbsAlpha_rad_per_s2};

std::string bound_text(std::size_t c) {
  return "[-" + fmt(kColumnBounds[c]) + ", " + fmt(kColumnBounds[c]) + "]";
}

// A derived column (c: 2 omega, 3 alpha) beyond its bound names the row where it is largest; the
// check is !(|v| <= bound) so that a NaN is refused too.
std::optional<std::string> check_derived(const std::vector<double>& v, std::size_t c,
                                         const std::vector<std::size_t>& lines) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(std::abs(v[i]) <= kColumnBounds[c]))
      return at_line(lines[i], std::string(c == 2 ? "omega" : "alpha") + " derived from the table is " +
                                   fmt(v[i]) + " " + (c == 2 ? "rad/s" : "rad/s^2") +
                                   ", outside the allowed " + bound_text(c) +
                                   ": space the rows further apart or give the column");
  return std::nullopt;
}

std::variant<OwnedReferenceTable, std::string> parse(std::string_view text) {
  OwnedReferenceTable tb;
  std::vector<std::size_t> lines;  // source line of each row
  std::size_t columns = 0;         // 0: not yet known
  std::size_t header_line = 0;
  bool first_content = true;
  io::CsvOptions opt;
  opt.separator = io::Separator::detect;
  opt.inline_comments = true;
  io::CsvReader reader(text, opt);
  io::CsvRecord rec;
  while (reader.next(rec)) {
    const std::size_t line_no = rec.line;
    const auto& fields = rec.fields;
    const bool is_header = first_content && !parse_number(fields.front());
    first_content = false;
    if (columns == 0 && (fields.size() < 2 || fields.size() > 4))
      return at_line(line_no, "found " + std::to_string(fields.size()) +
                                  " column(s); expected 2 to 4: t [s], " +
                                  "theta [rad], optionally omega [rad/s], optionally alpha [rad/s^2]");
    if (is_header) {
      columns = fields.size();
      header_line = line_no;
      continue;
    }
    if (columns == 0) columns = fields.size();
    if (fields.size() != columns)
      return at_line(line_no,
                     "found " + std::to_string(fields.size()) + " column(s); expected " +
                         std::to_string(columns) + " as " +
                         (header_line != 0 ? "in the header on line " + std::to_string(header_line)
                                           : "in the first row on line " + std::to_string(lines.front())));
    double v[4] = {0.0, 0.0, 0.0, 0.0};
    for (std::size_t c = 0; c < columns; ++c) {
      const auto x = parse_number(fields[c]);
      if (!x)
        return at_line(line_no, quoted(fields[c]) + " in column " + std::to_string(c + 1) + " (" +
                                    kColumnNames[c] + ", character " + std::to_string(rec.columns[c]) +
                                    ") is not a finite number");
      if (!(std::abs(*x) <= kColumnBounds[c]))
        return at_line(line_no, std::string(kColumnNames[c]) + " " + fmt(*x) + " is outside the allowed " +
                                    bound_text(c));
      v[c] = *x;
    }
    if (!tb.t.empty() && !(v[0] > tb.t.back()))
      return at_line(line_no, "time " + fmt(v[0]) + " s is not greater than " + fmt(tb.t.back()) +
                                  " s on line " + std::to_string(lines.back()) +
                                  " (time must strictly increase)");
    if (!tb.t.empty() && v[0] - tb.t.back() < kTableMinStep_s)
      return at_line(line_no, "time step " + fmt(v[0] - tb.t.back()) + " s from line " +
                                  std::to_string(lines.back()) + " is shorter than the minimum " +
                                  fmt(kTableMinStep_s) + " s");
    tb.t.push_back(v[0]);
    tb.theta.push_back(v[1]);
    if (columns >= 3) tb.omega.push_back(v[2]);
    if (columns == 4) tb.alpha.push_back(v[3]);
    lines.push_back(line_no);
  }
  if (const auto& e = reader.error()) return e->text();
  // The line after the last line break: where the rows would have gone.
  const std::size_t line_no = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  if (tb.t.size() < 2)
    return tb.t.empty() ? at_line(line_no, "no data rows; a table needs at least 2")
                        : at_line(lines.front(), "only one data row; a table needs at least 2");

  if (columns >= 3) {
    if (auto err = check_derivative(tb.t, tb.theta, tb.omega, lines, "theta", "omega")) return *err;
  } else {
    tb.omega = monotone_slopes(tb.t, tb.theta);
    tb.omega_derived = true;
    if (auto err = check_derived(tb.omega, 2, lines)) return *err;
  }
  if (columns == 4) {
    if (auto err = check_derivative(tb.t, tb.omega, tb.alpha, lines, "omega", "alpha")) return *err;
  } else {
    tb.alpha = hermite_alpha(tb.t, tb.theta, tb.omega);
    tb.alpha_derived = true;
    if (auto err = check_derived(tb.alpha, 3, lines)) return *err;
  }
  return tb;
}

}  // namespace

std::variant<OwnedReferenceTable, std::string> parse_reference_table_csv(std::string_view text) {
  try {
    return parse(text);
  } catch (const std::exception& e) {  // allocation failure: report, do not let it escape
    return std::string("reference table: ") + e.what();
  }
}

}  // namespace smc::model
