//! The executable spec: property suites that state the physics (`cargo test --test
//! properties`). Inputs come from `strategies` (valid by construction, named ranges);
//! case counts are low by default and raised with `PROPTEST_CASES=n`. Each suite also
//! holds tests that feed its checks a deliberately broken input (a flipped sign, a
//! swapped motor, a dropped term) and require them to fail.
//!
//! Laws checked, one line each:
//! - mixer: B · B⁺ = I and B⁺(B w) = w (w in the row space) to round-off × condition number, for every preset and random full-rank 4-, 6- and 8-rotor layouts.
//! - mixer: rank-deficient layouts (one spin for all, rotors on a line, adjacent pairs spinning alike) are rejected with a typed error.
//! - mixer: with equal motors the cross frame's roll and pitch authority is exactly √2 times the plus frame's; thrust and yaw authority are equal.
//! - symmetry: every X-form wrench is the plus-form wrench with its (roll, pitch) moment turned by −π/n (same rotor numbering), for any rotor speeds.
//! - symmetry: with I_x = I_y and K_dx = K_dy, a plus-frame moment about the diagonal flies the cross frame's body-x roll trajectory (rates, attitude, position, rotor speeds, energy) to round-off.
//! - decoupling (exact): a pure roll or pitch command inside the limits leaves the cross frame's Ω_r at trim and makes no yaw moment.
//! - decoupling (exact): the plus frame's Ω_r changes by the closed form, −u2²/(16 L² K_f² Ω_0³) for roll and +u3²/(…) for pitch to second order, remainder within its fourth-order bound.
//! - decoupling (exact): diagonal commands swap the roles (plus keeps Ω_r, cross changes it by u2 u3/(8 L² K_f² Ω_0³)).
//! - decoupling (saturation): a saturated plus roll makes a yaw moment, a saturated pure cross roll does not.
//! - decoupling (closed loop): a cross roll step keeps pitch, yaw and Ω_r at 0 with any options; the plus frame's pitch coupling needs the gyroscopic term and its yaw coupling the Eq 9 term.
//! - energy: hover power equals n K_h (m g/(n K_f))^{3/2} (4 K_h (m g/4 K_f)^{3/2} for quads) for every preset, plus = cross.
//! - energy: plus and cross power agree to second order in a small moment command; the difference is (3/128) K_h w_0^{3/2} x⁴ cos 4α within a sixth-order bound, and halving the command divides it by 16.
//! - energy: the integrated energy of a hover run is P_h t for every integrator, model and preset.
//! - integrators: RK4's global error against a 1e−13 Dormand–Prince reference falls with slope in [3.7, 4.3] on all 16 quad × model × attitude-step runs; Euler's slope is in [0.9, 1.1].
//! - integrators: vertical motion with linear drag matches the closed form within RK4's error bound, in both models.
//! - integrators: torque-free axisymmetric rotation precesses at (I_z − I_t) r/I_t in the body and |L|/I_t in space, conserving kinetic energy and angular momentum within RK4's error bound.
//! - integrators: the quaternion stays unit to 4 ε in every run; hover stays hover for 60 s.
//! - conventions: positive roll lowers the right side, positive pitch lowers the nose, positive yaw turns the nose left, thrust is up.
//! - conventions: clockwise rotors give +z hub torque and count negative in Ω_r = −Ω1 + Ω2 − Ω3 + Ω4; the rotor table of `docs/model.md`; the gyroscopic, Eq 9 and Euler-rate terms have the documented signs; a positive angle error gives a positive moment.
//! - convention search: the crate's plus and cross conventions are found with their own B, mixer, Ω_r and spins; a randomly relabelled frame is found under exactly that relabelling and its mirror image (exactly it once the places are named); inconsistent hand-made rows, mixers and recipes are never found.
//! - linearisation: the analytic Jacobians A and B (paper and reference model, open and closed loop) equal num-dual forward-mode AD of a scalar-generic restatement and central differences of the production derivative, at hover, forward trims and random states; hover attitude poles are the roots of I s³ + Kd s² + Kp s + Ki; Σλ = trace, Πλ = det; the Ω_r sensitivity matches its closed form.
//! - statistics: the 95 % Wilson interval of a proportion contains its estimate, is exactly 0 at k = 0 and 1 at k = n (every k ≤ n for several n), and covers a known probability at its nominal rate (a synthetic claim on a uniform variable); a random stream depends only on (seed, index); Spearman's ρ finds a monotone dependence.
//! - agreement: the crate's eigenvalues (faer) equal nalgebra's Schur eigenvalues within Wilkinson's first-order bound (ε^{1/m} for a defective cluster of m), singular values within Weyl's, staircase ranks equal a staircase on nalgebra's pivoted QR, on every linearisation the crate builds and on random matrices.
//! - budget: the moment budget's seven parts (command, clip, motor lag, rotor reaction, gyroscopic, inertial coupling, c9) add up to J ω̇ of the closed loop's derivative to round-off at random states, commands and switches, both models; a switched-off part is zero, the clip vanishes without limits and the lag without a motor lag.
//! - authority: the support function of the attainable moment set equals the maximum over the slice's vertices and the largest pure moment the ray's exit through the hull, for random 4-, 6- and 8-rotor frames; a turned frame has the turned set; the volume equals a Monte Carlo estimate within four standard errors; plus and cross follow the closed forms along the body axes (pure ratio √2 everywhere, support ratio √2 only mid-range); a point range gives a point; an infeasible collective is a typed error.
//! - robustness: arbitrary finite (and, where typed, non-finite) parameters, layouts, states, commands, run settings and texts give a finite value or a typed error, never a panic.

mod agreement;
mod authority;
mod budget;
mod convention_search;
mod conventions;
mod decoupling;
mod energy;
mod harness;
mod integrators;
mod linearise;
mod mixer;
mod robustness;
mod statistics;
mod strategies;
mod symmetry;
