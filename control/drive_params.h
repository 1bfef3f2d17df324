#pragma once
// Parameters of the drive that runs on the target around the position controller: indirect field
// orientation, the synchronous-frame current loops and the loop rates (spec section 6). One X-macro
// defines the struct (with defaults) and its table, as for every parameter set.
//
// The controller's machine parameters are estimates (hats). They default to the plant's values but
// have no core-loss resistance: the controller ignores Rc, a realistic mismatch (spec section 6).
// What the drive believes of its installation (commissioning, issue 11): the current sensors'
// offsets it compensates, the encoder's direction and lines, the phase order of the motor's wiring.
#include <span>

#include "control/param_spec.h"
#include "control/scalar.h"

namespace smc::control {

enum class PhaseOrder : unsigned char { abc = 0, acb = 1 };
inline constexpr const char* kPhaseOrderNameList[] = {"abc", "acb"};
inline constexpr ParamNames kPhaseOrderNames{kPhaseOrderNameList, 2};

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_DRIVE_PARAMS(X)                                                                                 \
  X(i_dse_ref_A, "i*dse", "A", 8.8, 0.0, 50.0, false, true, false,                                          \
    "Flux-producing current command (judgement 8); rotor flux Lm*i*dse")                                    \
  X(current_bandwidth_Hz, "f_c", "Hz", 500.0, 1.0, 5000.0, true, true, false,                               \
    "Current-loop bandwidth: Kp = 2 pi f_c sigma Ls, Ki = 2 pi f_c (Rs + Rr (Lm/Lr)^2)")                    \
  X(f_current_Hz, "f_i", "Hz", 10000.0, 100.0, 100000.0, true, true, false, "Current-loop (PWM) rate")      \
  X(position_divider, "N_pos", "-", 2.0, 1.0, 1000.0, true, true, true,                                     \
    "Current-loop ticks per position/speed-controller tick (10 kHz / 2 = 5 kHz)")                           \
  X(delay_compensation, "delay comp", "-", 1.0, 0.0, 1.0, true, true, true,                                 \
    "1: advance the inverse-Park angle by 1.5 sample periods for the one-sample computation delay")         \
  X(decoupling, "decoupling", "-", 1.0, 0.0, 1.0, true, true, true,                                         \
    "1: back-EMF (cross-coupling) feed-forward")                                                            \
  X(est_R_s_Ohm, "Rs^", "Ohm", 0.55, 0.0, 100.0, false, true, false, "Controller's stator resistance")      \
  X(est_L_ls_H, "Lls^", "H", 5e-3, 0.0, 10.0, false, true, false, "Controller's stator leakage inductance") \
  X(est_L_m_H, "Lm^", "H", 63e-3, 0.0, 10.0, false, true, false, "Controller's magnetising inductance")     \
  X(est_L_lr_H, "Llr^", "H", 5e-3, 0.0, 10.0, false, true, false, "Controller's rotor leakage inductance")  \
  X(est_R_r_Ohm, "Rr^", "Ohm", 1.578, 0.0, 100.0, false, true, false,                                       \
    "Controller's rotor resistance incl. referred RrEXT (0.75 + 0.828); sets the slip gain Rr^/Lr^")        \
  X(est_pole_pairs, "p^", "-", 2.0, 1.0, 12.0, true, true, true, "Controller's pole pairs")                 \
  X(i_offset_a_A, "i_off,a^", "A", 0.0, -10.0, 10.0, true, true, false,                                     \
    "Offset compensation: subtracted from phase a's current reading (commissioning measures it)")           \
  X(i_offset_b_A, "i_off,b^", "A", 0.0, -10.0, 10.0, true, true, false,                                     \
    "Offset compensation: subtracted from phase b's current reading")                                       \
  X(encoder_direction, "enc dir^", "-", 1.0, -1.0, 1.0, true, true, true,                                   \
    "+1: the encoder counts with the field's positive direction; -1: reversed (the drive negates angle "    \
    "and speed); 0 is taken as +1")                                                                         \
  X(encoder_lines, "lines^", "-", 0.0, 0.0, 1e6, true, true, true,                                          \
    "Encoder lines the counts are converted to an angle with (4 counts each); 0: the encoder's own")        \
  X(phase_order, "phases^", "-", 0.0, 0.0, 1.0, true, true, kPhaseOrderNames,                               \
    "Motor phase order the drive assumes: 0 abc, 1 acb (it swaps its phase b and c outputs and readings)")

#define SMC_DRIVE_FIELD(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) real_t name = real_t(def);
struct DriveParams {
  SMC_DRIVE_PARAMS(SMC_DRIVE_FIELD)
};
#undef SMC_DRIVE_FIELD

std::span<const FieldSpec<DriveParams, real_t>> drive_param_table();

}  // namespace smc::control
