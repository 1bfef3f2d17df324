// The CSV reference table of model/reference_table.h: a table sampled from the paper's cos1 trajectory
// reproduces it between nodes, derived omega/alpha are consistent, and every parser error names its line.
#include <QTest>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <variant>

#include "control/reference.h"
#include "model/reference_table.h"

using namespace smc;

namespace {

constexpr double kA = 2.5, kT = 1.3;
const double kW = 2.0 * std::numbers::pi / kT;
double cos_theta(double t) {
  return kA * (1.0 - std::cos(kW * t));
}
double cos_omega(double t) {
  return kA * kW * std::sin(kW * t);
}
double cos_alpha(double t) {
  return kA * kW * kW * std::cos(kW * t);
}

// cos1 on [0, T] at n + 1 equal nodes, with `columns` columns (2: t, theta; 3: + omega; 4: + alpha).
std::string cos1_csv(int n, int columns, double omega_scale = 1.0, double alpha_scale = 1.0) {
  std::string csv = "# cos1, A = 2.5 rad, T = 1.3 s\nt_s, theta_rad" +
                    std::string(columns > 2 ? ", omega" : "") + (columns > 3 ? ", alpha" : "") + "\n";
  char line[160];
  for (int i = 0; i <= n; ++i) {
    const double t = kT * i / n;
    std::snprintf(line, sizeof line, "%.17g, %.17g", t, cos_theta(t));
    csv += line;
    if (columns > 2) std::snprintf(line, sizeof line, ", %.17g", omega_scale * cos_omega(t)), csv += line;
    if (columns > 3) std::snprintf(line, sizeof line, ", %.17g", alpha_scale * cos_alpha(t)), csv += line;
    csv += "\n";
  }
  return csv;
}

model::OwnedReferenceTable parse_ok(const std::string& csv) {
  auto r = model::parse_reference_table_csv(csv);
  if (auto* err = std::get_if<std::string>(&r)) qFatal("unexpected parse error: %s", err->c_str());
  return std::get<model::OwnedReferenceTable>(std::move(r));
}

std::string parse_error(const std::string& csv) {
  const auto r = model::parse_reference_table_csv(csv);
  const auto* err = std::get_if<std::string>(&r);
  return err != nullptr ? *err : std::string("<parsed without error>");
}

control::ReferenceParams table_kind() {
  control::ReferenceParams p;
  p.ref_kind = static_cast<control::real_t>(static_cast<int>(control::ReferenceKind::table));
  return p;
}

struct Errors {
  double theta = 0.0, omega = 0.0, alpha = 0.0;
};

// Largest deviation from cos1 at 7 points inside every interval of a table with n intervals.
Errors max_error_between_nodes(const model::OwnedReferenceTable& tb, int n) {
  const auto view = tb.view();
  const auto p = table_kind();
  Errors e;
  for (int i = 0; i < n; ++i)
    for (int k = 1; k <= 7; ++k) {
      const double t = kT * (i + k / 8.0) / n;
      const auto r = control::reference_at(p, &view, t);
      e.theta = std::max(e.theta, std::abs(r.theta_rad - cos_theta(t)));
      e.omega = std::max(e.omega, std::abs(r.omega_rad_per_s - cos_omega(t)));
      e.alpha = std::max(e.alpha, std::abs(r.alpha_rad_per_s2 - cos_alpha(t)));
    }
  return e;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

}  // namespace

class TestReferenceTable : public QObject {
  Q_OBJECT
 private slots:
  void cos1TableWithOmegaReproducesCos1() {
    const int n = 130;  // h = 10 ms
    const auto tb = parse_ok(cos1_csv(n, 3));
    QCOMPARE(tb.t.size(), std::size_t(n + 1));
    QVERIFY(!tb.omega_derived && tb.alpha_derived);
    const auto view = tb.view();
    QVERIFY(view.t_s == tb.t.data() && view.count == tb.t.size() && control::reference_table_valid(view));
    // Cubic Hermite error bounds with M4 = max |theta''''| = A w^4: theta h^4/384 M4,
    // omega sqrt(3)/216 h^3 M4, alpha h^2/12 M4 (about 3.6e-8 rad, 1.1e-5 rad/s, 0.011 rad/s^2).
    const double h = kT / n, M4 = kA * std::pow(kW, 4);
    const Errors e = max_error_between_nodes(tb, n);
    QVERIFY2(e.theta <= std::pow(h, 4) / 384 * M4, qPrintable(QString::number(e.theta)));
    QVERIFY2(e.omega <= std::sqrt(3.0) / 216 * std::pow(h, 3) * M4, qPrintable(QString::number(e.omega)));
    QVERIFY2(e.alpha <= h * h / 12 * M4, qPrintable(QString::number(e.alpha)));
    QVERIFY(e.theta > 0.0);  // really interpolating, not sampling the formula
    // The Hermite-derived alpha column matches cos1's acceleration at the interior nodes.
    for (int i = 1; i < n; ++i) QVERIFY(std::abs(tb.alpha[i] - cos_alpha(tb.t[i])) < h * h / 12 * M4);
  }

