#pragma once
// The plant's parameters (paper Tables 4-5, spec section 4), defined once in PLANT_PARAMS below.
// The X-macro generates both the struct (with defaults) and the table that validation, the CLI,
// files and the GUI read. Judgement calls of spec section 7 that concern the plant are flags here.
#include <limits>
#include <span>

#include "model/param_table.h"

namespace smc::model {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_PLANT_PARAMS(X)                                                                                  \
  X(R_s_Ohm, "Rs", "Ohm", 0.55, 0.0, 100.0, false, true, false, "Stator resistance (eq. 1)")                 \
  X(L_ls_H, "Lls", "H", 5e-3, 0.0, 10.0, false, true, false, "Stator leakage inductance (eq. 1)")            \
  X(L_m_H, "Lm", "H", 63e-3, 0.0, 10.0, false, true, false, "Magnetising inductance (eq. 1)")                \
  X(L_lr_H, "Llr", "H", 5e-3, 0.0, 10.0, false, true, false,                                                 \
    "Rotor leakage inductance, referred to the stator (eq. 1)")                                              \
  X(R_r_Ohm, "Rr", "Ohm", 0.75, 0.0, 100.0, false, true, false,                                              \
    "Rotor resistance, referred to the stator, without RrEXT (eq. 1)")                                       \
  X(R_c_Ohm, "Rc", "Ohm", 320.0, 0.0, kInf, false, true, false,                                              \
    "Core-loss resistance in parallel with Lm (eq. 1); inf removes core loss")                               \
  X(pole_pairs, "p", "-", 2.0, 1.0, 12.0, true, true, true, "Pole pairs; omega_re = p*omega_r (eqs. 1-2)")   \
  X(torque_includes_p, "p in Te", "-", 1.0, 0.0, 1.0, true, true, true,                                      \
    "1: Te carries the pole-pair factor p (judgement 1); 0: the paper's literal eq. 2")                      \
  X(R_r_ext_Ohm, "RrEXT", "Ohm", 1.0, 0.0, 100.0, true, true, false,                                         \
    "External rotor resistance on the rotor side (Table 4); referred value N^2*RrEXT adds to Rr")            \
  X(turns_ratio, "N", "-", 0.91, 0.0, 10.0, false, true, false, "Stator:rotor turns ratio for RrEXT")        \
  X(r_ext_connected, "RrEXT on", "-", 1.0, 0.0, 1.0, true, true, true,                                       \
    "1: RrEXT is connected (judgement 9), 0: shorted slip rings")                                            \
  X(J_kg_m2, "J", "kg m^2", 0.06, 0.0, 100.0, false, true, false, "Rotor inertia of the machine (eq. 2)")    \
  X(friction_enabled, "friction", "-", 1.0, 0.0, 1.0, true, true, true, "1: friction of eq. 3 acts")         \
  X(F_v_N_m_s_per_rad, "Fv", "N m s/rad", 6.56e-4, 0.0, 10.0, true, true, false, "Viscous friction (eq. 3)") \
  X(F_w_N_m_s2_per_rad2, "Fw", "N m s^2/rad^2", 6.25e-5, 0.0, 10.0, true, true, false,                       \
    "Windage, Fw*w*|w| (eq. 3, judgement 2)")                                                                \
  X(windage_literal, "Fw w^2", "-", 0.0, 0.0, 1.0, true, true, true,                                         \
    "1: the paper's literal Fw*w^2, even in w (it pushes in reverse); 0: Fw*w*|w|")                          \
  X(F_c_N_m, "Fc", "N m", 0.0085, 0.0, 100.0, true, true, false, "Coulomb friction (eq. 3)")                 \
  X(F_s_N_m, "Fs", "N m", 0.0085, 0.0, 100.0, true, true, false, "Static (Stribeck) friction (eq. 3)")       \
  X(F_st, "Fst", "s^2/rad^2", 0.047, 0.0, 1e3, true, true, false,                                            \
    "Stribeck decay, exp(-Fst*w^2) (judgement 3); with stribeck_alt=1 it is a speed in rad/s")               \
  X(stribeck_alt, "Stribeck alt", "-", 0.0, 0.0, 1.0, true, true, true,                                      \
    "1: Stribeck term exp(-(w/Fst)^2) (the alternative reading); 0: exp(-Fst*w^2)")                          \
  X(delta_fric_rad_per_s, "delta_fric", "rad/s", 1e-4, 0.0, 10.0, false, true, false,                        \
    "Width of the smooth sign w/(|w|+delta) (eq. 4)")

#define SMC_DECLARE_FIELD(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) double name = def;
struct PlantParams {
  SMC_PLANT_PARAMS(SMC_DECLARE_FIELD)
};

/// The plant table, in declaration order.
std::span<const FieldSpec<PlantParams>> plant_param_table();

/// Referred rotor resistance actually in circuit: Rr + N^2*RrEXT when connected.
inline double effective_rotor_resistance_Ohm(const PlantParams& p) {
  return p.R_r_Ohm + (p.r_ext_connected != 0.0 ? p.turns_ratio * p.turns_ratio * p.R_r_ext_Ohm : 0.0);
}

}  // namespace smc::model
