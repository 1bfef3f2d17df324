#include "identify/commission.h"

#include "control/drive.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/file.h"

namespace smc::identify {

namespace {

constexpr double kOffsetTolerance_A = 0.02;  ///< at least; one ADC step if larger
constexpr double kRatioTolerance = 0.02;     ///< |rho| = 1 within this: lines and pole pairs agree
constexpr double kPolePairTolerance = 0.02;  ///< p^/|rho| this close (relative) to a whole number
constexpr double kLineTolerance = 0.01;      ///< L |rho| this close (relative) to a common line count
constexpr double kFollowMin = 0.2;           ///< |rho| below: the shaft did not follow the field

// Line counts encoders are sold with (incremental, lines per revolution).
constexpr double kCommonLines[] = {100,  128,  200,  250,  256,  360,  400,  500,   512,  600,
                                   720,  800,  1000, 1024, 1200, 1250, 1500, 2000,  2048, 2500,
                                   3000, 3600, 4000, 4096, 5000, 8000, 8192, 10000, 16384};

std::string fmt(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

double position_period(const model::Scenario& s) {
  const control::DriveParams d = model::effective_drive(s);
  return static_cast<double>(control::drive_period_s(d)) * control::drive_position_divider(d);
}

// The nearest common line count within the tolerance, else 0.
double common_line_count(double lines) {
  for (const double c : kCommonLines)
    if (std::abs(lines - c) <= kLineTolerance * c) return c;
  return 0.0;
}

}  // namespace

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::pass:
      return "pass";
    case Verdict::fail:
      return "fail";
    case Verdict::inconclusive:
      break;
  }
  return "inconclusive";
}

model::Scenario commission_test_scenario(const model::Scenario& base, control::CommissionTest test) {
  model::Scenario s = base;
  s.ident.test = 0;
  s.ident.commission = static_cast<control::real_t>(static_cast<int>(test));
  s.sim.duration_s = static_cast<double>(control::ident_duration_s(s.ident));
  s.sim.initially_fluxed = control::ident_run_starts_fluxed(s.ident) ? 1.0 : 0.0;
  s.name = base.name + "-" + control::kCommissionTestNames.names[static_cast<int>(test)];
  // The lines the drive converts counts with, as the user knows them (the encoder's own otherwise:
  // then a simulated machine with other lines would not be a fault the drive has).
  if (!(s.drive.encoder_lines > 0))
    s.drive.encoder_lines = static_cast<control::real_t>(s.sensors.encoder_lines);
  return s;
}

std::vector<CommissionCheck> check_offsets(const RecordedRun& run) {
  const control::DriveParams& d = run.scenario.drive;
  const double step = model::current_step_A(run.scenario.sensors);
  const double tol = std::max(kOffsetTolerance_A, step);
  std::vector<CommissionCheck> out(2);
  out[0] = {"offset_a", Verdict::inconclusive, NAN, static_cast<double>(d.i_offset_a_A), "A", ""};
  out[1] = {"offset_b", Verdict::inconclusive, NAN, static_cast<double>(d.i_offset_b_A), "A", ""};
  // Means and spread of the stationary-frame readings (i_dse, i_qse: the frame stays at 0).
  double sd = 0, sq = 0, sd2 = 0, sq2 = 0;
  long n = 0;
  for (std::size_t i = 0; i < run.rows(); ++i) {
    const double id = run.measured[2][i], iq = run.measured[3][i];
    if (!std::isfinite(id) || !std::isfinite(iq)) continue;
    sd += id;
    sq += iq;
    sd2 += id * id;
    sq2 += iq * iq;
    ++n;
  }
  if (!run.has[2] || !run.has[3] || n < 10) {
    for (auto& c : out) c.message = "the recording has no i_dse / i_qse readings (or fewer than 10)";
    return out;
  }
  const double md = sd / static_cast<double>(n), mq = sq / static_cast<double>(n);
  const double spread = std::sqrt(std::max(0.0, (sd2 + sq2) / static_cast<double>(n) - md * md - mq * mq));
  const double sign =
      control::param_enum(d.phase_order, control::PhaseOrder::abc) == control::PhaseOrder::acb ? -1.0 : 1.0;
  const double r_b = std::sqrt(3.0) * sign * mq;
  const double r_a = 1.5 * md + 0.5 * r_b;
  if (spread > 10.0 * tol) {
    for (auto& c : out)
      c.message = fmt(
          "the readings scatter (%.3g A RMS about their mean) with the PWM off: the motor is not at rest, or "
          "the inverter did not switch off; repeat at standstill",
          spread);
    return out;
  }
  const double r[2] = {r_a, r_b};
  const char phase[2] = {'a', 'b'};
  for (int k = 0; k < 2; ++k) {
    CommissionCheck& c = out[static_cast<std::size_t>(k)];
    c.measured = c.configured + r[k];
    if (std::abs(r[k]) <= tol) {
      c.verdict = Verdict::pass;
      c.message = std::string("phase ") + phase[k] +
                  fmt(" sensor offset %+.3f A, compensated (residual %+.3f A, tolerance %.3f A)", c.measured,
                      r[k], tol);
    } else {
      c.verdict = Verdict::fail;
      c.message = std::string("phase ") + phase[k] +
                  fmt(" sensor offset %+.3f A (the drive compensates %+.3f A): set drive.i_offset_",
                      c.measured, c.configured) +
                  phase[k] + fmt("_A = %.3f", c.measured);
    }
  }
  return out;
}

