// Reference generators of control/reference.h: the paper's cos1 trajectory, the smooth variant, step,
// trapezoid, sinusoid and table kinds; omega and alpha are checked as finite differences of theta and
// omega everywhere the reference is smooth.
#include <QTest>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <set>
#include <string>

#include "control/reference.h"

using namespace smc::control;

namespace {

constexpr double kPi = std::numbers::pi;

ReferenceParams with_kind(ReferenceKind k) {
  ReferenceParams p;
  p.ref_kind = static_cast<real_t>(static_cast<int>(k));
  return p;
}

// A cubic theta = t^3 - 2t + 1 sampled at uneven nodes with its exact derivative: the Hermite
// interpolant reproduces a cubic exactly, so the table kind must return it between nodes.
constexpr double kNodeT[] = {0.0, 0.3, 0.45, 0.9, 1.2, 1.6};
double cubic(double t) {
  return t * t * t - 2.0 * t + 1.0;
}
double cubic_d(double t) {
  return 3.0 * t * t - 2.0;
}
double cubic_dd(double t) {
  return 6.0 * t;
}

struct CubicTable {
  double theta[6], omega[6];
  ReferenceTable view{};
  CubicTable() {
    for (int i = 0; i < 6; ++i) {
      theta[i] = cubic(kNodeT[i]);
      omega[i] = cubic_d(kNodeT[i]);
    }
    view = {kNodeT, theta, omega, nullptr, 6};
  }
};

bool near_any(double t, std::initializer_list<double> points, double width) {
  for (double x : points)
    if (std::abs(t - x) < width) return true;
  return false;
}

}  // namespace

class TestReference : public QObject {
  Q_OBJECT
 private slots:
  void kindNamesRoundTrip() {
    const char* names[] = {"cos1", "smooth", "step", "trapezoid", "sinusoid", "table"};
    for (int i = 0; i < 6; ++i) {
      const auto k = static_cast<ReferenceKind>(i);
      QCOMPARE(std::string(reference_kind_name(k)), std::string(names[i]));
      QVERIFY(parse_reference_kind(names[i]) == k);
      QVERIFY(reference_kind(with_kind(k)) == k);
    }
    QVERIFY(!parse_reference_kind("Cos1").has_value());
    QVERIFY(!parse_reference_kind("").has_value());
    QVERIFY(reference_kind(ReferenceParams{}) == ReferenceKind::cos1);  // the paper scenario default
  }

  void parameterTable() {
    const auto table = reference_param_table();
    QCOMPARE(table.size(), std::size_t(11));
    const ReferenceParams p;
    std::set<std::string> keys;
    for (const auto& row : table) {
      QVERIFY(keys.insert(row.spec.key).second);
      QCOMPARE(static_cast<double>(p.*row.field), row.spec.default_value);
      QCOMPARE(check_param(row.spec, row.spec.default_value), ParamCheck::ok);
    }
    QCOMPARE(std::string(table[0].spec.key), std::string("ref_kind"));
    QVERIFY(table[0].spec.integer);
    QCOMPARE(check_param(table[0].spec, 5.0), ParamCheck::ok);
    QCOMPARE(check_param(table[0].spec, 6.0), ParamCheck::above_max);
    QCOMPARE(p.cos_A_rad, 2.5);
    QCOMPARE(p.cos_T_s, 1.3);
    QCOMPARE(check_param(table[2].spec, 0.0), ParamCheck::below_min);  // T > 0
  }

