#pragma once
// The identification tests a drive runs on its machine (issue 11), as a mode of control::Drive: in
// place of the reference and the position controller, the test's schedule gives the current commands
// (i*_dse, i*_qse) on each position tick; the current loops, the hard limits (current clamp,
// overcurrent, voltage clamp, overspeed), the watchdog and its ramp act as in any run.
//
// Inputs per position tick: the time since the test started, the measured speed. Output: i*_dse,
//   i*_qse [A] and whether the test is over (then both are 0; the caller ends the run).
// The tests (the frame: at standstill with i*_qse = 0 the slip is zero and theta_e stays at 0, so
//   the synchronous frame is the stationary d axis - a single-phase injection that gives no torque):
//   dc       at standstill, i*_dse = I1 for T_dc, then I2 for T_dc (two levels: an inverter's
//            dead-time drop is a constant voltage that the difference removes) -> Rs from the
//            steady voltage, sigma Ls and the rotor circuit from the transients;
//   ac       at standstill, i*_dse = I_ac sin(2 pi f t) for `cycles` periods at f1, f2, f3 -> the
//            impedance at three frequencies -> Rr, the leakage, Lm;
//   no_load  field oriented (i*_dse of the drive), a PI speed loop (the PPI gains KPS, KIS) ramps
//            the speed to w1 and holds it T_nl, then w2 for T_nl -> Ls (so Lm) from the q voltage,
//            friction at two speeds (Coulomb and viscous) from the current that holds each;
//   coast    field oriented, i*_qse = I_t for T_acc (a torque step: J from the acceleration), then
//            0 for T_cd (the coast-down: friction) -> J, friction.
// Commissioning (ident.commission, a sibling of ident.test in the same table: the same run-takes-the-
//   test rule on a target, the same limits; not an identification test, so the Identify dock and the
//   fit do not list it), run before identification:
//   offsets  PWM off (zero voltage, the current loops' integrators held at zero) for T_off at rest
//            without flux: the measured currents are the sensors' offsets (after the drive's own
//            compensation drive.i_offset_*);
//   rotate   open loop: a current vector of I_rot along a frame the test turns (not the rotor's
//            flux angle): at rest for T_flux (the flux builds up), its electrical frequency ramped
//            0 -> f_rot over T_ramp, then f_rot for `revs` electrical revolutions. The rotor follows
//            with a small slip; the encoder's travel per electrical revolution gives the encoder's
//            direction against the field and the ratio (encoder lines) / (pole pairs).
// No heap, no exceptions: the state is IdentState, the parameters a table like every parameter set.
#include <cstdint>
#include <span>

#include "control/param_spec.h"
#include "control/scalar.h"

