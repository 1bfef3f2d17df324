// The heap-free on-target plant (model/embedded_plant.h, model/embedded_exp.h) against the desktop
// path ClosedLoop::advance_plant takes (average_inverter + ExpStepper + friction + load.cpp):
// the same voltage sequence in double (agreement to rounding) and in float (the error stated),
// the table's nodes against Eigen's real 8x8 exponential, its out-of-range behaviour, the DC-load
// formula against load_torque_N_m(), and no allocation in configure or step.
#include <Eigen/Dense>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "model/embedded_plant.h"
#include "model/exp_stepper.h"
#include "model/inverter.h"
#include "model/load.h"
#include "tests/support/counting_new.h"

using namespace smc::model;

namespace {

constexpr double kH = 1e-4;
constexpr double kVdc = 300.0;
constexpr double kIdse = 8.8;

// The desktop plant step of ClosedLoop::advance_plant (average inverter, exact stepper), with the
// friction at the step's start and the load at its mid-point as ClosedLoop::tick gives them.
struct DesktopPlant {
  PlantParams p;
  LoadParams l;
  PlantConstants<double> pc;
  FrictionCoefficients<double> fric;
  ExpStepper st;
  PlantState<double> x{};

  DesktopPlant(const PlantParams& pp, const LoadParams& ll)
      : p(pp),
        l(ll),
        pc(plant_constants<double>(p, l.J_added_kg_m2)),
        fric(friction_coefficients<double>(p)),
        st(p, kH) {
    pc.params = &p;
    x.i.i_ds_A = kIdse;
    settle_magnetising(x);
  }
  void step(double v_ds, double v_qs, double t) {
    const auto avg = average_inverter({v_ds, v_qs}, kVdc);
    const double T_load = load_torque_N_m(l, nullptr, t + 0.5 * kH);
    const double T_fric = friction_terms(fric, x.omega_r_rad_per_s).total_N_m();
    st.step(x, pc, PlantInput<double>{avg.v_V.d, avg.v_V.q, T_load}, T_fric);
  }
};

// A rotating voltage vector that accelerates the machine (V/f, 0 -> 4 Hz in 0.8 s, reversing to
// -3 Hz from 1.2 s), with a 1 ms burst of 220 V that the inverter clips to Vdc/sqrt(3).
struct VoltageSequence {
  double phase_rad = 0.0;
  void next(double t, double& v_ds, double& v_qs) {
    double f_Hz = 4.0 * std::min(t / 0.8, 1.0);
    if (t > 1.2) f_Hz = std::max(4.0 - 14.0 * (t - 1.2), -3.0);
    const double w = 2.0 * std::numbers::pi * f_Hz;
    double V = 0.55 * kIdse + 0.063 * kIdse * std::abs(w) + 2.0;
    if (t >= 0.3 && t < 0.301) V = 220.0;
    v_ds = V * std::cos(phase_rad);
    v_qs = V * std::sin(phase_rad);
    phase_rad += w * kH;
  }
};

using Vars = std::array<double, 8>;
template <typename T>
Vars vars(const PlantState<T>& x) {
  return {double(x.i.i_ds_A), double(x.i.i_qs_A), double(x.i.i_dr_A),          double(x.i.i_qr_A),
          double(x.i.i_dm_A), double(x.i.i_qm_A), double(x.omega_r_rad_per_s), double(x.theta_r_rad)};
}

struct Comparison {
  double max_rel = 0.0;     ///< max over variables of max_t |e| / max_t |x_desktop|
  Vars max_abs{};           ///< per variable, over the run
  Vars scale{};             ///< per variable, max |x_desktop|
  Vars abs_at_end{};        ///< per variable, at the end
  Vars abs_at_half_s{};     ///< per variable, 0.5 s into the run
  double omega_peak = 0.0;  ///< max |omega_r| of the desktop run
  bool saturated_seen = false;
};

template <typename T, std::size_t N, bool D>
Comparison compare_run(const LoadParams& load, double t_end_s, double omega_r_max,
                       EmbeddedPlant<T, N, D>& emb, OutOfRange policy = OutOfRange::compute,
                       bool build_in_T = false) {
  const PlantParams p;
  DesktopPlant desk(p, load);
  EmbeddedPlantOptions opt;
  opt.omega_r_max_rad_per_s = omega_r_max;
  opt.out_of_range = policy;
  const EmbeddedConfigure r =
      build_in_T ? emb.template configure<T>(p, load, opt) : emb.configure(p, load, opt);
  if (r != EmbeddedConfigure::ok) qFatal("configure failed");
  Comparison c;
  VoltageSequence vs;
  // Runs start where the DC load starts ramping in, as a closed-loop run does.
  const double t0 = static_cast<int>(load.condition) == 2 ? load.ramp_start_s : 0.0;
  const long n = std::lround((t_end_s - t0) / kH);
  const long n_half = std::lround(0.5 / kH);
  for (long k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) * kH;
    double vd, vq;
    vs.next(t, vd, vq);
    desk.step(vd, vq, t);
    emb.step(T(vd), T(vq), T(t + 0.5 * kH));
    c.saturated_seen = c.saturated_seen || emb.inverter_saturated();
    const Vars a = vars(desk.x), b = vars(emb.state());
    for (std::size_t j = 0; j < 8; ++j) {
      c.scale[j] = std::max(c.scale[j], std::abs(a[j]));
      c.max_abs[j] = std::max(c.max_abs[j], std::abs(a[j] - b[j]));
      if (k + 1 == n) c.abs_at_end[j] = std::abs(a[j] - b[j]);
      if (k + 1 == n_half) c.abs_at_half_s[j] = std::abs(a[j] - b[j]);
    }
    c.omega_peak = std::max(c.omega_peak, std::abs(desk.x.omega_r_rad_per_s));
  }
  for (std::size_t j = 0; j < 8; ++j) c.max_rel = std::max(c.max_rel, c.max_abs[j] / c.scale[j]);
  return c;
}