  void cos1ValuesPeakAndReversal() {
    const ReferenceParams p = with_kind(ReferenceKind::cos1);
    const double A = 2.5, T = 1.3, w = 2.0 * kPi / T;
    for (double t : {0.0, 0.1, 0.3, 0.325, 0.65, 0.9, 1.2, 1.3}) {
      const auto r = reference_at(p, nullptr, t);
      QVERIFY(std::abs(r.theta_rad - A * (1.0 - std::cos(w * t))) < 1e-12);
      QVERIFY(std::abs(r.omega_rad_per_s - A * w * std::sin(w * t)) < 1e-12);
      QVERIFY(std::abs(r.alpha_rad_per_s2 - A * w * w * std::cos(w * t)) < 1e-12);
    }
    for (double t : {-0.5, -1e-9, 1.3 + 1e-9, 2.0}) {
      const auto r = reference_at(p, nullptr, t);
      QCOMPARE(r.theta_rad, 0.0);
      QCOMPARE(r.omega_rad_per_s, 0.0);
      QCOMPARE(r.alpha_rad_per_s2, 0.0);
    }
    // Peak speed A 2 pi / T = 12.083 rad/s (the text's "near 12 rad/s"), reached at T/4.
    const double peak = reference_peak_speed_rad_per_s(p, nullptr);
    QVERIFY(std::abs(peak - 12.0830) < 1e-4);
    QVERIFY(std::abs(reference_at(p, nullptr, T / 4).omega_rad_per_s - peak) < 1e-12);
    double sampled = 0.0;
    for (double t = 0.0; t <= T; t += 1e-4)
      sampled = std::max(sampled, std::abs(reference_at(p, nullptr, t).omega_rad_per_s));
    QVERIFY(sampled <= peak + 1e-12 && sampled > peak - 1e-6);
    // Reversal at T/2 = 0.65 s: theta peaks at 2A = 5 rad, omega changes sign there.
    QVERIFY(reference_at(p, nullptr, 0.6499).omega_rad_per_s > 0.0);
    QVERIFY(reference_at(p, nullptr, 0.6501).omega_rad_per_s < 0.0);
    QVERIFY(std::abs(reference_at(p, nullptr, 0.65).theta_rad - 5.0) < 1e-12);
    QCOMPARE(reference_motion_end_s(p, nullptr), 1.3);
  }

  void derivativesMatchFiniteDifferences() {
    const CubicTable cubic_table;
    const ReferenceParams base;
    const double T = base.cos_T_s;
    // Trapezoid corners for the defaults: D = 5, v = 12, a = 60: t_a = 0.2, cruise 5/12 - 0.2.
    const double ta = 0.2, tc = 5.0 / 12.0 - 0.2;
    struct Case {
      ReferenceKind kind;
      std::initializer_list<double> breaks;  // where theta, omega or alpha may jump
      double t_end;
    };
    const Case cases[] = {
        {ReferenceKind::cos1, {0.0, T}, 1.6},
        {ReferenceKind::smooth, {0.0, T / 2, T}, 1.6},
        {ReferenceKind::step, {base.step_t0_s}, 1.0},
        {ReferenceKind::trapezoid, {0.0, ta, ta + tc, 2 * ta + tc}, 1.2},
        {ReferenceKind::sinusoid, {0.0}, 2.0},
        {ReferenceKind::table, {0.0, 0.3, 0.45, 0.9, 1.2, 1.6}, 1.9},
    };
    const double h = 1e-5;
    for (const auto& c : cases) {
      const ReferenceParams p = with_kind(c.kind);
      const ReferenceTable* tb = c.kind == ReferenceKind::table ? &cubic_table.view : nullptr;
      double worst_w = 0.0, worst_a = 0.0;
      int checked = 0;
      for (double t = -0.3; t < c.t_end + 0.3; t += 0.00731) {
        if (near_any(t, c.breaks, 3 * h)) continue;
        const auto r = reference_at(p, tb, t);
        const auto up = reference_at(p, tb, t + h);
        const auto dn = reference_at(p, tb, t - h);
        worst_w = std::max(worst_w, std::abs((up.theta_rad - dn.theta_rad) / (2 * h) - r.omega_rad_per_s));
        worst_a = std::max(
            worst_a, std::abs((up.omega_rad_per_s - dn.omega_rad_per_s) / (2 * h) - r.alpha_rad_per_s2));
        ++checked;
      }
      // Central differences: truncation h^2/6 |theta'''| < 1e-7 here, round-off ~1e-10.
      QVERIFY2(checked > 200, reference_kind_name(c.kind));
      QVERIFY2(worst_w < 1e-6, reference_kind_name(c.kind));
      QVERIFY2(worst_a < 1e-5, reference_kind_name(c.kind));
    }
  }