namespace smc::control {

enum class IdentTest : unsigned char { none = 0, dc = 1, ac = 2, no_load = 3, coast = 4 };
inline constexpr const char* kIdentTestNameList[] = {"none", "dc", "ac", "no_load", "coast"};
inline constexpr ParamNames kIdentTestNames{kIdentTestNameList, 5};

enum class CommissionTest : unsigned char { none = 0, offsets = 1, rotate = 2 };
inline constexpr const char* kCommissionTestNameList[] = {"none", "offsets", "rotate"};
inline constexpr ParamNames kCommissionTestNames{kCommissionTestNameList, 3};

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_IDENT_PARAMS(X)                                                                                  \
  X(test, "test", "-", 0.0, 0.0, 4.0, true, true, kIdentTestNames,                                           \
    "Identification test: 0 none (a normal run), 1 dc, 2 ac, 3 no_load, 4 coast")                            \
  X(dc_i1_A, "I1", "A", 3.0, 0.0, 50.0, false, true, false, "dc: first current level (d axis, at rest)")     \
  X(dc_i2_A, "I2", "A", 8.0, 0.0, 50.0, false, true, false, "dc: second current level")                      \
  X(dc_step_s, "T_dc", "s", 0.2, 0.0, 60.0, false, true, false,                                              \
    "dc: time at each level (a few rotor time constants Lr/Rr)")                                             \
  X(ac_i_A, "I_ac", "A", 4.0, 0.0, 50.0, false, true, false, "ac: current amplitude (d axis, at rest)")      \
  X(ac_f1_Hz, "f1", "Hz", 3.0, 0.0, 1000.0, false, true, false, "ac: first frequency")                       \
  X(ac_f2_Hz, "f2", "Hz", 15.0, 0.0, 1000.0, false, true, false, "ac: second frequency")                     \
  X(ac_f3_Hz, "f3", "Hz", 60.0, 0.0, 1000.0, false, true, false, "ac: third frequency")                      \
  X(ac_cycles, "cycles", "-", 4.0, 1.0, 1000.0, true, true, true, "ac: periods at each frequency")           \
  X(nl_speed1_rad_per_s, "w1", "rad/s", 20.0, 0.0, 1000.0, false, true, false, "no_load: first speed")       \
  X(nl_speed2_rad_per_s, "w2", "rad/s", 60.0, 0.0, 1000.0, false, true, false, "no_load: second speed")      \
  X(nl_accel_rad_per_s2, "a_nl", "rad/s^2", 200.0, 0.0, 1e5, false, true, false,                             \
    "no_load: rate of the speed reference's ramps")                                                          \
  X(nl_hold_s, "T_nl", "s", 0.4, 0.0, 60.0, false, true, false, "no_load: time at each speed")               \
  X(cd_i_A, "I_t", "A", 2.0, 0.0, 50.0, false, true, false, "coast: i*_qse of the torque step")              \
  X(cd_accel_s, "T_acc", "s", 0.3, 0.0, 60.0, false, true, false, "coast: length of the torque step")        \
  X(cd_coast_s, "T_cd", "s", 0.5, 0.0, 60.0, true, true, false, "coast: time at zero torque after the step") \
  X(commission, "commission", "-", 0.0, 0.0, 2.0, true, true, kCommissionTestNames,                          \
    "Commissioning test: 0 none, 1 offsets (PWM off), 2 rotate (open-loop rotating current)")                \
  X(cm_off_s, "T_off", "s", 0.1, 0.0, 60.0, false, true, false, "offsets: time with the PWM off")            \
  X(cm_i_A, "I_rot", "A", 8.0, 0.0, 50.0, false, true, false, "rotate: current vector amplitude")            \
  X(cm_f_Hz, "f_rot", "Hz", 2.0, 0.0, 100.0, false, true, false,                                             \
    "rotate: electrical frequency of the current vector (low: little slip)")                                 \
  X(cm_flux_s, "T_flux", "s", 0.2, 0.0, 60.0, true, true, false, "rotate: time at rest to build the flux")   \
  X(cm_ramp_s, "T_ramp", "s", 0.5, 0.0, 60.0, true, true, false, "rotate: ramp of the frequency 0 -> f_rot") \
  X(cm_revs, "revs", "-", 4.0, 1.0, 1000.0, true, true, false,                                               \
    "rotate: electrical revolutions at f_rot (the second half is measured)")

#define SMC_IDENT_FIELD(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) real_t name = real_t(def);
struct IdentParams {
  SMC_IDENT_PARAMS(SMC_IDENT_FIELD)
};
#undef SMC_IDENT_FIELD

std::span<const FieldSpec<IdentParams, real_t>> ident_param_table();

inline IdentTest ident_test(const IdentParams& p) noexcept {
  return param_enum(p.test, IdentTest::none);
}
inline CommissionTest commission_test(const IdentParams& p) noexcept {
  return param_enum(p.commission, CommissionTest::none);
}
/// A test (identification or commissioning) runs in place of the position controller.
inline bool ident_active(const IdentParams& p) noexcept {
  return ident_test(p) != IdentTest::none || commission_test(p) != CommissionTest::none;
}

/// The test's length [s] (0 for none; a commissioning test when ident.commission is set).
real_t ident_duration_s(const IdentParams& p) noexcept;

/// Whether a run of the test starts with the rotor flux built up (the drive's prefluxed start): the
/// standstill tests (dc, ac) start without flux, so their transients show the rotor circuit; the
/// field-oriented ones (no_load, coast) and a normal run start fluxed. One rule for the simulator,
/// the virtual target and the firmware, so a recording's scenario says how its run started.
inline bool ident_starts_fluxed(IdentTest test) noexcept {
  return test != IdentTest::dc && test != IdentTest::ac;
}
/// The same rule for a run's ident group: the commissioning tests start at rest without flux.
inline bool ident_run_starts_fluxed(const IdentParams& p) noexcept {
  return commission_test(p) == CommissionTest::none && ident_starts_fluxed(ident_test(p));
}

/// rotate: the angle [rad, electrical] the test's frame has turned t_s after the start.
real_t commission_field_angle_rad(const IdentParams& p, real_t t_s) noexcept;
/// rotate: when the steady rotation starts (T_flux + T_ramp) [s].
inline real_t commission_hold_start_s(const IdentParams& p) noexcept {
  return p.cm_flux_s + p.cm_ramp_s;
}

struct IdentState {
  real_t speed_integral_A = 0;  ///< no_load: the PI speed loop's integral
};

struct IdentCommand {
  real_t i_dse_A, i_qse_A;
  bool done;                           ///< the test is over
  bool open_loop = false;              ///< the frame turns at frame_omega_e (not the rotor's flux angle)
  bool pwm_off = false;                ///< zero voltage (offsets)
  real_t frame_omega_e_rad_per_s = 0;  ///< open_loop: the frame's electrical speed
};

/// The speed loop's gains of the no_load test (the PPI controller's speed loop, controller_params.h).
struct IdentSpeedLoop {
  real_t Kp_A_s_per_rad, Ki_A_per_rad;
};

/// The test's commands at time t_s from its start (`i_dse_A`: the drive's flux current, for the
/// field-oriented tests). dt_s: the position-tick period (the speed loop's integration step); the
/// schedule's steps (levels, frequencies, the end) are taken at t_s + dt_s/2, so a step that falls
/// on a tick falls on the same tick in single and double precision.
IdentCommand ident_step(const IdentParams& p, IdentState& s, real_t t_s, real_t omega_meas_rad_per_s,
                        real_t dt_s, real_t i_dse_A, const IdentSpeedLoop& loop) noexcept;

}  // namespace smc::control