const char* kNames[8] = {"i_ds", "i_qs", "i_dr", "i_qr", "i_dm", "i_qm", "omega_r", "theta_r"};

void report(const char* what, const Comparison& c) {
  qInfo("%s: peak |omega_r| %.2f rad/s, max relative error %.3g", what, c.omega_peak, c.max_rel);
  for (std::size_t j = 0; j < 8; ++j)
    qInfo("  %-7s scale %8.3f  max |e| %.3g  |e| at 0.5 s %.3g  |e| at end %.3g", kNames[j], c.scale[j],
          c.max_abs[j], c.abs_at_half_s[j], c.abs_at_end[j]);
}

// [Phi | Gamma] at omega_re from the real 8x8 exponential (the desktop stepper's definition).
Eigen::Matrix<double, 6, 8> real_exponential(const MachineConstants<double>& mc, double w, double h) {
  Eigen::Matrix<double, 8, 8> M = Eigen::Matrix<double, 8, 8>::Zero();
  for (int j = 0; j < 8; ++j) {
    MachineCurrents<double> e{};
    double* f[] = {&e.i_ds_A, &e.i_qs_A, &e.i_dr_A, &e.i_qr_A, &e.i_dm_A, &e.i_qm_A};
    double vd = 0, vq = 0;
    if (j < 6)
      *f[j] = 1.0;
    else
      (j == 6 ? vd : vq) = 1.0;
    const auto d = machine_derivative(mc, e, vd, vq, w);
    M.block<6, 1>(0, j) << d.i_ds_A, d.i_qs_A, d.i_dr_A, d.i_qr_A, d.i_dm_A, d.i_qm_A;
  }
  return (M * h).exp().topRows<6>();
}

LoadParams load_of(LoadCondition c) {
  return load_preset(c);
}

// Large objects live here, not on the stack.
EmbeddedPlant<double> g_plant_d;
EmbeddedPlant<float> g_plant_f;
EmbeddedPlant<float, kPaperTableNodes, false> g_plant_f_plain;  // [Phi | Gamma] stored as is

}  // namespace

