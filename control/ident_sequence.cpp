#include "control/ident_sequence.h"

#include <cmath>
#include <initializer_list>

namespace smc::control {

#define SMC_IDENT_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &IdentParams::name},

namespace {
const FieldSpec<IdentParams, real_t> kIdentTable[] = {SMC_IDENT_PARAMS(SMC_IDENT_ROW)};
constexpr real_t kTwoPi = real_t(6.283185307179586);

// no_load: the ramps' lengths.
real_t ramp1_s(const IdentParams& p) noexcept {
  return p.nl_speed1_rad_per_s / p.nl_accel_rad_per_s2;
}
real_t ramp2_s(const IdentParams& p) noexcept {
  return std::abs(p.nl_speed2_rad_per_s - p.nl_speed1_rad_per_s) / p.nl_accel_rad_per_s2;
}

// no_load: the speed reference at t.
real_t no_load_speed(const IdentParams& p, real_t t) noexcept {
  const real_t r1 = ramp1_s(p), r2 = ramp2_s(p);
  if (t < r1) return p.nl_accel_rad_per_s2 * t;
  t -= r1;
  if (t < p.nl_hold_s) return p.nl_speed1_rad_per_s;
  t -= p.nl_hold_s;
  if (t < r2) {
    const real_t dir = p.nl_speed2_rad_per_s >= p.nl_speed1_rad_per_s ? real_t(1) : real_t(-1);
    return p.nl_speed1_rad_per_s + dir * p.nl_accel_rad_per_s2 * t;
  }
  return p.nl_speed2_rad_per_s;
}

// rotate: the frame's electrical frequency at t [Hz].
real_t rotate_frequency_Hz(const IdentParams& p, real_t t) noexcept {
  if (t < p.cm_flux_s) return real_t(0);
  t -= p.cm_flux_s;
  if (t < p.cm_ramp_s) return p.cm_f_Hz * t / p.cm_ramp_s;
  return p.cm_f_Hz;
}

IdentCommand commission_step(const IdentParams& p, real_t tm) noexcept {
  IdentCommand c{real_t(0), real_t(0), false};
  c.open_loop = true;
  if (commission_test(p) == CommissionTest::offsets) {
    c.pwm_off = true;
  } else {
    c.i_dse_A = p.cm_i_A;
    c.frame_omega_e_rad_per_s = kTwoPi * rotate_frequency_Hz(p, tm);
  }
  return c;
}
}  // namespace

std::span<const FieldSpec<IdentParams, real_t>> ident_param_table() {
  return kIdentTable;
}

real_t commission_field_angle_rad(const IdentParams& p, real_t t) noexcept {
  if (t < p.cm_flux_s) return real_t(0);
  t -= p.cm_flux_s;
  if (t < p.cm_ramp_s) return kTwoPi * real_t(0.5) * p.cm_f_Hz * t * t / p.cm_ramp_s;
  return kTwoPi * p.cm_f_Hz * (real_t(0.5) * p.cm_ramp_s + (t - p.cm_ramp_s));
}

real_t ident_duration_s(const IdentParams& p) noexcept {
  switch (commission_test(p)) {
    case CommissionTest::offsets:
      return p.cm_off_s;
    case CommissionTest::rotate:
      return p.cm_flux_s + p.cm_ramp_s + p.cm_revs / p.cm_f_Hz;
    case CommissionTest::none:
      break;
  }
  switch (ident_test(p)) {
    case IdentTest::dc:
      return real_t(2) * p.dc_step_s;
    case IdentTest::ac:
      return p.ac_cycles * (real_t(1) / p.ac_f1_Hz + real_t(1) / p.ac_f2_Hz + real_t(1) / p.ac_f3_Hz);
    case IdentTest::no_load:
      return ramp1_s(p) + ramp2_s(p) + real_t(2) * p.nl_hold_s;
    case IdentTest::coast:
      return p.cd_accel_s + p.cd_coast_s;
    case IdentTest::none:
      break;
  }
  return real_t(0);
}

IdentCommand ident_step(const IdentParams& p, IdentState& s, real_t t, real_t omega_meas_rad_per_s,
                        real_t dt_s, real_t i_dse_A, const IdentSpeedLoop& loop) noexcept {
  // The schedule's steps are compared at the middle of the tick (tm): a boundary that falls on a tick
  // in exact arithmetic (the default levels do) then lands on the same tick in float and in double,
  // so the firmware's test and the host's replay of it switch on the same tick.
  const real_t tm = t + real_t(0.5) * dt_s;
  IdentCommand c{real_t(0), real_t(0), tm >= ident_duration_s(p)};
  if (c.done) return c;
  if (commission_test(p) != CommissionTest::none) return commission_step(p, tm);
  switch (ident_test(p)) {
    case IdentTest::dc:
      c.i_dse_A = tm < p.dc_step_s ? p.dc_i1_A : p.dc_i2_A;
      break;
    case IdentTest::ac: {
      // Each frequency for `cycles` whole periods, starting at a zero crossing.
      real_t f = p.ac_f1_Hz;
      real_t t_seg = tm;  // tm from the start of the frequency's segment
      for (const real_t fk : {p.ac_f1_Hz, p.ac_f2_Hz, p.ac_f3_Hz}) {
        f = fk;
        const real_t span = p.ac_cycles / fk;
        if (t_seg < span) break;
        t_seg -= span;
        t -= span;
      }
      c.i_dse_A = p.ac_i_A * std::sin(kTwoPi * f * t);
      break;
    }
    case IdentTest::no_load: {
      const real_t e = no_load_speed(p, t) - omega_meas_rad_per_s;
      s.speed_integral_A += loop.Ki_A_per_rad * e * dt_s;
      c.i_dse_A = i_dse_A;
      c.i_qse_A = loop.Kp_A_s_per_rad * e + s.speed_integral_A;
      break;
    }
    case IdentTest::coast:
      c.i_dse_A = i_dse_A;
      c.i_qse_A = tm < p.cd_accel_s ? p.cd_i_A : real_t(0);
      break;
    case IdentTest::none:
      break;
  }
  return c;
}

}  // namespace smc::control