  void smoothStartsTurnsAndStopsAtRest() {
    const ReferenceParams p = with_kind(ReferenceKind::smooth);
    const double A = p.cos_A_rad, T = p.cos_T_s;
    const double expect_theta[] = {0.0, 2 * A, 0.0};
    const double at[] = {0.0, T / 2, T};
    for (int i = 0; i < 3; ++i) {
      const auto r = reference_at(p, nullptr, at[i]);
      QVERIFY(std::abs(r.theta_rad - expect_theta[i]) < 1e-12);
      QVERIFY(std::abs(r.omega_rad_per_s) < 1e-12);
      QVERIFY(std::abs(r.alpha_rad_per_s2) < 1e-12);
      // Just either side there is no jump: alpha grows linearly in the distance e from the rest point,
      // at most 2A |S'''(0)| (2/T)^3 |e| = 2A 60 (2/T)^3 |e|, and omega quadratically.
      for (double e : {-1e-6, 1e-6}) {
        const auto n = reference_at(p, nullptr, at[i] + e);
        QVERIFY(std::abs(n.alpha_rad_per_s2) <= 1.001 * 2 * A * 60 * std::pow(2 / T, 3) * std::abs(e));
        QVERIFY(std::abs(n.omega_rad_per_s) <= 1.001 * 2 * A * 30 * std::pow(2 / T, 3) * e * e);
      }
    }
    // Independent value: at t = T/8, u = 1/4, S = 6/1024 - 15/256 + 10/64.
    const double S = 6.0 / 1024 - 15.0 / 256 + 10.0 / 64;
    QVERIFY(std::abs(reference_at(p, nullptr, T / 8).theta_rad - 2 * A * S) < 1e-12);
    const double peak = reference_peak_speed_rad_per_s(p, nullptr);
    QVERIFY(std::abs(peak - 7.5 * A / T) < 1e-12);
    QVERIFY(std::abs(peak - 14.4231) < 1e-4);
    double sampled = 0.0, sampled_a = 0.0;
    for (double t = 0.0; t <= T; t += 1e-4) {
      const auto r = reference_at(p, nullptr, t);
      sampled = std::max(sampled, std::abs(r.omega_rad_per_s));
      sampled_a = std::max(sampled_a, std::abs(r.alpha_rad_per_s2));
    }
    QVERIFY(sampled <= peak + 1e-12 && sampled > peak - 1e-6);
    QVERIFY(std::abs(sampled_a - 80.0 * A / (std::sqrt(3.0) * T * T)) < 1e-3);
  }

  void trapezoidReachesDistanceWithinLimits() {
    struct Case {
      double D, v, a, t0;
      bool triangular;
    };
    const Case cases[] = {{5.0, 12.0, 60.0, 0.0, false},
                          {-3.0, 4.0, 10.0, 0.25, false},
                          {1.0, 12.0, 60.0, 0.1, true},
                          {-0.2, 2.0, 5.0, 0.0, true}};
    for (const auto& c : cases) {
      ReferenceParams p = with_kind(ReferenceKind::trapezoid);
      p.trap_distance_rad = c.D;
      p.trap_v_max_rad_per_s = c.v;
      p.trap_a_max_rad_per_s2 = c.a;
      p.trap_t0_s = c.t0;
      const double D = std::abs(c.D);
      QCOMPARE(D < c.v * c.v / c.a, c.triangular);
      const double v_peak = c.triangular ? std::sqrt(D * c.a) : c.v;
      const double duration = c.triangular ? 2.0 * std::sqrt(D / c.a) : c.v / c.a + D / c.v;
      QVERIFY(std::abs(reference_peak_speed_rad_per_s(p, nullptr) - v_peak) < 1e-12);
      QVERIFY(std::abs(reference_motion_end_s(p, nullptr) - (c.t0 + duration)) < 1e-12);
      double max_w = 0.0, max_a = 0.0, last = 0.0;
      for (double t = c.t0 - 0.1; t < c.t0 + duration + 0.2; t += 1e-4) {
        const auto r = reference_at(p, nullptr, t);
        QVERIFY(std::abs(r.omega_rad_per_s) <= c.v * (1 + 1e-12));
        QVERIFY(std::abs(r.alpha_rad_per_s2) <= c.a * (1 + 1e-12));
        QVERIFY(r.omega_rad_per_s * c.D >= 0.0);  // never moves backwards
        QVERIFY(std::abs(r.theta_rad) >= std::abs(last) - 1e-12);
        last = r.theta_rad;
        max_w = std::max(max_w, std::abs(r.omega_rad_per_s));
        max_a = std::max(max_a, std::abs(r.alpha_rad_per_s2));
        if (t < c.t0) QCOMPARE(r.theta_rad, 0.0);
      }
      QVERIFY(max_w > v_peak * (1 - 1e-3));
      QCOMPARE(max_a, c.a);
      const auto end = reference_at(p, nullptr, c.t0 + duration);
      QVERIFY(std::abs(end.theta_rad - c.D) < 1e-12);
      QCOMPARE(end.omega_rad_per_s, 0.0);
      // Half way through the symmetric profile it has covered half the distance at peak speed.
      const auto mid = reference_at(p, nullptr, c.t0 + duration / 2 + 1e-9);
      QVERIFY(std::abs(mid.theta_rad - c.D / 2) < 1e-7);
      QVERIFY(std::abs(std::abs(mid.omega_rad_per_s) - v_peak) < 1e-6);
    }
  }