class TestEmbeddedPlant : public QObject {
  Q_OBJECT
 private slots:
  void nodesMatchEigenExponential() {
    // Each complex entry (r, c) against both copies of the real 2x2 block [[a, -b], [b, a]].
    const PlantParams p;
    const auto mc = machine_constants<double>(p);
    for (const bool core_loss : {true, false}) {
      PlantParams pp = p;
      if (!core_loss) pp.R_c_Ohm = kInf;
      const auto m = machine_constants<double>(pp);
      double e_d = 0.0, e_f = 0.0;
      for (const double w : {0.0, 0.25, -17.5, 50.0, -250.0, 600.0}) {
        const auto R = real_exponential(m, w, kH);
        const auto zd = exact_step_node<double>(m, w, kH);
        const auto zf = exact_step_node<float>(machine_constants<float>(pp), float(w), float(kH));
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 4; ++c) {
            const double a = R(2 * r, 2 * c), b = R(2 * r + 1, 2 * c);
            const double scale = std::max(1.0, std::abs(a) + std::abs(b));
            const std::size_t ix = static_cast<std::size_t>(2 * (4 * r + c));
            e_d = std::max({e_d, std::abs(zd[ix] - a) / scale, std::abs(zd[ix + 1] - b) / scale,
                            std::abs(zd[ix] - R(2 * r + 1, 2 * c + 1)) / scale,
                            std::abs(zd[ix + 1] + R(2 * r, 2 * c + 1)) / scale});
            e_f = std::max(
                {e_f, std::abs(double(zf[ix]) - a) / scale, std::abs(double(zf[ix + 1]) - b) / scale});
          }
      }
      qInfo("Rc %s: node entries vs Eigen, computed in double %.3g, in float %.3g (of max(1, |z|))",
            core_loss ? "320" : "inf", e_d, e_f);
      QVERIFY(e_d < 1e-13);
      QVERIFY(e_f < 2e-5);
    }
    (void)mc;
  }

  void dcLoadFormulaEqualsLoadCpp() {
    LoadParams step_load = load_of(LoadCondition::dc_load);
    step_load.ramp_duration_s = 0.0;
    LoadParams full = full_rated_dc_load();
    full.ripple_Hz = 37.0;
    for (const LoadParams& l : {load_of(LoadCondition::nominal), load_of(LoadCondition::high_inertia),
                                load_of(LoadCondition::dc_load), step_load, full}) {
      EmbeddedLoad<double> ld;
      EmbeddedLoad<float> lf;
      QVERIFY(make_embedded_load(l, ld));
      QVERIFY(make_embedded_load(l, lf));
      double e_f = 0.0;
      for (int k = -8000; k <= 25000; ++k) {
        const double t = 1e-4 * k + 0.37e-4;
        const double ref = load_torque_N_m(l, nullptr, t);
        QCOMPARE(embedded_load_torque_N_m(ld, t), ref);  // same operations: equal
        e_f = std::max(e_f, std::abs(double(embedded_load_torque_N_m(lf, float(t))) - ref));
      }
      qInfo("condition %g, T0 %g N m: float load torque within %.3g N m of load.cpp", l.condition, l.T0_N_m,
            e_f);
      QVERIFY(e_f < 1e-5 * std::max(1.0, std::abs(l.T0_N_m)) * 10.0);
    }
    LoadParams user;
    user.condition = 3.0;
    EmbeddedLoad<double> ld;
    QVERIFY(!make_embedded_load(user, ld));
    QCOMPARE(g_plant_d.configure(PlantParams{}, user), EmbeddedConfigure::unsupported_load);
  }

  void doubleMatchesDesktop_data() {
    QTest::addColumn<int>("condition");
    QTest::newRow("nominal") << 0;
    QTest::newRow("high inertia") << 1;
    QTest::newRow("DC-motor load") << 2;
  }
  void doubleMatchesDesktop() {
    QFETCH(int, condition);
    const LoadParams l = load_of(static_cast<LoadCondition>(condition));
    const Comparison c = compare_run(l, 2.0, 25.0, g_plant_d);
    report("double vs desktop", c);
    QVERIFY(c.saturated_seen);
    QCOMPARE(g_plant_d.table().out_of_range_steps(), 0u);
    QVERIFY(c.omega_peak > 5.0);
    QVERIFY(c.max_rel < 1e-9);
  }

  void floatAgainstDesktop_data() { doubleMatchesDesktop_data(); }
  void floatAgainstDesktop() {
    QFETCH(int, condition);
    const LoadParams l = load_of(static_cast<LoadCondition>(condition));
    const Comparison c = compare_run(l, 2.0, 25.0, g_plant_f);
    report("float vs desktop", c);
    QCOMPARE(g_plant_f.table().out_of_range_steps(), 0u);
    // Currents to a few mA of their ~tens of A, speed and position to about 1e-4 of their range.
    QVERIFY(c.max_rel < 2e-3);
    // Phi stored as is (the desktop's form) instead of Phi - I on its diagonal.
    const Comparison cp = compare_run(l, 2.0, 25.0, g_plant_f_plain);
    report("float, Phi stored as is, vs desktop", cp);
    QVERIFY(c.max_rel < cp.max_rel);
    QVERIFY(cp.max_rel < 2e-3);
    // The table built in float too (a fast start on a target without a double FPU): its nodes are
    // ~1e-6 off instead of ~6e-8, and an error e in Phi's entries near 1 shows in the currents as
    // about e / (1 - lambda), lambda ~ 0.998 for the rotor mode: much worse than rounding alone.
    const Comparison cf = compare_run(l, 2.0, 25.0, g_plant_f, OutOfRange::compute, true);
    report("float, table built in float, vs desktop", cf);
    QVERIFY(cf.max_rel < 1e-2);
  }

  void speedBeyondTableComputedOnTheFly() {
    // A table for 2.5 rad/s (5 rad/s electrical) while the run reaches ~12.6 rad/s: the compute
    // policy keeps the double plant on the desktop's results (its fallback nodes are in double).
    auto small = std::make_unique<EmbeddedPlant<double, 41>>();
    const Comparison c = compare_run(load_of(LoadCondition::nominal), 1.0, 2.5, *small);
    qInfo(
        "table +-%g rad/s electrical, peak %.2f rad/s mechanical: %u steps out of range, %u nodes "
        "computed on the fly, max relative error %.3g",
        small->table().omega_re_max_rad_per_s(), c.omega_peak, small->table().out_of_range_steps(),
        small->table().nodes_computed_on_the_fly(), c.max_rel);
    QVERIFY(small->table().out_of_range_steps() > 1000);
    QVERIFY(small->table().nodes_computed_on_the_fly() > 20);
    QVERIFY(c.max_rel < 1e-9);
  }

  void tableOutOfRangePolicies() {
    const PlantParams p;
    auto big = std::make_unique<ExactStepTable<double>>();
    auto small = std::make_unique<ExactStepTable<double, 41>>();
    auto clamped = std::make_unique<ExactStepTable<double, 41>>();
    auto small_f = std::make_unique<ExactStepTable<float, 41>>();
    auto big_f = std::make_unique<ExactStepTable<float>>();
    QVERIFY(big->build(p, kH, 50.0));
    QVERIFY(small->build(p, kH, 5.0));
    QVERIFY(clamped->build(p, kH, 5.0, 0.25, OutOfRange::clamp));
    QVERIFY(small_f->build(p, kH, 5.0));
    QVERIFY(big_f->build(p, kH, 50.0));
    {  // the float table's stored form (Phi - I on the diagonal) gives back [Phi | Gamma]
      const auto zd = exact_step_node<double>(machine_constants<double>(p), 28 * 0.25, kH);
      const auto zf = big_f->phi_gamma(28);
      double e = 0.0;
      for (std::size_t j = 0; j < 24; ++j)
        e = std::max(e, std::abs(double(zf[j]) - zd[j]) / std::max(1.0, std::abs(zd[j])));
      QVERIFY(e < 1.2e-7);
    }
    QVERIFY(!small->build(p, kH, 5.01));  // 43 nodes > 41: refused, table left empty
    QVERIFY(!small->built());
    QVERIFY(small->build(p, kH, 5.0));
    QCOMPARE(small->size(), std::size_t{41});
    QCOMPARE(small->first_node(), -20);
    QCOMPARE(small->last_node(), 20);
    QCOMPARE(small->omega_re_max_rad_per_s(), 5.0);

    const MachineCurrents<double> i0{3.0, -2.0, -1.0, 1.5, 2.5, -0.7};
    const auto run = [&](auto& table, double w) {
      using T = typename std::remove_cvref_t<decltype(table)>::Node::value_type;
      MachineCurrents<T> i{T(i0.i_ds_A), T(i0.i_qs_A), T(i0.i_dr_A),
                           T(i0.i_qr_A), T(i0.i_dm_A), T(i0.i_qm_A)};
      table.step_electrical(i, T(w), T(40.0), T(-25.0));
      return vars(PlantState<T>{i, T(0), T(0)});
    };
    const auto max_diff = [](const Vars& a, const Vars& b) {
      double e = 0.0;
      for (std::size_t j = 0; j < 6; ++j) e = std::max(e, std::abs(a[j] - b[j]));
      return e;
    };
    // Compute policy: the missing nodes are the table's own (same double algorithm): equal results.
    QCOMPARE(max_diff(run(*small, 7.3), run(*big, 7.3)), 0.0);
    QCOMPARE(small->nodes_computed_on_the_fly(), 2u);  // 29 and 30
    run(*small, 7.4);                                  // same cell: nothing new
    QCOMPARE(small->nodes_computed_on_the_fly(), 2u);
    run(*small, 7.6);  // next cell: one new node (31)
    QCOMPARE(small->nodes_computed_on_the_fly(), 3u);
    for (const double w : {-9.1, 5.1, 3.0}) QCOMPARE(max_diff(run(*small, w), run(*big, w)), 0.0);
    QCOMPARE(small->out_of_range_steps(), 5u);         // all but 3.0
    QCOMPARE(small->nodes_computed_on_the_fly(), 6u);  // + -37, -36, 21 (20 is stored)
    // Float: the fallback computes in float; the table's nodes were computed in double.
    double e_f = 0.0;
    for (const double w : {7.3, -9.1, 12.0, -33.3})
      e_f = std::max(e_f, max_diff(run(*small_f, w), run(*big_f, w)));
    qInfo("float table: on-the-fly (float) nodes vs stored (double-built) nodes: %.3g A", e_f);
    QVERIFY(small_f->nodes_computed_on_the_fly() > 0);
    QVERIFY(e_f < 1e-4);
    // Clamp policy: the edge node's matrices, counted.
    QCOMPARE(max_diff(run(*clamped, 7.3), run(*big, 5.0)), 0.0);
    QCOMPARE(max_diff(run(*clamped, -9.1), run(*big, -5.0)), 0.0);
    QCOMPARE(clamped->out_of_range_steps(), 2u);
    QCOMPARE(clamped->nodes_computed_on_the_fly(), 0u);
    // The last node itself is in range (f = 1 in the last cell).
    run(*clamped, 5.0);
    QCOMPARE(clamped->out_of_range_steps(), 2u);
    // A diverged speed: NaN currents, as the desktop stepper gives.
    QVERIFY(std::isnan(run(*small, 1e12)[0]));
    QVERIFY(std::isnan(run(*small, std::nan(""))[0]));
  }

  void noAllocationInConfigureOrStep() {
    const PlantParams p;
    const LoadParams l = load_of(LoadCondition::dc_load);
    static EmbeddedPlant<float, 41> small_f;  // out of range within the run: the fallback path too
    const long before = g_allocations.load();
    EmbeddedPlantOptions opt;
    QCOMPARE(g_plant_f.configure(p, l, opt), EmbeddedConfigure::ok);
    QCOMPARE(g_plant_d.configure(p, l, opt), EmbeddedConfigure::ok);
    QCOMPARE(g_plant_f.configure<float>(p, l, opt), EmbeddedConfigure::ok);
    opt.omega_r_max_rad_per_s = 2.5;
    QCOMPARE(small_f.configure(p, l, opt), EmbeddedConfigure::ok);
    VoltageSequence vs;
    for (int k = 0; k < 10000; ++k) {
      const double t = -0.5 + k * kH;
      double vd, vq;
      vs.next(t + 0.5, vd, vq);
      g_plant_f.step(float(vd), float(vq), float(t + 0.5 * kH));
      g_plant_d.step(vd, vq, t + 0.5 * kH);
      small_f.step(float(vd), float(vq), float(t + 0.5 * kH));
    }
    const long after = g_allocations.load();
    QVERIFY(small_f.table().nodes_computed_on_the_fly() > 0);
    QVERIFY(std::isfinite(g_plant_f.theta_r_rad()) && std::isfinite(g_plant_d.theta_r_rad()));
    QCOMPARE(after - before, 0L);
    qInfo("RAM: EmbeddedPlant<float> %zu B (table %zu B), EmbeddedPlant<double> %zu B",
          sizeof(EmbeddedPlant<float>), ExactStepTable<float>::ram_bytes(), sizeof(EmbeddedPlant<double>));
  }

  void sensorsAndStart() {
    const PlantParams p;
    QCOMPARE(g_plant_f.configure(p, load_of(LoadCondition::high_inertia)), EmbeddedConfigure::ok);
    QCOMPARE(g_plant_f.i_ds_A(), 8.8f);
    QCOMPARE(g_plant_f.state().i.i_dm_A, 8.8f);
    QCOMPARE(g_plant_f.i_qs_A(), 0.0f);
    QCOMPARE(g_plant_f.V_dc_V(), 300.0f);
    QCOMPARE(g_plant_f.J_total_kg_m2(), 0.12f);
    // The prefluxed start is a steady state at rest under v_ds = Rs i_ds.
    for (int k = 0; k < 1000; ++k) g_plant_f.step(0.55f * 8.8f, 0.0f, float(k) * 1e-4f);
    QVERIFY(std::abs(g_plant_f.i_ds_A() - 8.8f) < 1e-4f);
    QVERIFY(std::abs(g_plant_f.omega_r_rad_per_s()) < 1e-6f);
    QVERIFY(std::abs(g_plant_f.Te_N_m()) < 1e-4f);
    EmbeddedPlantOptions bad;
    bad.h_s = 0.0;
    QCOMPARE(g_plant_f.configure(p, LoadParams{}, bad), EmbeddedConfigure::bad_options);
    bad = {};
    bad.omega_r_max_rad_per_s = 60.0;  // 481 nodes > 401
    QCOMPARE(g_plant_f.configure(p, LoadParams{}, bad), EmbeddedConfigure::table_too_small);
  }
};

QTEST_APPLESS_MAIN(TestEmbeddedPlant)
#include "test_embedded_plant.moc"