std::vector<CommissionCheck> check_rotation(const RecordedRun& run, RotationFigures* figures) {
  const model::Scenario& s = run.scenario;
  const control::DriveParams& d = s.drive;
  const double dir = d.encoder_direction < 0 ? -1.0 : 1.0;
  const double p_hat = static_cast<double>(d.est_pole_pairs);
  const double lines = d.encoder_lines > 0 ? static_cast<double>(d.encoder_lines) : s.sensors.encoder_lines;
  const double order = static_cast<double>(d.phase_order);
  std::vector<CommissionCheck> out(4);
  out[0] = {"encoder_direction", Verdict::inconclusive, NAN, dir, "-", ""};
  out[1] = {"phase_order", Verdict::inconclusive, NAN, order, "-", ""};
  out[2] = {"encoder_lines", Verdict::inconclusive, NAN, lines, "-", ""};
  out[3] = {"pole_pairs", Verdict::inconclusive, NAN, p_hat, "-", ""};
  const auto all = [&](const std::string& why) {
    for (auto& c : out) c.message = why;
    return out;
  };
  if (!run.has[0]) return all("the recording has no theta (the drive's measured angle)");
  // The second half of the steady rotation.
  const double T_pos = position_period(s);
  const double t_hold = static_cast<double>(control::commission_hold_start_s(s.ident));
  const double t_end = static_cast<double>(control::ident_duration_s(s.ident));
  const double t_from = t_hold + 0.5 * (t_end - t_hold);
  std::size_t i0 = run.rows(), i1 = run.rows();
  for (std::size_t i = 0; i < run.rows(); ++i) {
    if (!std::isfinite(run.measured[0][i])) continue;
    const double t = static_cast<double>(run.tick[i]) * T_pos;
    if (t >= t_from && i0 == run.rows()) i0 = i;
    if (t >= t_from) i1 = i;
  }
  if (i0 == run.rows() || i1 <= i0) return all("the recording ends before the measured half of the rotation");
  const double t0 = static_cast<double>(run.tick[i0]) * T_pos, t1 = static_cast<double>(run.tick[i1]) * T_pos;
  const double field = static_cast<double>(control::commission_field_angle_rad(s.ident, t1) -
                                           control::commission_field_angle_rad(s.ident, t0));
  if (!(field > 0))
    return all("the field did not turn in the measured window (ident.cm_f_Hz, ident.cm_revs)");
  const double rho = (run.measured[0][i1] - run.measured[0][i0]) * p_hat / field;
  const double m = std::abs(rho);
  if (figures) {
    figures->travel_ratio = rho;
    if (lines > 0) figures->counts_per_electrical_revolution = m * 4.0 * lines / p_hat;
  }
  if (m < kFollowMin)
    return all(
        fmt("the shaft did not follow the field (travel ratio %.3g of the expected): a locked or loaded "
            "rotor, or too "
            "little current: free the shaft, raise ident.cm_i_A or lower ident.cm_f_Hz",
            rho));

  // Direction: the encoder against the field.
  CommissionCheck& cdir = out[0];
  CommissionCheck& cord = out[1];
  cdir.measured = rho > 0 ? dir : -dir;
  if (rho > 0) {
    cdir.verdict = Verdict::pass;
    cdir.message = fmt("the encoder counts with the field (travel ratio %+.4f)", rho);
    cord.verdict = Verdict::pass;
    cord.measured = order;
    cord.message =
        "the field and the encoder turn the same way (a reversed encoder on swapped phases would too: then "
        "the "
        "machine's positive direction is the shaft's negative one; check the shaft turned the way you call "
        "forward)";
  } else {
    cdir.verdict = Verdict::fail;
    const std::string other = order != 0 ? "abc" : "acb";
    cdir.message = fmt("the encoder counts backwards against the field (travel ratio %+.4f): set "
                       "drive.encoder_direction = %g (a reversed encoder) or swap two motor phases / set "
                       "drive.phase_order = ",
                       rho, -dir) +
                   other + " (swapped phases); from the terminals both look alike, see phase_order";
    cord.message =
        "cannot be told from a reversed encoder: both make the encoder count against the field. Watch the "
        "shaft "
        "during the test: if it turned in the machine's positive direction the encoder is reversed (set "
        "drive.encoder_direction), else two motor phases are swapped (swap two leads or set "
        "drive.phase_order)";
  }

  // Lines and pole pairs: only their ratio is measured.
  CommissionCheck& cl = out[2];
  CommissionCheck& cp = out[3];
  const double counts = lines > 0 ? 4.0 * lines / p_hat : NAN;
  if (std::abs(m - 1.0) <= kRatioTolerance) {
    cl.verdict = cp.verdict = Verdict::pass;
    cl.measured = lines > 0 ? lines * m : lines;
    cp.measured = p_hat / m;
    cl.message = lines > 0
                     ? fmt("%.1f counts per electrical revolution, as configured (%.0f lines, %g pole pairs)",
                           m * counts, lines, p_hat)
                     : std::string("the drive takes the encoder's angle as it is (no lines configured)");
    cp.message = fmt("the encoder turns 1/%.4g of a revolution per electrical revolution (configured %g)",
                     p_hat / m, p_hat);
    return out;
  }
  const double p_impl = p_hat / m;
  const double p_int = std::round(p_impl);
  const bool p_ok =
      p_int >= 1 && p_int <= 12 && p_int != p_hat && std::abs(p_impl - p_int) <= kPolePairTolerance * p_impl;
  const double l_impl = lines * m;
  const double l_common = lines > 0 ? common_line_count(l_impl) : 0.0;
  const bool l_ok = l_common > 0 && l_common != lines;
  const std::string seen =
      lines > 0 ? fmt("%.1f counts per electrical revolution against the configured %.1f (%.0f lines, %g "
                      "pole pairs)",
                      m * counts, counts, lines, p_hat)
                : fmt("the encoder turns %.4g times the configured 1/%g revolution per electrical revolution",
                      m, p_hat);
  if (p_ok && !l_ok) {
    cp.verdict = Verdict::fail;
    cp.measured = p_int;
    cp.message =
        seen + fmt(": the motor has %g pole pairs: set drive.est_pole_pairs = %g (and plant.pole_pairs)",
                   p_int, p_int);
    cl.verdict = Verdict::pass;
    cl.measured = lines;
    cl.message = lines > 0
                     ? fmt("consistent with %g pole pairs", p_int)
                     : std::string("the drive takes the encoder's angle as it is (no lines configured)");
  } else if (l_ok && !p_ok) {
    cl.verdict = Verdict::fail;
    cl.measured = l_common;
    cl.message = seen + fmt(": the encoder has %.0f lines (measured %.1f): set drive.encoder_lines = %.0f",
                            l_common, l_impl, l_common);
    cp.verdict = Verdict::pass;
    cp.measured = p_hat;
    cp.message = fmt("consistent with %.0f encoder lines (no whole number of pole pairs explains the ratio)",
                     l_common);
  } else if (l_ok && p_ok) {
    cl.measured = l_common;
    cp.measured = p_int;
    cl.message = cp.message =
        seen +
        fmt(": either the encoder has %.0f lines (set drive.encoder_lines = %.0f) or the motor has %g pole "
            "pairs (set drive.est_pole_pairs = %g); terminal data cannot tell them apart: read the "
            "nameplates",
            l_common, l_common, p_int, p_int);
  } else {
    cl.verdict = Verdict::fail;
    cl.measured = lines > 0 ? l_impl : NAN;
    cl.message = seen +
                 ": neither a whole number of pole pairs nor a common line count explains it: lost or extra "
                 "counts (noise, a loose coupling), or the rotor slips (lower ident.cm_f_Hz)";
    cp.message = cl.message;
  }
  return out;
}