  void stepAndSinusoid() {
    ReferenceParams p = with_kind(ReferenceKind::step);
    p.step_rad = -0.7;
    p.step_t0_s = 0.4;
    QCOMPARE(reference_at(p, nullptr, 0.3999).theta_rad, 0.0);
    const auto s = reference_at(p, nullptr, 0.4);
    QVERIFY(s.theta_rad == -0.7 && s.omega_rad_per_s == 0.0 && s.alpha_rad_per_s2 == 0.0);
    QCOMPARE(reference_peak_speed_rad_per_s(p, nullptr), 0.0);

    ReferenceParams q = with_kind(ReferenceKind::sinusoid);
    q.sin_amplitude_rad = 0.8;
    q.sin_frequency_Hz = 2.5;
    const double w = 2 * kPi * 2.5;
    for (double t : {0.0, 0.05, 0.11, 0.37}) {
      const auto r = reference_at(q, nullptr, t);
      QVERIFY(std::abs(r.theta_rad - 0.8 * std::sin(w * t)) < 1e-12);
      QVERIFY(std::abs(r.omega_rad_per_s - 0.8 * w * std::cos(w * t)) < 1e-12);
      QVERIFY(std::abs(r.alpha_rad_per_s2 + 0.8 * w * w * std::sin(w * t)) < 1e-10);
    }
    QCOMPARE(reference_at(q, nullptr, -0.01).omega_rad_per_s, 0.0);
    QVERIFY(std::abs(reference_peak_speed_rad_per_s(q, nullptr) - 0.8 * w) < 1e-12);
    QVERIFY(std::isinf(reference_motion_end_s(q, nullptr)));
  }

  void tableIsExactForCubicsAndHoldsOutside() {
    const CubicTable c;
    const ReferenceParams p = with_kind(ReferenceKind::table);
    QVERIFY(reference_table_valid(c.view));
    for (double t = 0.0; t < 1.6; t += 0.0173) {
      const auto r = reference_at(p, &c.view, t);
      QVERIFY(std::abs(r.theta_rad - cubic(t)) < 1e-12);
      QVERIFY(std::abs(r.omega_rad_per_s - cubic_d(t)) < 1e-11);
      QVERIFY(std::abs(r.alpha_rad_per_s2 - cubic_dd(t)) < 1e-9);
    }
    const auto before = reference_at(p, &c.view, -1.0);
    QVERIFY(before.theta_rad == cubic(0.0) && before.omega_rad_per_s == 0.0 &&
            before.alpha_rad_per_s2 == 0.0);
    const auto after = reference_at(p, &c.view, 1.6);
    QVERIFY(after.theta_rad == c.theta[5] && after.omega_rad_per_s == 0.0 && after.alpha_rad_per_s2 == 0.0);
    // Peak |omega| of 3t^2 - 2 on [0, 1.6]: max(|-2|, 3*1.6^2 - 2 = 5.68).
    QVERIFY(std::abs(reference_peak_speed_rad_per_s(p, &c.view) - 5.68) < 1e-12);
    QCOMPARE(reference_motion_end_s(p, &c.view), 1.6);
    // No table, or an invalid one: the zero sample / false, not a crash.
    QCOMPARE(reference_at(p, nullptr, 0.5).theta_rad, 0.0);
    const double bad_t[] = {0.0, 0.2, 0.2};
    const ReferenceTable bad{bad_t, c.theta, c.omega, nullptr, 3};
    QVERIFY(!reference_table_valid(bad));
    QVERIFY(!reference_table_valid(ReferenceTable{}));
  }
};

QTEST_APPLESS_MAIN(TestReference)
#include "test_reference.moc"