  void cos1TableFromThetaOnlyDerivesConsistentDerivatives() {
    const int n = 130;
    const auto tb = parse_ok(cos1_csv(n, 2));
    QVERIFY(tb.omega_derived && tb.alpha_derived);
    const double h = kT / n, peak = kA * kW;
    // The derived slopes are second-order (error ~ h^2 |theta'''|/6), so theta is good to ~h^3, omega to
    // ~h^2 and alpha, the interpolant's second derivative, only to ~h. Stated tolerances for h = 10 ms:
    // 2e-5 rad, 0.1 % of the peak speed, 5 % of the peak acceleration (measured 4.4e-6 rad,
    // 2.4e-3 rad/s, 2.1 rad/s^2, the last two near the speed peak at 3T/4).
    const Errors e = max_error_between_nodes(tb, n);
    QVERIFY2(e.theta < 2e-5, qPrintable(QString::number(e.theta)));
    QVERIFY2(e.omega < 1e-3 * peak, qPrintable(QString::number(e.omega)));
    QVERIFY2(e.alpha < 0.05 * kA * kW * kW, qPrintable(QString::number(e.alpha)));
    // The turning point is a local maximum of the data: the derived slope is exactly zero there.
    QCOMPARE(tb.omega[n / 2], 0.0);
    // Derived omega is consistent with theta: the trapezoid rule over each interval.
    for (int i = 0; i < n; ++i) {
      const double trap = 0.5 * h * (tb.omega[i] + tb.omega[i + 1]);
      QVERIFY(std::abs(trap - (tb.theta[i + 1] - tb.theta[i])) < 1e-3 * peak * h);
    }
    // Derived alpha is the interpolant's own: the average of its two sides at each interior node.
    const auto view = tb.view();
    const auto p = table_kind();
    for (int i = 1; i < n; ++i) {
      const double l = control::reference_at(p, &view, tb.t[i] - 1e-9).alpha_rad_per_s2;
      const double r = control::reference_at(p, &view, tb.t[i]).alpha_rad_per_s2;
      QVERIFY(std::abs(0.5 * (l + r) - tb.alpha[i]) < 1e-4);
    }
    // Written out with its derived columns, the table passes the parser's own consistency checks.
    std::string csv;
    char line[160];
    for (std::size_t i = 0; i < tb.t.size(); ++i) {
      std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", tb.t[i], tb.theta[i], tb.omega[i],
                    tb.alpha[i]);
      csv += line;
    }
    const auto again = parse_ok(csv);
    QVERIFY(!again.omega_derived && !again.alpha_derived);
  }