bool all_pass(const std::vector<CommissionCheck>& checks) {
  return !checks.empty() && std::all_of(checks.begin(), checks.end(),
                                        [](const CommissionCheck& c) { return c.verdict == Verdict::pass; });
}

std::string commission_json(const std::vector<CommissionCheck>& checks, const RotationFigures& figures) {
  const auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
  };
  nlohmann::ordered_json o;
  o["format"] = "smc-workbench-commissioning";
  o["version"] = 1;
  o["all_pass"] = all_pass(checks);
  auto& a = o["checks"] = nlohmann::ordered_json::array();
  for (const auto& c : checks)
    a.push_back({{"name", c.name},
                 {"verdict", verdict_name(c.verdict)},
                 {"measured", num(c.measured)},
                 {"configured", num(c.configured)},
                 {"unit", c.unit},
                 {"message", c.message}});
  o["travel_ratio"] = num(figures.travel_ratio);
  o["counts_per_electrical_revolution"] = num(figures.counts_per_electrical_revolution);
  return o.dump(4) + "\n";
}

std::string commission_table(const std::vector<CommissionCheck>& checks) {
  std::string t;
  char line[256];
  std::snprintf(line, sizeof line, "%-18s %-13s %12s %12s  %s\n", "check", "verdict", "measured",
                "configured", "message");
  t += line;
  for (const auto& c : checks) {
    std::snprintf(line, sizeof line, "%-18s %-13s %12.6g %12.6g  ", c.name.c_str(), verdict_name(c.verdict),
                  c.measured, c.configured);
    t += line;
    t += c.message + "\n";
  }
  return t;
}

CommissionReport commission_folder(const std::string& dir) {
  CommissionReport r;
  for (const auto test : kCommissionTests) {
    const std::string sub =
        (std::filesystem::path(dir) / control::kCommissionTestNames.names[static_cast<int>(test)]).string();
    auto loaded = load_recorded_run(sub, nullptr);
    if (const auto* e = std::get_if<std::string>(&loaded)) {
      r.error = *e;
      return r;
    }
    const RecordedRun& run = std::get<RecordedRun>(loaded);
    if (control::commission_test(run.scenario.ident) != test) {
      r.error = sub + ": its scenario is not the " +
                control::kCommissionTestNames.names[static_cast<int>(test)] + " test (ident.commission)";
      return r;
    }
    const auto checks =
        test == control::CommissionTest::offsets ? check_offsets(run) : check_rotation(run, &r.figures);
    r.checks.insert(r.checks.end(), checks.begin(), checks.end());
  }
  r.error = io::write_file_atomic(std::filesystem::path(dir) / "commission.json",
                                  commission_json(r.checks, r.figures));
  return r;
}

}  // namespace smc::identify