  void derivedSlopesDoNotOvershootAStep() {
    const auto tb = parse_ok("0 0\n0.1 0\n0.2 1\n0.3 1\n0.4 1\n");  // blank-separated
    const auto view = tb.view();
    for (double t = 0.0; t <= 0.4; t += 1e-3) {
      const double th = control::reference_at(table_kind(), &view, t).theta_rad;
      QVERIFY(th >= -1e-15 && th <= 1.0 + 1e-15);
    }
  }

  void fourColumnCos1Accepted() {
    const auto tb = parse_ok(cos1_csv(65, 4));
    QVERIFY(!tb.omega_derived && !tb.alpha_derived);
    QCOMPARE(tb.alpha[0], cos_alpha(0.0));
  }

  void formatVariantsAccepted() {
    const auto tb =
        parse_ok("time;angle\r\n+0;0  # semicolons, CRLF, '+'\r\n\r\n1e-1;-2.5e-1\r\n0.3 ; 1\r\n");
    QCOMPARE(tb.t.size(), std::size_t(3));
    QCOMPARE(tb.theta[1], -0.25);
    const auto two = parse_ok("0,1\n2,5\n");  // two rows: a straight line, omega = 2 rad/s
    QCOMPARE(two.omega[0], 2.0);
    QCOMPARE(two.omega[1], 2.0);
    QCOMPARE(two.alpha[0], 0.0);
  }

  void errorsNameTheirLine() {
    struct Case {
      const char* csv;
      const char* line;
      const char* mentions;
    };
    const Case cases[] = {
        {"t,theta\n0,0\n0.1,abc\n", "line 3: ", "'abc' in column 2"},
        {"0,0\n0.1,1\n0.1,2\n", "line 3: ", "not greater than 0.1 s on line 2"},
        {"# header follows\n\nt,theta\n0,0\n0.2,1\n\n0.1,2\n", "line 7: ", "not greater"},
        {"0,0,0\n0.1,1\n", "line 2: ", "expected 3"},
        {"t,theta,omega\n0,0\n", "line 2: ", "header on line 1"},
        {"0,1,2,3,4\n", "line 1: ", "expected 2 to 4"},
        {"t\n0\n", "line 1: ", "expected 2 to 4"},
        {"t,theta\n# one row only\n0,0\n", "line 3: ", "at least 2"},
        {"# nothing\n\n", "line 3: ", "no data rows"},
        {"0,0\n0.1,nan\n", "line 2: ", "not a finite number"},
        {"0,0\n0.1,1,\n", "line 2: ", "column"},
        // omega explains the first two intervals but not the third (0.3 rad in 0.1 s at 1 rad/s).
        {"0,0,0\n0.1,0.1,1\n0.2,0.2,1\n0.3,0.5,1\n", "line 4: ", "omega is inconsistent with theta"},
    };
    for (const auto& c : cases) {
      const std::string err = parse_error(c.csv);
      QVERIFY2(starts_with(err, c.line) && err.find(c.mentions) != std::string::npos, err.c_str());
    }
    // omega in deg/s instead of rad/s, and alpha of the wrong sign, are refused (comment on line 1,
    // header on line 2, t = 0 on line 3). omega starts from rest, so the first interval's bracket
    // [0, h omega_1] is wide and the first refusal is the second interval, ending on line 5; the
    // wrong-signed alpha already fails the first interval, ending on line 4.
    const std::string deg_err = parse_error(cos1_csv(130, 3, 180.0 / std::numbers::pi));
    QVERIFY2(starts_with(deg_err, "line 5: ") && deg_err.find("omega is inconsistent") != std::string::npos,
             deg_err.c_str());
    const std::string alpha_err = parse_error(cos1_csv(130, 4, 1.0, -1.0));
    QVERIFY2(starts_with(alpha_err, "line 4: ") &&
                 alpha_err.find("alpha is inconsistent with omega") != std::string::npos,
             alpha_err.c_str());
  }
};

QTEST_APPLESS_MAIN(TestReferenceTable)
#include "test_reference_table.moc"
