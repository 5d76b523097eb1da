//! The paper's printed equations, encoded as code, and the computed checks of
//! their misprints.
//!
//! Paper: K.K. Ali, A.A. Jaber, "Comparing Dynamic Model and Flight Control of
//! Plus and Cross Quadcopter Configurations" (FME Transactions). "Eq N" below is
//! the paper's equation number. Each `eqN_printed*` function returns the
//! equation exactly as printed (typos included); the consistent counterparts
//! ([`rotation_body_to_world`], [`euler_rate_matrix`], the effectiveness
//! matrices of [`PaperInputs`], [`rigid_body_angular_acceleration`], ...) follow
//! the reference model's conventions: world z up, body x forward, y left, z up,
//! Z-Y-X Euler angles with R = Rz(ψ) Ry(θ) Rx(φ) (body → world), and the wrench
//! u = (u1, u2, u3, u4) = B (Ω1², Ω2², Ω3², Ω4²).
//!
//! [`audit_misprints`] evaluates every check from its [`PaperInputs`] and returns
//! one [`Misprint`] record per check. Ids E1..E15 follow the items 1..15 of the
//! reference model's list of misprints (section 7), one primary check each;
//! E16 onwards are the further checks (second parts of those items, and
//! misprints found beyond that list). Some records confirm an equation
//! ([`Verdict::Consistent`]): they show that the checks discriminate.
//!
//! # What each check computes
//! - **E1, Eq 3** — orthogonality residual max|RᵀR − I| of the printed rotation
//!   matrix, maximised over [`TEST_ANGLES_DEG`].
//! - **E2, Eq 13** — max|T_printed · T⁻¹ − I| with the consistent T⁻¹;
//!   **E16, Eq 14** — max|T · T⁻¹_printed − I| with the consistent T.
//! - **E3, Eq 9** — unit check of M_G = (0, 0, J_r Ω_r) against a moment
//!   (value: exponent distance, see [`crate::units::Dim::exponent_distance`]);
//!   the detail gives the consistent gyroscopic moment ω × (J_r Ω_r e_z) at the
//!   test state.
//! - **E4, Eq 19** — printed cross pitch row against the consistent one
//!   (max difference in units of L K_f/√2).
//! - **E5, Eq 22** — printed cross u-rows against the consistent B: which row
//!   equals which.
//! - **E6, Eq 23** — the printed cross mixer has five rows: B·M − I cannot be
//!   formed (value: number of printed rows). **E19** evaluates the plausible
//!   repair (row 1 completed, the stray row 4 dropped) and the alternative.
//! - **E7, Eq 29** — printed plus u-rows against Eq 25 / the consistent B.
//! - **E8, Eq 30** — max|D⁻¹ B₂₉ M₃₀ D − I| with Eq 29's printed matrix;
//!   **E20** the same with the consistent plus B. D = diag(K_f, ℓ, ℓ, K_h) with
//!   ℓ = L K_f (plus) or L K_f/√2 (cross) makes every entry dimensionless.
//! - **E9, results text** — the wrench direction produced by the text's
//!   "roll right" motor recipe for the plus frame, against a pure positive roll
//!   (value: max-abs difference of the unit wrench directions, scaled by D);
//!   **E30** the same for the cross frame's recipe; **E29** the section 2.1
//!   rotor order against Eq 27.
//! - **E10, Eqs 36/42** — unit of K_d ẋ with Table 1's kg/m against a force.
//! - **E11, Eq 38** — printed with a four-row angular acceleration: cannot be
//!   evaluated (value: length of the printed vector); the detail lists the
//!   unit mismatches of its terms.
//! - **E12, Eqs 39–41** — the printed angular accelerations against the rigid
//!   body J ω̇ = M − ω × Jω − ω × (J_r Ω_r e_z) at a fixed state
//!   ([`TEST_BODY_RATES`], [`TEST_ROTOR_FACTORS`]), max difference over both
//!   frames, in rad/s². **E24/E25/E26** repeat it per equation with the factor
//!   l dropped, to separate the coefficient errors from the double-counted arm.
//! - **E13, Eq 43** — y row of the printed thrust direction against
//!   R e_z = (cφ sθ cψ + sφ sψ, cφ sθ sψ − sφ cψ, cφ cθ); **E21** Eq 45;
//!   **E22** Eq 46 (a copy of Eq 45) against the missing z equation;
//!   **E31** the x and z rows of Eq 43 and Eq 44 (consistent).
//! - **E14, Fig. 17** — hover power 4 K_h (m g/4 K_f)^{3/2} minus the paper's
//!   180 W ([`PAPER_HOVER_POWER_W`]).
//! - **E15, Table 1** — J_r over a thin-rod estimate (1/12) m d² of a propeller
//!   ([`PROP_DIAMETER_M`], [`PROP_MASS_KG`]); **E23** K_h/K_f in metres against
//!   the range C_P D/(2π C_T) of typical propellers; **E33** the figure of merit
//!   that K_h implies at hover (momentum theory).
//! - **E17, Eq 12** — the term d(T⁻¹)/dt η̇ that Eq 12 drops, at the test state.
//! - **E18, Eqs 2–3** — Eq 3 is labelled R_v^b (vehicle → body, the product of
//!   Eq 2) but its third column is that of body → vehicle.
//! - **E27, Eqs 18/20/21**, **E28, Eqs 24–27** — the printed moment rows against
//!   the consistent B (consistent).
//! - **E32, Eqs 35–36** — power of the printed drag −K_d ṙ² (componentwise
//!   square) at [`TEST_VELOCITY`]: positive, so the "drag" feeds energy in.
//!
//! Textual slips that cannot be computed are not encoded: Eq 31 prints the drag
//! law F_d = K_d ṙ² where the text introduces Newton's second law; wrong
//! cross-references ("Substituting Equation 7" for Eq 16 above Eq 34, "Equation
//! 13 will be" above Eq 35, "Equation 23" for Eq 35's force vector, "Going back
//! to Equation 2" for Eq 4, "equation of translation motion (23)" for Eq 35);
//! the legend of Eq 3 calls Φ, Θ, Ψ "pitch, roll, and yaw".

use nalgebra::{Matrix3, Matrix3x4, Matrix4, OMatrix, RowVector4, U4, U5, Vector3, Vector4};
use serde::Serialize;

use crate::units;

/// Test attitudes (φ, θ, ψ) in degrees: non-trivial, away from θ = ±90°.
pub const TEST_ANGLES_DEG: [[f64; 3]; 4] = [
    [20.0, -35.0, 50.0],
    [-40.0, 15.0, -120.0],
    [55.0, 40.0, 10.0],
    [-15.0, -60.0, 170.0],
];

/// Body rates (p, q, r) in rad/s of the test state.
pub const TEST_BODY_RATES: [f64; 3] = [0.7, -1.1, 0.9];

/// Rotor speeds of the test state as multiples of the hover speed
/// Ω_h = √(m g / 4 K_f).
pub const TEST_ROTOR_FACTORS: [f64; 4] = [1.06, 0.95, 1.03, 0.92];

/// World velocity (m/s) of the drag-sign test (components of both signs).
pub const TEST_VELOCITY: [f64; 3] = [-3.0, 2.0, -1.0];

/// Residual at or below which a check counts as consistent (residuals are
/// dimensionless or scaled to order one).
pub const CONSISTENCY_TOLERANCE: f64 = 1e-9;

/// The paper's claim (results, Fig. 17): hover power of both frames, W.
pub const PAPER_HOVER_POWER_W: f64 = 180.0;

/// Relative difference above which a power claim counts as contradicted.
pub const POWER_RELATIVE_TOLERANCE: f64 = 0.05;

/// Estimate: propeller diameter, a 10-inch propeller (10 × 0.0254 m).
pub const PROP_DIAMETER_M: f64 = 10.0 * 0.0254;

/// Estimate: propeller mass, 15 g (a typical 10-inch plastic propeller).
pub const PROP_MASS_KG: f64 = 0.015;

/// J_r above this multiple of the propeller estimate counts as implausible.
pub const JR_IMPLAUSIBLE_RATIO: f64 = 10.0;

/// Estimate: static thrust coefficient C_T (per rev/s, UIUC convention) of
/// typical 8–12-inch multirotor propellers, low and high.
pub const CT_RANGE: [f64; 2] = [0.09, 0.13];

/// Estimate: static power coefficient C_P of the same propellers.
pub const CP_RANGE: [f64; 2] = [0.035, 0.06];

/// Sea-level air density, kg/m³ (ISA).
pub const AIR_DENSITY: f64 = 1.225;

/// Typical hover figure of merit of small propellers, low and high.
pub const FIGURE_OF_MERIT_RANGE: [f64; 2] = [0.5, 0.75];

/// How a printed equation compares with its consistent form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The printed form passes the check.
    Consistent,
    /// The printed form fails the check.
    Misprint,
    /// The printed form cannot even be evaluated (wrong shape).
    CannotEvaluateAsPrinted,
}

/// One computed check of a printed equation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Misprint {
    /// "E1", "E2", ...; E1..E15 follow items 1..15 of the spec's section 7.
    pub id: String,
    /// Where in the paper, e.g. "Eq 3".
    pub equation: String,
    /// Short rendering of the equation as printed.
    pub printed: String,
    /// The consistent form.
    pub consistent: String,
    /// Name of the computed check.
    pub check: String,
    /// The computed residual or difference (finite).
    pub value: f64,
    /// The verdict of the check.
    pub verdict: Verdict,
    /// One or two sentences with the numbers.
    pub detail: String,
}

/// The inputs of the audit, given explicitly (SI units).
///
/// `b_plus` and `b_cross` are the consistent effectiveness matrices, wrench
/// (u1, u2, u3, u4) = B (Ω1², Ω2², Ω3², Ω4²).
#[derive(Debug, Clone, PartialEq)]
pub struct PaperInputs {
    /// Mass m, kg.
    pub mass: f64,
    /// Gravity g, m/s².
    pub gravity: f64,
    /// Arm length L, m.
    pub arm_length: f64,
    /// Thrust constant K_f, N·s².
    pub kf: f64,
    /// Hub-torque constant K_h, N·m·s².
    pub kh: f64,
    /// Rotor inertia J_r, kg·m².
    pub jr: f64,
    /// (I_x, I_y, I_z) of the plus frame, kg·m².
    pub inertia_plus: [f64; 3],
    /// (I_x, I_y, I_z) of the cross frame, kg·m².
    pub inertia_cross: [f64; 3],
    /// Consistent effectiveness matrix of the plus frame.
    pub b_plus: Matrix4<f64>,
    /// Consistent effectiveness matrix of the cross frame.
    pub b_cross: Matrix4<f64>,
}

// ---------------------------------------------------------------------------
// Rotations (Eqs 2, 3) and Euler-rate matrices (Eqs 12-14)
// ---------------------------------------------------------------------------

/// Consistent body → world rotation R = Rz(ψ) Ry(θ) Rx(φ) (angles in radians).
pub fn rotation_body_to_world(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    Matrix3::new(
        cp * ct,
        cp * st * sf - sp * cf,
        cp * st * cf + sp * sf,
        sp * ct,
        sp * st * sf + cp * cf,
        sp * st * cf - cp * sf,
        -st,
        ct * sf,
        ct * cf,
    )
}

/// Eq 2, R_v^b (vehicle → body) as the product of the three printed factor
/// matrices Rx(Φ)ᵀ Ry(Θ)ᵀ Rz(Ψ)ᵀ.
///
/// The text extraction of Eq 2 is garbled; its legible entries (the rows
/// (0, −sin Φ, cos Φ), (sin Θ, 0, cos Θ), (−sin Ψ, cos Ψ, 0), (0, 0, 1)) are
/// those of these passive rotations, so the product equals Rᵀ.
pub fn eq2_reconstructed_world_to_body(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cf, sf, 0.0, -sf, cf);
    let ry = Matrix3::new(ct, 0.0, -st, 0.0, 1.0, 0.0, st, 0.0, ct);
    let rz = Matrix3::new(cp, sp, 0.0, -sp, cp, 0.0, 0.0, 0.0, 1.0);
    rx * ry * rz
}

/// Eq 3 exactly as printed ("R_v^b"; s = sin, c = cos):
///
/// ```text
/// [ cθ cφ   sφ cψ − cφ sψ   cφ sθ cψ + sφ sψ ]
/// [ cθ sφ   sφ sθ + cφ sψ   cφ sθ sψ − sφ cψ ]
/// [ −sθ     sφ cθ           cφ cθ            ]
/// ```
pub fn eq3_printed(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    Matrix3::new(
        ct * cf,
        sf * cp - cf * sp,
        cf * st * cp + sf * sp,
        ct * sf,
        sf * st + cf * sp,
        cf * st * sp - sf * cp,
        -st,
        sf * ct,
        cf * ct,
    )
}

/// Consistent Euler-rate matrix T: (φ̇, θ̇, ψ̇) = T (p, q, r),
/// T = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ/cθ, cφ/cθ]].
pub fn euler_rate_matrix(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (tt, ct) = (theta.tan(), theta.cos());
    Matrix3::new(1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf / ct, cf / ct)
}

/// Consistent T⁻¹: (p, q, r) = T⁻¹ (φ̇, θ̇, ψ̇),
/// T⁻¹ = [[1, 0, −sθ], [0, cφ, sφ cθ], [0, −sφ, cφ cθ]].
pub fn euler_rate_matrix_inv(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    Matrix3::new(1.0, 0.0, -st, 0.0, cf, sf * ct, 0.0, -sf, cf * ct)
}

/// Time derivative of T⁻¹ along (φ̇, θ̇): the term that Eq 12 drops,
/// ω̇ = T⁻¹ η̈ + (dT⁻¹/dt) η̇.
pub fn euler_rate_matrix_inv_derivative(
    phi: f64,
    theta: f64,
    phi_dot: f64,
    theta_dot: f64,
) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let d_phi = Matrix3::new(0.0, 0.0, 0.0, 0.0, -sf, cf * ct, 0.0, -cf, -sf * ct);
    let d_theta = Matrix3::new(0.0, 0.0, -ct, 0.0, 0.0, -sf * st, 0.0, 0.0, -cf * st);
    d_phi * phi_dot + d_theta * theta_dot
}

/// Eq 13 as printed: T = [[1, sin φ tan θ, cos φ tan θ], [0, cos φ, −sin φ],
/// [0, sin φ, cos φ cos θ]] (third row wrong).
pub fn eq13_printed_t(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (tt, ct) = (theta.tan(), theta.cos());
    Matrix3::new(1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf, cf * ct)
}

/// Eq 14 as printed: T⁻¹ = [[1, 0, −sin θ], [0, cos φ, sin φ cos θ],
/// [0, sin φ, cos φ cos θ]] (sign of the (3,2) entry wrong).
pub fn eq14_printed_tinv(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    Matrix3::new(1.0, 0.0, -st, 0.0, cf, sf * ct, 0.0, sf, cf * ct)
}

// ---------------------------------------------------------------------------
// Gyroscopic moment (Eq 9)
// ---------------------------------------------------------------------------

/// Eq 9 as printed: M_G = (0, 0, J_r Ω_r) (unit N·m·s, not a moment).
pub fn eq9_printed_gyro(jr: f64, omega_r: f64) -> Vector3<f64> {
    Vector3::new(0.0, 0.0, jr * omega_r)
}

/// Consistent gyroscopic moment ω × (J_r Ω_r e_z) = J_r Ω_r (q, −p, 0), N·m.
pub fn gyroscopic_moment(jr: f64, omega_r: f64, body_rates: &Vector3<f64>) -> Vector3<f64> {
    body_rates.cross(&Vector3::new(0.0, 0.0, jr * omega_r))
}

/// Residual rotor speed, Eq 10: Ω_r = −Ω1 + Ω2 − Ω3 + Ω4.
pub fn residual_rotor_speed(rotor_speeds: &Vector4<f64>) -> f64 {
    -rotor_speeds[0] + rotor_speeds[1] - rotor_speeds[2] + rotor_speeds[3]
}

// ---------------------------------------------------------------------------
// Cross frame (Eqs 18-23)
// ---------------------------------------------------------------------------

/// Eq 18 as printed (cross roll): M_φ = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2.
pub fn eq18_printed_roll_row(l: f64, kf: f64) -> RowVector4<f64> {
    let a = l * kf / 2f64.sqrt();
    RowVector4::new(-a, -a, a, a)
}

/// Eq 19 as printed (cross pitch): M_θ = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2,
/// a copy of Eq 18.
pub fn eq19_printed_pitch_row(l: f64, kf: f64) -> RowVector4<f64> {
    let a = l * kf / 2f64.sqrt();
    RowVector4::new(-a, -a, a, a)
}

/// Eq 20 as printed (yaw): M_ψ = K_H (Ω1² − Ω2² + Ω3² − Ω4²); Eq 26 is the same.
pub fn eq20_printed_yaw_row(kh: f64) -> RowVector4<f64> {
    RowVector4::new(kh, -kh, kh, -kh)
}

/// Eq 21 as printed: the cross moments (M_φ, M_θ, M_ψ) as rows over Ω_i²:
/// (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2, (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2,
/// (Ω1² − Ω2² + Ω3² − Ω4²) K_H.
pub fn eq21_printed_moments(l: f64, kf: f64, kh: f64) -> Matrix3x4<f64> {
    let a = l * kf / 2f64.sqrt();
    Matrix3x4::new(-a, -a, a, a, -a, a, a, -a, kh, -kh, kh, -kh)
}

/// Eq 22 as printed (cross inputs), rows u1..u4 over Ω_i²:
/// u1 = (Σ Ω_i²) K_f, u2 = (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2 ("roll"),
/// u3 = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2 ("pitch"),
/// u4 = (Ω1² − Ω2² + Ω3² − Ω4²) K_H.
pub fn eq22_printed_b(l: f64, kf: f64, kh: f64) -> Matrix4<f64> {
    let a = l * kf / 2f64.sqrt();
    Matrix4::new(kf, kf, kf, kf, -a, a, a, -a, -a, -a, a, a, kh, -kh, kh, -kh)
}

/// Number of entries in each printed row of Eq 23 (row 1 has only three).
pub const EQ23_PRINTED_ROW_LENGTHS: [usize; 5] = [3, 4, 4, 4, 4];

/// Eq 23 as printed: the cross "motor mix" (Ω1², ..., Ω4²) = ¼ M (u1, ..., u4)
/// with a five-row M (the ¼ included):
///
/// ```text
/// [ 1/K_f  −√2/(L K_f)   (missing)     1/K_H ]
/// [ 1/K_f  −√2/(L K_f)   √2/(L K_f)   −1/K_H ]
/// [ 1/K_f   √2/(L K_f)   √2/(L K_f)    1/K_H ]
/// [ 1/K_f   √2/(L K_f)  −√2/(L K_f)    1/K_H ]
/// [ 1/K_f   √2/(L K_f)  −√2/(L K_f)   −1/K_H ]
/// ```
///
/// Row 1 prints three entries ([`EQ23_PRINTED_ROW_LENGTHS`]); its missing one
/// is `f64::NAN` here, so that the matrix cannot be used by accident.
pub fn eq23_printed_mixer(l: f64, kf: f64, kh: f64) -> OMatrix<f64, U5, U4> {
    let f = 1.0 / kf;
    let m = 2f64.sqrt() / (l * kf);
    let h = 1.0 / kh;
    let rows = [
        [f, -m, f64::NAN, h],
        [f, -m, m, -h],
        [f, m, m, h],
        [f, m, -m, h],
        [f, m, -m, -h],
    ];
    OMatrix::<f64, U5, U4>::from_fn(|i, j| 0.25 * rows[i][j])
}

/// The plausible repair of Eq 23: row 1's missing entry completed with its
/// printed neighbour −√2/(L K_f), and the printed row `dropped_row` (0-based,
/// 0..5) removed. `None` if `dropped_row` is out of range.
pub fn eq23_repaired_mixer(l: f64, kf: f64, kh: f64, dropped_row: usize) -> Option<Matrix4<f64>> {
    if dropped_row >= 5 {
        return None;
    }
    let mut printed = eq23_printed_mixer(l, kf, kh);
    printed[(0, 2)] = printed[(0, 1)];
    let kept: Vec<usize> = (0..5).filter(|&i| i != dropped_row).collect();
    Some(Matrix4::from_fn(|i, j| printed[(kept[i], j)]))
}

// ---------------------------------------------------------------------------
// Plus frame (Eqs 24-30)
// ---------------------------------------------------------------------------

/// Eq 24 as printed (plus roll): M_φ = (Ω4² − Ω2²) L K_f.
pub fn eq24_printed_roll_row(l: f64, kf: f64) -> RowVector4<f64> {
    RowVector4::new(0.0, -l * kf, 0.0, l * kf)
}

/// Eq 25 as printed (plus pitch): M_θ = (Ω3² − Ω1²) L K_f.
pub fn eq25_printed_pitch_row(l: f64, kf: f64) -> RowVector4<f64> {
    RowVector4::new(-l * kf, 0.0, l * kf, 0.0)
}

/// Eq 27 as printed: the plus moments (M_φ, M_θ, M_ψ) as rows over Ω_i²
/// (Eqs 24, 25, 26 stacked).
pub fn eq27_printed_moments(l: f64, kf: f64, kh: f64) -> Matrix3x4<f64> {
    let e = l * kf;
    Matrix3x4::new(0.0, -e, 0.0, e, -e, 0.0, e, 0.0, kh, -kh, kh, -kh)
}

/// Eq 29 as printed (plus inputs; the text extraction loses the labels 28 and
/// 29, its u-lines and matrix agree): u1 = K_f Σ Ω_i², u2 = L K_f (Ω4² − Ω2²),
/// u3 = L K_f (Ω1² − Ω3²), u4 = K_H (Ω1² − Ω2² + Ω3² − Ω4²).
pub fn eq29_printed_b(l: f64, kf: f64, kh: f64) -> Matrix4<f64> {
    let e = l * kf;
    Matrix4::new(
        kf, kf, kf, kf, 0.0, -e, 0.0, e, e, 0.0, -e, 0.0, kh, -kh, kh, -kh,
    )
}

/// The left-hand side of Eq 30 as printed: three entries for four rows.
pub const EQ30_PRINTED_LHS: [&str; 3] = ["Ω1²", "Ω2²", "Ω4²"];

/// Eq 30 as printed, the plus "motor mix" with the ¼ included:
///
/// ```text
/// [ 1/k_f   0            1/(L k_f)    1/k_H ]
/// [ 0      −1/(L k_f)    0           −1/k_H ]
/// [ 1/k_f   0           −1/(L k_f)    1/k_H ]
/// [ 1/k_f   1/(L k_f)    0           −k_H   ]
/// ```
pub fn eq30_printed_mixer(l: f64, kf: f64, kh: f64) -> Matrix4<f64> {
    let f = 1.0 / kf;
    let m = 1.0 / (l * kf);
    let h = 1.0 / kh;
    let rows = [
        [f, 0.0, m, h],
        [0.0, -m, 0.0, -h],
        [f, 0.0, -m, h],
        [f, m, 0.0, -kh],
    ];
    Matrix4::from_fn(|i, j| 0.25 * rows[i][j])
}

/// Effectiveness matrix from a rotor layout: rotor i at `positions[i]` = (x, y)
/// in the body frame, clockwise (seen from above) if `clockwise[i]`; thrust
/// K_f Ω² along z_B, hub torque +K_h Ω² for clockwise rotors and −K_h Ω² for
/// counter-clockwise ones. Rows: u1 = Σ F, u2 = Σ y F, u3 = −Σ x F, u4.
pub fn effectiveness_from_layout(
    positions: &[[f64; 2]; 4],
    clockwise: [bool; 4],
    kf: f64,
    kh: f64,
) -> Matrix4<f64> {
    Matrix4::from_fn(|i, j| match i {
        0 => kf,
        1 => positions[j][1] * kf,
        2 => -positions[j][0] * kf,
        _ => {
            if clockwise[j] {
                kh
            } else {
                -kh
            }
        }
    })
}

// ---------------------------------------------------------------------------
// Angular accelerations (Eqs 39-41)
// ---------------------------------------------------------------------------

fn eq39_41_with_arm_factor(
    euler_rates: &Vector3<f64>,
    omega_r: f64,
    moments: &Vector3<f64>,
    inertia: [f64; 3],
    jr: f64,
    arm_factor: f64,
) -> Vector3<f64> {
    let (phi_d, theta_d, psi_d) = (euler_rates[0], euler_rates[1], euler_rates[2]);
    let [ix, iy, iz] = inertia;
    let (u2, u3, u4) = (moments[0], moments[1], moments[2]);
    Vector3::new(
        psi_d * theta_d * ((iy - iz) / ix) - jr / ix * theta_d * omega_r + arm_factor / ix * u2,
        psi_d * phi_d * ((iy - ix) / iz) + jr / ix * theta_d * omega_r + arm_factor / iy * u3,
        phi_d * theta_d * ((iy - iz) / ix) + arm_factor / iz * u4,
    )
}

/// Eqs 39–41 as printed, (φ̈, θ̈, ψ̈) from the Euler rates, Ω_r and the moments
/// (u2, u3, u4):
/// φ̈ = ψ̇ θ̇ (I_y − I_z)/I_x − (J_r/I_x) θ̇ Ω_r + (l/I_x) u2,
/// θ̈ = ψ̇ φ̇ (I_y − I_x)/I_z + (J_r/I_x) θ̇ Ω_r + (l/I_y) u3,
/// ψ̈ = φ̇ θ̇ (I_y − I_z)/I_x + (l/I_z) u4.
pub fn eq39_41_printed(
    euler_rates: &Vector3<f64>,
    omega_r: f64,
    moments: &Vector3<f64>,
    inertia: [f64; 3],
    jr: f64,
    l: f64,
) -> Vector3<f64> {
    eq39_41_with_arm_factor(euler_rates, omega_r, moments, inertia, jr, l)
}

/// Eqs 39–41 as printed but with the factor l removed from the (l/I) u terms
/// (u2..u4 are moments already): isolates the coefficient misprints.
pub fn eq39_41_printed_without_l(
    euler_rates: &Vector3<f64>,
    omega_r: f64,
    moments: &Vector3<f64>,
    inertia: [f64; 3],
    jr: f64,
) -> Vector3<f64> {
    eq39_41_with_arm_factor(euler_rates, omega_r, moments, inertia, jr, 1.0)
}

/// Consistent rigid-body angular acceleration
/// ω̇ = J⁻¹ (M − ω × Jω − ω × (J_r Ω_r e_z)), J = diag(inertia).
pub fn rigid_body_angular_acceleration(
    body_rates: &Vector3<f64>,
    omega_r: f64,
    moments: &Vector3<f64>,
    inertia: [f64; 3],
    jr: f64,
) -> Vector3<f64> {
    let j = Vector3::from(inertia);
    let h = body_rates.component_mul(&j);
    let rhs = moments - body_rates.cross(&h) - gyroscopic_moment(jr, omega_r, body_rates);
    rhs.component_div(&j)
}

// ---------------------------------------------------------------------------
// Translation (Eqs 35-36, 43-46)
// ---------------------------------------------------------------------------

/// Consistent thrust direction R e_z = (cφ sθ cψ + sφ sψ, cφ sθ sψ − sφ cψ, cφ cθ).
pub fn thrust_direction(phi: f64, theta: f64, psi: f64) -> Vector3<f64> {
    rotation_body_to_world(phi, theta, psi)
        .column(2)
        .into_owned()
}

/// Eq 43 as printed: the thrust direction multiplying u1,
/// (Sφ Sψ + Cφ Sθ Cψ, Sφ Sψ − Cφ Sθ Cψ, Cφ Cθ).
pub fn eq43_printed_thrust_direction(phi: f64, theta: f64, psi: f64) -> Vector3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    Vector3::new(sf * sp + cf * st * cp, sf * sp - cf * st * cp, cf * ct)
}

/// Eq 44 as printed: ẍ = (u1/m)(Sφ Sψ + Cφ Sθ Cψ) − (K_dx/m) ẋ.
pub fn eq44_printed(angles: (f64, f64, f64), u1: f64, mass: f64, kdx: f64, x_dot: f64) -> f64 {
    let (sf, cf) = angles.0.sin_cos();
    let st = angles.1.sin();
    let (sp, cp) = angles.2.sin_cos();
    u1 / mass * (sf * sp + cf * st * cp) - kdx / mass * x_dot
}

/// Eq 45 as printed: ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ.
pub fn eq45_printed(angles: (f64, f64, f64), u1: f64, mass: f64, kdy: f64, y_dot: f64) -> f64 {
    let (sf, cf) = angles.0.sin_cos();
    let st = angles.1.sin();
    let (sp, cp) = angles.2.sin_cos();
    u1 / mass * (cf * sp * st + sf * cp) - kdy / mass * y_dot
}

/// Eq 46 as printed: ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ, a second copy
/// of Eq 45 where the z equation should stand.
pub fn eq46_printed(angles: (f64, f64, f64), u1: f64, mass: f64, kdy: f64, y_dot: f64) -> f64 {
    let (sf, cf) = angles.0.sin_cos();
    let st = angles.1.sin();
    let (sp, cp) = angles.2.sin_cos();
    u1 / mass * (cf * sp * st + sf * cp) - kdy / mass * y_dot
}

/// Eq 36 as printed, F_d = K_d ṙ² read componentwise (K_d ṙ_i²), entering
/// Eq 35 as −F_d.
pub fn eq36_printed_drag(kd: f64, velocity: &Vector3<f64>) -> Vector3<f64> {
    velocity.map(|v| kd * v * v)
}

/// Consistent per-component quadratic drag force −K_d |ṙ_i| ṙ_i (the force, not
/// the subtracted term).
pub fn quadratic_drag_force(kd: f64, velocity: &Vector3<f64>) -> Vector3<f64> {
    velocity.map(|v| -kd * v.abs() * v)
}

// ---------------------------------------------------------------------------
// Power and parameters (Eq 47, Table 1)
// ---------------------------------------------------------------------------

/// Hover rotor speed Ω_h = √(m g / 4 K_f), rad/s.
pub fn hover_rotor_speed(mass: f64, gravity: f64, kf: f64) -> f64 {
    (mass * gravity / (4.0 * kf)).sqrt()
}

/// Hover shaft power from Eq 47 summed over four rotors: 4 K_h Ω_h³
/// = 4 K_h (m g / 4 K_f)^{3/2}, W.
pub fn hover_power(mass: f64, gravity: f64, kf: f64, kh: f64) -> f64 {
    4.0 * kh * (mass * gravity / (4.0 * kf)).powf(1.5)
}

/// Moment of inertia of a thin rod of `mass` and `length` about its centre,
/// (1/12) m d²: an estimate of a two-blade propeller's inertia.
pub fn thin_rod_inertia(mass: f64, length: f64) -> f64 {
    mass * length * length / 12.0
}

/// Ideal (momentum-theory) hover power of `rotors` rotors of `diameter`
/// carrying `weight` in total: n T^{3/2}/√(2 ρ A), T = weight/n, A = π D²/4.
pub fn ideal_hover_power(weight: f64, rotors: f64, diameter: f64, air_density: f64) -> f64 {
    let thrust = weight / rotors;
    let area = std::f64::consts::PI * diameter * diameter / 4.0;
    rotors * thrust.powf(1.5) / (2.0 * air_density * area).sqrt()
}

// ---------------------------------------------------------------------------
// Check helpers
// ---------------------------------------------------------------------------

fn test_angles() -> impl Iterator<Item = (f64, f64, f64)> {
    TEST_ANGLES_DEG
        .iter()
        .map(|a| (a[0].to_radians(), a[1].to_radians(), a[2].to_radians()))
}

fn max_over_angles(f: impl Fn(f64, f64, f64) -> f64) -> f64 {
    test_angles().fold(0.0, |acc, (a, b, c)| acc.max(f(a, b, c)))
}

/// Orthogonality residual max|RᵀR − I|.
pub fn orthogonality_residual(r: &Matrix3<f64>) -> f64 {
    (r.transpose() * r - Matrix3::identity()).amax()
}

/// Max-abs of D⁻¹ B M D − I: the mixer residual with every entry dimensionless
/// (D = diag(`scale`)); zero exactly when M = B⁻¹.
pub fn scaled_mixer_residual(b: &Matrix4<f64>, m: &Matrix4<f64>, scale: &Vector4<f64>) -> f64 {
    let d = Matrix4::from_diagonal(scale);
    let d_inv = Matrix4::from_diagonal(&scale.map(|s| 1.0 / s));
    (d_inv * b * m * d - Matrix4::identity()).amax()
}

/// Max-abs of D⁻¹ (B_printed − B): the row difference in scaled units.
pub fn scaled_b_difference(printed: &Matrix4<f64>, b: &Matrix4<f64>, scale: &Vector4<f64>) -> f64 {
    let d_inv = Matrix4::from_diagonal(&scale.map(|s| 1.0 / s));
    (d_inv * (printed - b)).amax()
}

/// How each printed row compares with the rows of the consistent matrix, for
/// the rows that differ (1-based, "u1".."u4").
fn row_relations(
    label: &str,
    printed: &Matrix4<f64>,
    b: &Matrix4<f64>,
    scale: &Vector4<f64>,
) -> Vec<String> {
    let close = |x: RowVector4<f64>, y: RowVector4<f64>, s: f64| {
        (x - y).amax() / s <= CONSISTENCY_TOLERANCE
    };
    let mut out = Vec::new();
    for i in 0..4 {
        let p = printed.row(i).into_owned();
        if close(p, b.row(i).into_owned(), scale[i]) {
            continue;
        }
        let mut found = None;
        for j in 0..4 {
            let c = b.row(j).into_owned();
            if close(p, c, scale[i]) {
                found = Some(format!("{label} u{} equals consistent u{}", i + 1, j + 1));
            } else if close(p, -c, scale[i]) {
                found = Some(if i == j {
                    format!(
                        "printed u{} = −1 × consistent u{} (sign flipped)",
                        i + 1,
                        j + 1
                    )
                } else {
                    format!("{label} u{} = −1 × consistent u{}", i + 1, j + 1)
                });
            }
            if found.is_some() {
                break;
            }
        }
        out.push(found.unwrap_or_else(|| format!("{label} u{} matches no consistent row", i + 1)));
    }
    out
}

fn residual_verdict(value: f64) -> Verdict {
    if value.is_finite() && value <= CONSISTENCY_TOLERANCE {
        Verdict::Consistent
    } else {
        Verdict::Misprint
    }
}

fn record(head: [&str; 5], value: f64, verdict: Verdict, detail: String) -> Misprint {
    let [id, equation, printed, consistent, check] = head;
    Misprint {
        id: id.to_string(),
        equation: equation.to_string(),
        printed: printed.to_string(),
        consistent: consistent.to_string(),
        check: check.to_string(),
        value,
        verdict,
        detail,
    }
}

fn fmt_vec(v: &Vector3<f64>) -> String {
    format!("({:.4}, {:.4}, {:.4})", v[0], v[1], v[2])
}

fn fmt_row(v: &RowVector4<f64>, unit: f64) -> String {
    format!(
        "({:.0}, {:.0}, {:.0}, {:.0})",
        v[0] / unit,
        v[1] / unit,
        v[2] / unit,
        v[3] / unit
    )
}

/// The fixed test state: attitude, body rates, rotor speeds.
struct TestState {
    angles: (f64, f64, f64),
    rates: Vector3<f64>,
    rotor_speeds: Vector4<f64>,
    omega_r: f64,
}

fn test_state(inputs: &PaperInputs) -> TestState {
    let omega_h = hover_rotor_speed(inputs.mass, inputs.gravity, inputs.kf);
    let rotor_speeds = Vector4::from(TEST_ROTOR_FACTORS) * omega_h;
    let a = TEST_ANGLES_DEG[0];
    TestState {
        angles: (a[0].to_radians(), a[1].to_radians(), a[2].to_radians()),
        rates: Vector3::from(TEST_BODY_RATES),
        omega_r: residual_rotor_speed(&rotor_speeds),
        rotor_speeds,
    }
}

fn unit_check(id: &str) -> Option<units::UnitCheck> {
    units::printed_equation_units()
        .into_iter()
        .find(|c| c.id == id)
}

fn unit_summary(id: &str) -> String {
    match unit_check(id) {
        Some(c) => {
            let mm = c.mismatches();
            if mm.is_empty() {
                format!("{id}: every term has the unit {} of the left side", c.lhs)
            } else {
                let terms: Vec<String> = mm.iter().map(|(t, d)| format!("{t} [{d}]")).collect();
                format!(
                    "{id}: left side {}, mismatched terms {}",
                    c.lhs,
                    terms.join(", ")
                )
            }
        }
        None => format!("{id}: no unit check"),
    }
}

// ---------------------------------------------------------------------------
// The audit
// ---------------------------------------------------------------------------

/// Evaluates every check of the module from `inputs` and returns one record
/// per check, E1..E15 first (the spec's section 7 items), then E16 onwards.
pub fn audit_misprints(inputs: &PaperInputs) -> Vec<Misprint> {
    let mut out = Vec::new();
    let l = inputs.arm_length;
    let kf = inputs.kf;
    let kh = inputs.kh;
    let jr = inputs.jr;
    let a = l * kf / 2f64.sqrt();
    let scale_plus = Vector4::new(kf, l * kf, l * kf, kh);
    let scale_cross = Vector4::new(kf, a, a, kh);
    let st = test_state(inputs);
    let (phi0, theta0, psi0) = st.angles;

    // E1: Eq 3 orthogonality.
    let res_printed = max_over_angles(|f, t, p| orthogonality_residual(&eq3_printed(f, t, p)));
    let res_consistent =
        max_over_angles(|f, t, p| orthogonality_residual(&rotation_body_to_world(f, t, p)));
    let diff_entries: Vec<String> = {
        let d = eq3_printed(phi0, theta0, psi0) - rotation_body_to_world(phi0, theta0, psi0);
        (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .filter(|&(i, j)| d[(i, j)].abs() > CONSISTENCY_TOLERANCE)
            .map(|(i, j)| format!("({},{})", i + 1, j + 1))
            .collect()
    };
    out.push(record(
        [
            "E1",
            "Eq 3",
            "R = [[cθ cφ, sφ cψ − cφ sψ, cφ sθ cψ + sφ sψ], [cθ sφ, sφ sθ + cφ sψ, cφ sθ sψ − sφ cψ], [−sθ, sφ cθ, cφ cθ]]",
            "R = Rz(ψ) Ry(θ) Rx(φ) = [[cψ cθ, cψ sθ sφ − sψ cφ, cψ sθ cφ + sψ sφ], [sψ cθ, sψ sθ sφ + cψ cφ, sψ sθ cφ − cψ sφ], [−sθ, cθ sφ, cθ cφ]]",
            "orthogonality residual max|RᵀR − I| over the test angles",
        ],
        res_printed,
        residual_verdict(res_printed),
        format!(
            "The printed matrix has max|RᵀR − I| = {res_printed:.4} over {} test attitudes (consistent R: {res_consistent:.1e}); at (φ,θ,ψ) = {:?}° it differs from R in entries {}.",
            TEST_ANGLES_DEG.len(),
            TEST_ANGLES_DEG[0],
            diff_entries.join(", ")
        ),
    ));

    // E2: Eq 13.
    let e2 = max_over_angles(|f, t, _| {
        (eq13_printed_t(f, t) * euler_rate_matrix_inv(f, t) - Matrix3::identity()).amax()
    });
    let e2_both = max_over_angles(|f, t, _| {
        (eq13_printed_t(f, t) * eq14_printed_tinv(f, t) - Matrix3::identity()).amax()
    });
    let e2_cons = max_over_angles(|f, t, _| {
        (euler_rate_matrix(f, t) * euler_rate_matrix_inv(f, t) - Matrix3::identity()).amax()
    });
    out.push(record(
        [
            "E2",
            "Eq 13",
            "T = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ, cφ cθ]]",
            "T = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ/cθ, cφ/cθ]]",
            "max|T_printed · T⁻¹ − I| over the test angles",
        ],
        e2,
        residual_verdict(e2),
        format!(
            "With the consistent T⁻¹, the printed T gives max|T T⁻¹ − I| = {e2:.4} (both printed: {e2_both:.4}; both consistent: {e2_cons:.1e}); the third row is wrong."
        ),
    ));

    // E3: Eq 9.
    let gyro_printed = eq9_printed_gyro(jr, st.omega_r);
    let gyro = gyroscopic_moment(jr, st.omega_r, &st.rates);
    let (e3, e3_detail_units) = match unit_check("Eq 9") {
        Some(c) => {
            let dist = c
                .mismatches()
                .iter()
                .map(|(_, d)| d.exponent_distance(c.lhs))
                .max()
                .unwrap_or(0);
            let shown: Vec<String> = c
                .rhs_terms
                .iter()
                .map(|(t, d)| format!("{t} has unit {d}"))
                .collect();
            (
                f64::from(dist),
                format!("{}, the left side (a moment) {}", shown.join(", "), c.lhs),
            )
        }
        None => (0.0, String::from("unit check missing")),
    };
    out.push(record(
        [
            "E3",
            "Eq 9",
            "M_G = (0, 0, J_r Ω_r)",
            "M_G = ω × (J_r Ω_r e_z) = J_r Ω_r (q, −p, 0); the yaw reaction is J_r Ω̇_r",
            "unit exponent distance between J_r Ω_r and a moment",
        ],
        e3,
        if e3 > 0.0 { Verdict::Misprint } else { Verdict::Consistent },
        format!(
            "{e3_detail_units} (exponent distance {e3}). At the test state (Ω_r = {:.2} rad/s, ω = {}) the printed M_G = {} N·m·s while ω × (J_r Ω_r e_z) = {} N·m.",
            st.omega_r,
            fmt_vec(&st.rates),
            fmt_vec(&gyro_printed),
            fmt_vec(&gyro)
        ),
    ));

    // E4: Eq 19 vs Eq 21 row 2 and the consistent cross pitch row.
    let p19 = eq19_printed_pitch_row(l, kf);
    let b_pitch = inputs.b_cross.row(2).into_owned();
    let e4 = (p19 - b_pitch).amax() / a;
    let e4_eq18 = (p19 - eq18_printed_roll_row(l, kf)).amax() / a;
    let eq21_row2 = eq21_printed_moments(l, kf, kh).row(1).into_owned();
    let e4_eq21 = (eq21_row2 - b_pitch).amax() / a;
    out.push(record(
        [
            "E4",
            "Eq 19",
            "M_θ = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2 (same as Eq 18)",
            "M_θ = (Ω2² + Ω3² − Ω1² − Ω4²) L K_f/√2 (Eq 21 row 2)",
            "max difference of the pitch row, in units of L K_f/√2",
        ],
        e4,
        residual_verdict(e4),
        format!(
            "Printed Eq 19 row {} differs from the consistent pitch row {} by up to {e4:.3} (units of L K_f/√2); it equals Eq 18 (difference {e4_eq18:.1e}), while Eq 21 row 2 matches the consistent row (difference {e4_eq21:.1e}).",
            fmt_row(&p19, a),
            fmt_row(&b_pitch, a)
        ),
    ));

    // E5: Eq 22 swaps u2 and u3.
    let b22 = eq22_printed_b(l, kf, kh);
    let e5 = scaled_b_difference(&b22, &inputs.b_cross, &scale_cross);
    let rel22 = row_relations("printed", &b22, &inputs.b_cross, &scale_cross);
    out.push(record(
        [
            "E5",
            "Eq 22",
            "u2 = (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2 (roll), u3 = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2 (pitch)",
            "u2 = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2, u3 = (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2 (Eq 21)",
            "row comparison of the printed u-rows with the consistent cross B",
        ],
        e5,
        residual_verdict(e5),
        format!(
            "Max scaled row difference {e5:.3}: {}.",
            if rel22.is_empty() { String::from("all rows agree") } else { rel22.join("; ") }
        ),
    ));

    // E6: Eq 23 five rows.
    let m23 = eq23_printed_mixer(l, kf, kh);
    let rows23 = m23.nrows();
    let missing23 = m23.iter().filter(|x| x.is_nan()).count();
    out.push(record(
        [
            "E6",
            "Eq 23",
            "(Ω1², ..., Ω4²) = ¼ M (u1, ..., u4) with a 5×4 M whose first row has three entries",
            "(Ω1², ..., Ω4²) = B_cross⁻¹ (u1, ..., u4), a 4×4 matrix",
            "B_cross · M − I",
        ],
        rows23 as f64,
        if rows23 == 4 && missing23 == 0 {
            Verdict::Misprint
        } else {
            Verdict::CannotEvaluateAsPrinted
        },
        format!(
            "The printed mixer has {rows23} rows for 4 rotors (row lengths {:?}, {missing23} entry missing), so B·M (4×4 times {rows23}×4) cannot be formed; see E19 for the repaired matrix.",
            EQ23_PRINTED_ROW_LENGTHS
        ),
    ));

    // E7: Eq 29 u3 sign.
    let b29 = eq29_printed_b(l, kf, kh);
    let e7 = scaled_b_difference(&b29, &inputs.b_plus, &scale_plus);
    let rel29 = row_relations("printed", &b29, &inputs.b_plus, &scale_plus);
    let eq25_vs_b =
        (eq25_printed_pitch_row(l, kf) - inputs.b_plus.row(2).into_owned()).amax() / (l * kf);
    out.push(record(
        [
            "E7",
            "Eq 29",
            "u3 = L K_f (Ω1² − Ω3²); matrix row 3 = (L K_f, 0, −L K_f, 0)",
            "u3 = L K_f (Ω3² − Ω1²) (Eq 25)",
            "row comparison of the printed u-rows with the consistent plus B",
        ],
        e7,
        residual_verdict(e7),
        format!(
            "Max scaled row difference {e7:.3} (units of L K_f): {}; Eq 25 itself matches the consistent pitch row (difference {eq25_vs_b:.1e}).",
            if rel29.is_empty() { String::from("all rows agree") } else { rel29.join("; ") }
        ),
    ));

    // E8: Eq 30 against Eq 29's printed matrix.
    let m30 = eq30_printed_mixer(l, kf, kh);
    let e8 = scaled_mixer_residual(&b29, &m30, &scale_plus);
    out.push(record(
        [
            "E8",
            "Eq 30",
            "(Ω1², Ω2², Ω4²) = ¼ [[1/k_f, 0, 1/(L k_f), 1/k_H], [0, −1/(L k_f), 0, −1/k_H], [1/k_f, 0, −1/(L k_f), 1/k_H], [1/k_f, 1/(L k_f), 0, −k_H]] u",
            "(Ω1², ..., Ω4²) = B⁻¹ u, B⁻¹ = [[1/(4K_f), 0, −1/(2L K_f), 1/(4K_h)], [1/(4K_f), −1/(2L K_f), 0, −1/(4K_h)], [1/(4K_f), 0, 1/(2L K_f), 1/(4K_h)], [1/(4K_f), 1/(2L K_f), 0, −1/(4K_h)]]",
            "max|D⁻¹ B₂₉ M₃₀ D − I| with Eq 29's printed matrix",
        ],
        e8,
        residual_verdict(e8),
        format!(
            "Eq 30 is not the inverse of Eq 29's printed matrix: scaled residual {e8:.3}. Its left side lists {} entries for 4 rows, row 2 lacks 1/k_f, row 4 ends in −k_H (so −k_H u4 has unit {} instead of s⁻²), and the moment columns carry 1/(4 L k_f) where the inverse needs 1/(2 L k_f).",
            EQ30_PRINTED_LHS.len(),
            unit_check("Eq 30 row 4")
                .and_then(|c| c.term("k_H u4"))
                .map(|d| d.to_string())
                .unwrap_or_default()
        ),
    ));

    // E9: results text, plus roll recipe.
    let delta = 0.05 * st.rotor_speeds[0] * st.rotor_speeds[0];
    let direction_residual = |b: &Matrix4<f64>, dw: Vector4<f64>, scale: &Vector4<f64>| {
        let du = (b * dw).component_div(scale);
        let n = du.norm();
        let dir = if n > 0.0 { du / n } else { du };
        (dir - Vector4::new(0.0, 1.0, 0.0, 0.0)).amax()
    };
    let dw_text_plus = Vector4::new(-delta, 0.0, delta, 0.0);
    let e9 = direction_residual(&inputs.b_plus, dw_text_plus, &scale_plus);
    let du9 = (inputs.b_plus * dw_text_plus).component_div(&scale_plus) / delta;
    let dw_roll_plus = Vector4::new(0.0, -delta, 0.0, delta);
    let e9_ok = direction_residual(&inputs.b_plus, dw_roll_plus, &scale_plus);
    out.push(record(
        [
            "E9",
            "Results text (plus roll)",
            "to roll the plus frame right, increase motor 3 and decrease motor 1",
            "roll right (positive roll) = increase motor 4 (left), decrease motor 2 (right), Eq 24",
            "max difference between the unit wrench direction of the recipe and a pure positive roll",
        ],
        e9,
        residual_verdict(e9),
        format!(
            "Raising Ω3² and lowering Ω1² by δ gives Δu/δ = ({:.2} K_f, {:.2} L K_f, {:.2} L K_f, {:.2} K_h): no roll, a pitch moment; direction residual {e9:.3} (the Eq 24 recipe: {e9_ok:.1e}).",
            du9[0], du9[1], du9[2], du9[3]
        ),
    ));

    // E10: Eq 36 vs Eq 42 units.
    let (e10, e10_detail) = match unit_check("Eq 42") {
        Some(c) => match c.term("K_d ṙ") {
            Some(d) => (
                f64::from(d.exponent_distance(c.lhs)),
                format!(
                    "With Table 1's K_d in {}, Eq 42's K_d ṙ has unit {d} while m r̈ has {}",
                    units::KG_PER_M,
                    c.lhs
                ),
            ),
            None => (0.0, String::from("term missing")),
        },
        None => (0.0, String::from("unit check missing")),
    };
    out.push(record(
        [
            "E10",
            "Eq 36 / Eq 42",
            "F_d = K_d ṙ² (Eq 36) and m r̈ = ... − K_d ṙ (Eq 42), K_d in kg/m (Table 1)",
            "one drag law: quadratic F_d = −K_d |ṙ| ṙ with K_d in kg/m, or linear −K_d ṙ with K_d in kg/s",
            "unit exponent distance between K_d ṙ (kg/m) and a force",
        ],
        e10,
        if e10 > 0.0 { Verdict::Misprint } else { Verdict::Consistent },
        format!(
            "{e10_detail} (exponent distance {e10}); {}.",
            unit_summary("Eq 36")
        ),
    ));

    // E11: Eq 38.
    let eq38_len = EQ38_PRINTED_ACCELERATION.len();
    out.push(record(
        [
            "E11",
            "Eq 38",
            "J (φ̈, θ̈, ψ̈, ψ̈) + ω × Jω + [p q r] + (0, 0, J_r Ω) = (l u2, l u3, u1)",
            "J ω̇ + ω × Jω + ω × (J_r Ω_r e_z) = (u2, u3, u4)",
            "shape and units of the printed angular balance",
        ],
        eq38_len as f64,
        if eq38_len == 3 {
            Verdict::Misprint
        } else {
            Verdict::CannotEvaluateAsPrinted
        },
        format!(
            "The 3×3 inertia multiplies a {eq38_len}-row vector ({}), so the product is undefined; the right side is ({}). {}.",
            EQ38_PRINTED_ACCELERATION.join(", "),
            EQ38_PRINTED_RHS.join(", "),
            unit_summary("Eq 38")
        ),
    ));

    // E12 and E24-E26: Eqs 39-41 at the test state, both frames.
    let w = st.rotor_speeds.component_mul(&st.rotor_speeds);
    let frames = [
        ("plus", inputs.b_plus, inputs.inertia_plus),
        ("cross", inputs.b_cross, inputs.inertia_cross),
    ];
    let mut e12 = 0.0_f64;
    let mut per_eq_no_l = [0.0_f64; 3];
    let mut e12_parts = Vec::new();
    for (name, b, inertia) in frames.iter() {
        let u = b * w;
        let moments = Vector3::new(u[1], u[2], u[3]);
        let printed = eq39_41_printed(&st.rates, st.omega_r, &moments, *inertia, jr, l);
        let no_l = eq39_41_printed_without_l(&st.rates, st.omega_r, &moments, *inertia, jr);
        let cons = rigid_body_angular_acceleration(&st.rates, st.omega_r, &moments, *inertia, jr);
        e12 = e12.max((printed - cons).amax());
        for (k, slot) in per_eq_no_l.iter_mut().enumerate() {
            *slot = slot.max((no_l[k] - cons[k]).abs());
        }
        e12_parts.push(format!(
            "{name}: printed {} vs rigid body {} rad/s²",
            fmt_vec(&printed),
            fmt_vec(&cons)
        ));
    }
    out.push(record(
        [
            "E12",
            "Eqs 39–41",
            "φ̈ = ψ̇θ̇ (I_y − I_z)/I_x − (J_r/I_x) θ̇ Ω_r + (l/I_x) u2; θ̈ = ψ̇φ̇ (I_y − I_x)/I_z + (J_r/I_x) θ̇ Ω_r + (l/I_y) u3; ψ̈ = φ̇θ̇ (I_y − I_z)/I_x + (l/I_z) u4",
            "ṗ = [q r (I_y − I_z) − J_r q Ω_r + u2]/I_x; q̇ = [p r (I_z − I_x) + J_r p Ω_r + u3]/I_y; ṙ = [p q (I_x − I_y) + u4]/I_z",
            "max difference of the angular accelerations at the test state (both frames), rad/s²",
        ],
        e12,
        residual_verdict(e12),
        format!(
            "At ω = {} rad/s, rotor speeds {:?} × Ω_h (Ω_r = {:.2} rad/s): {}; max difference {e12:.3} rad/s².",
            fmt_vec(&st.rates),
            TEST_ROTOR_FACTORS,
            st.omega_r,
            e12_parts.join("; ")
        ),
    ));

    // E13: Eq 43 y row.
    let e13 = max_over_angles(|f, t, p| {
        (eq43_printed_thrust_direction(f, t, p)[1] - thrust_direction(f, t, p)[1]).abs()
    });
    let e13_neg = max_over_angles(|f, t, p| {
        (eq43_printed_thrust_direction(f, t, p)[1] + thrust_direction(f, t, p)[1]).abs()
    });
    out.push(record(
        [
            "E13",
            "Eq 43",
            "y row: (Sφ Sψ − Cφ Sθ Cψ) u1",
            "y row: (Cφ Sθ Sψ − Sφ Cψ) u1",
            "max|printed − (R e_z)_y| over the test angles",
        ],
        e13,
        residual_verdict(e13),
        format!(
            "The printed y component of the thrust direction differs from (R e_z)_y by up to {e13:.4} (per unit u1) over {} test attitudes, and from −(R e_z)_y by up to {e13_neg:.4}: not a plain sign slip (it reads as the x row with the sign of Cφ Sθ Cψ flipped).",
            TEST_ANGLES_DEG.len()
        ),
    ));

    // E14: hover power.
    let p_hover = hover_power(inputs.mass, inputs.gravity, kf, kh);
    let omega_h = hover_rotor_speed(inputs.mass, inputs.gravity, kf);
    let e14 = p_hover - PAPER_HOVER_POWER_W;
    out.push(record(
        [
            "E14",
            "Fig. 17 / Table 1 / Eq 47",
            "hover power of the collective = 180 W",
            "P_h = 4 K_h Ω_h³ = 4 K_h (m g/4 K_f)^{3/2}",
            "P_h(Table 1) − 180 W",
        ],
        e14,
        if (e14 / PAPER_HOVER_POWER_W).abs() > POWER_RELATIVE_TOLERANCE {
            Verdict::Misprint
        } else {
            Verdict::Consistent
        },
        format!(
            "Ω_h = {omega_h:.2} rad/s gives P_h = {p_hover:.1} W with Table 1's values, {e14:.1} W ({:.0} %) above the paper's {PAPER_HOVER_POWER_W} W.",
            100.0 * e14 / PAPER_HOVER_POWER_W
        ),
    ));

    // E15: Jr.
    let jr_est = thin_rod_inertia(PROP_MASS_KG, PROP_DIAMETER_M);
    let e15 = jr / jr_est;
    out.push(record(
        [
            "E15",
            "Table 1 (J_r)",
            "J_r = 0.0045 kg·m²",
            "a propeller-and-rotor inertia of order 1e-5 to 1e-4 kg·m²",
            "J_r / (1/12) m d² of a thin-rod propeller estimate",
        ],
        e15,
        if e15 > JR_IMPLAUSIBLE_RATIO {
            Verdict::Misprint
        } else {
            Verdict::Consistent
        },
        format!(
            "J_r = {jr} kg·m² is {:.0} % of I_x (plus) and {:.0} % (cross), and {e15:.0} times the estimate {jr_est:.2e} kg·m² of a {:.3} m, {} kg propeller taken as a thin rod (an estimate).",
            100.0 * jr / inputs.inertia_plus[0],
            100.0 * jr / inputs.inertia_cross[0],
            PROP_DIAMETER_M,
            PROP_MASS_KG
        ),
    ));

    // E16: Eq 14.
    let e16 = max_over_angles(|f, t, _| {
        (euler_rate_matrix(f, t) * eq14_printed_tinv(f, t) - Matrix3::identity()).amax()
    });
    out.push(record(
        [
            "E16",
            "Eq 14",
            "T⁻¹ = [[1, 0, −sθ], [0, cφ, sφ cθ], [0, sφ, cφ cθ]]",
            "T⁻¹ = [[1, 0, −sθ], [0, cφ, sφ cθ], [0, −sφ, cφ cθ]]",
            "max|T · T⁻¹_printed − I| over the test angles",
        ],
        e16,
        residual_verdict(e16),
        format!(
            "With the consistent T, the printed T⁻¹ gives max|T T⁻¹ − I| = {e16:.4} (spec section 7 item 2, second part): the (3,2) entry has the wrong sign."
        ),
    ));

    // E17: Eq 12 drops dT⁻¹/dt η̇.
    let eta_dot = euler_rate_matrix(phi0, theta0) * st.rates;
    let missing = euler_rate_matrix_inv_derivative(phi0, theta0, eta_dot[0], eta_dot[1]) * eta_dot;
    let e17 = missing.amax();
    out.push(record(
        [
            "E17",
            "Eq 12",
            "(ṗ, q̇, ṙ) = T⁻¹ (φ̈, θ̈, ψ̈)",
            "(ṗ, q̇, ṙ) = T⁻¹ (φ̈, θ̈, ψ̈) + (dT⁻¹/dt) (φ̇, θ̇, ψ̇)",
            "max-abs of the dropped term (dT⁻¹/dt) η̇ at the test state, rad/s²",
        ],
        e17,
        residual_verdict(e17),
        format!(
            "At (φ,θ,ψ) = {:?}° and ω = {} rad/s the dropped term is {} rad/s² (exact only when the Euler rates or the angles vanish).",
            TEST_ANGLES_DEG[0],
            fmt_vec(&st.rates),
            fmt_vec(&missing)
        ),
    ));

    // E18: Eq 2 / Eq 3 labels.
    let e18 = max_over_angles(|f, t, p| {
        (eq3_printed(f, t, p).column(2) - eq2_reconstructed_world_to_body(f, t, p).column(2)).amax()
    });
    let e18_b2v = max_over_angles(|f, t, p| {
        (eq3_printed(f, t, p).column(2) - rotation_body_to_world(f, t, p).column(2)).amax()
    });
    let eq2_vs_rt = max_over_angles(|f, t, p| {
        (eq2_reconstructed_world_to_body(f, t, p) - rotation_body_to_world(f, t, p).transpose())
            .amax()
    });
    out.push(record(
        [
            "E18",
            "Eqs 2–3 (labels), Eq 35",
            "Eq 3 labelled R_v^b (vehicle → body, Eq 2); Eq 35 rotates the thrust with R_v^b",
            "Eq 3's entries (third row and column) are those of R_b^v (body → vehicle), which Eq 42 uses",
            "max difference of Eq 3's third column from that of Eq 2's R_v^b",
        ],
        e18,
        residual_verdict(e18),
        format!(
            "Eq 3's third column differs from Eq 2's (reconstructed, = Rᵀ to {eq2_vs_rt:.1e}) by up to {e18:.4} but equals the body → vehicle R e_z to {e18_b2v:.1e}; so Eq 3 is R_b^v mislabelled R_v^b, and Eq 35's R_v^b should be R_b^v as in Eq 42."
        ),
    ));

    // E19: Eq 23 repaired.
    let rep_drop4 = eq23_repaired_mixer(l, kf, kh, 3);
    let rep_drop5 = eq23_repaired_mixer(l, kf, kh, 4);
    let b21 = {
        let mut m = inputs.b_cross;
        let mom = eq21_printed_moments(l, kf, kh);
        let u1 = b22.row(0).into_owned();
        m.set_row(0, &u1);
        for i in 0..3 {
            m.set_row(i + 1, &mom.row(i));
        }
        m
    };
    match (rep_drop4, rep_drop5) {
        (Some(m4), Some(m5)) => {
            let r4 = scaled_mixer_residual(&inputs.b_cross, &m4, &scale_cross);
            let r5 = scaled_mixer_residual(&inputs.b_cross, &m5, &scale_cross);
            let r21 = scaled_mixer_residual(&b21, &m4, &scale_cross);
            let r22 = scaled_mixer_residual(&b22, &m4, &scale_cross);
            out.push(record(
                [
                    "E19",
                    "Eq 23 (repaired)",
                    "Eq 23 with row 1 completed by −√2/(L K_f) and the printed row 4 dropped",
                    "B_cross⁻¹",
                    "max|D⁻¹ B M D − I| of the repaired cross mixer",
                ],
                r4,
                residual_verdict(r4),
                format!(
                    "Completing row 1 and dropping printed row 4 gives the inverse (residual {r4:.1e}; also of Eq 21's matrix: {r21:.1e}, but not of Eq 22's: {r22:.3}); dropping row 5 instead leaves {r5:.3} (its u4 sign is wrong)."
                ),
            ));
        }
        _ => out.push(record(
            ["E19", "Eq 23 (repaired)", "", "B_cross⁻¹", "repair"],
            0.0,
            Verdict::CannotEvaluateAsPrinted,
            String::from("repair could not be formed"),
        )),
    }

    // E20: Eq 30 against the consistent plus B.
    let e20 = scaled_mixer_residual(&inputs.b_plus, &m30, &scale_plus);
    out.push(record(
        [
            "E20",
            "Eq 30",
            "the printed plus mixer of Eq 30 (see E8)",
            "B_plus⁻¹",
            "max|D⁻¹ B M₃₀ D − I| with the consistent plus B",
        ],
        e20,
        residual_verdict(e20),
        format!("Eq 30 is not the inverse of the consistent plus matrix either: scaled residual {e20:.3}."),
    ));

    // E21: Eq 45.
    let e21 = max_over_angles(|f, t, p| {
        (eq45_printed((f, t, p), 1.0, 1.0, 0.0, 0.0) - thrust_direction(f, t, p)[1]).abs()
    });
    out.push(record(
        [
            "E21",
            "Eq 45",
            "ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ",
            "ÿ = (u1/m)(Cφ Sθ Sψ − Sφ Cψ) − (K_dy/m) ẏ",
            "max|printed thrust coefficient − (R e_z)_y| over the test angles",
        ],
        e21,
        residual_verdict(e21),
        format!(
            "The sign of Sφ Cψ is wrong: the coefficient of u1/m differs from (R e_z)_y by up to {e21:.4}; it also disagrees with Eq 43's y row."
        ),
    ));

    // E22: Eq 46 is a copy of Eq 45; the z equation is missing.
    let hover_u1 = inputs.mass * inputs.gravity;
    let e22 = max_over_angles(|f, t, p| {
        let printed = eq46_printed((f, t, p), hover_u1, inputs.mass, 0.0, 0.0);
        let z_dd = hover_u1 / inputs.mass * thrust_direction(f, t, p)[2] - inputs.gravity;
        (printed - z_dd).abs()
    });
    let dup = max_over_angles(|f, t, p| {
        (eq46_printed((f, t, p), hover_u1, inputs.mass, 0.0, 0.0)
            - eq45_printed((f, t, p), hover_u1, inputs.mass, 0.0, 0.0))
        .abs()
    });
    out.push(record(
        [
            "E22",
            "Eq 46",
            "ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ (again)",
            "z̈ = (u1/m) Cφ Cθ − g − (K_dz/m) ż",
            "max|Eq 46 − z̈| at u1 = m g, zero velocity, over the test angles, m/s²",
        ],
        e22,
        residual_verdict(e22),
        format!(
            "Eq 46 equals Eq 45 (difference {dup:.1e}), so the z equation is missing; at u1 = m g it differs from the consistent z̈ by up to {e22:.3} m/s²."
        ),
    ));

    // E23: Kh/Kf.
    let ratio = kh / kf;
    let lo = CP_RANGE[0] * PROP_DIAMETER_M / (2.0 * std::f64::consts::PI * CT_RANGE[1]);
    let hi = CP_RANGE[1] * PROP_DIAMETER_M / (2.0 * std::f64::consts::PI * CT_RANGE[0]);
    out.push(record(
        [
            "E23",
            "Table 1 (K_h/K_f)",
            "K_h/K_f = 1.3858e-6/1.3328e-5 m",
            "K_h/K_f = C_P D/(2π C_T), about 0.01–0.03 m for 8–12-inch propellers",
            "K_h/K_f in metres against the typical range",
        ],
        ratio,
        if (lo..=hi).contains(&ratio) {
            Verdict::Consistent
        } else {
            Verdict::Misprint
        },
        format!(
            "K_h/K_f = {ratio:.4} m, {:.1} times the upper end of the range {lo:.4}–{hi:.4} m estimated from C_T ∈ {:?}, C_P ∈ {:?}, D = {:.3} m (an estimate).",
            ratio / hi,
            CT_RANGE,
            CP_RANGE,
            PROP_DIAMETER_M
        ),
    ));

    // E24-E26: Eqs 39-41 without l.
    let names = [
        (
            "E24",
            "Eq 39 (without l)",
            "φ̈ = ψ̇θ̇ (I_y − I_z)/I_x − (J_r/I_x) θ̇ Ω_r + u2/I_x",
            "ṗ = [q r (I_y − I_z) − J_r q Ω_r + u2]/I_x",
        ),
        (
            "E25",
            "Eq 40 (without l)",
            "θ̈ = ψ̇φ̇ (I_y − I_x)/I_z + (J_r/I_x) θ̇ Ω_r + u3/I_y",
            "q̇ = [p r (I_z − I_x) + J_r p Ω_r + u3]/I_y",
        ),
        (
            "E26",
            "Eq 41 (without l)",
            "ψ̈ = φ̇θ̇ (I_y − I_z)/I_x + u4/I_z",
            "ṙ = [p q (I_x − I_y) + u4]/I_z",
        ),
    ];
    for (k, (id, eq, printed, consistent)) in names.iter().enumerate() {
        let v = per_eq_no_l[k];
        out.push(record(
            [id, eq, printed, consistent, "max difference at the test state with the factor l removed (both frames), rad/s²"],
            v,
            residual_verdict(v),
            format!(
                "With u as a moment (l dropped), the printed coefficients differ from the rigid body by {v:.3e} rad/s² at the test state{}.",
                match k {
                    0 => " (only the factor l is wrong in Eq 39)",
                    1 => ": (I_y − I_x)/I_z should be (I_z − I_x)/I_y and (J_r/I_x) θ̇ should be (J_r/I_y) φ̇",
                    _ => ": (I_y − I_z)/I_x should be (I_x − I_y)/I_z",
                }
            ),
        ));
    }

    // E27: Eqs 18, 20, 21 against the consistent cross B.
    let mom21 = eq21_printed_moments(l, kf, kh);
    let mut e27 = 0.0_f64;
    for i in 0..3 {
        e27 = e27.max((mom21.row(i) - inputs.b_cross.row(i + 1)).amax() / scale_cross[i + 1]);
    }
    e27 = e27.max((eq18_printed_roll_row(l, kf) - inputs.b_cross.row(1)).amax() / a);
    e27 = e27.max((eq20_printed_yaw_row(kh) - inputs.b_cross.row(3)).amax() / kh);
    out.push(record(
        [
            "E27",
            "Eqs 18, 20, 21",
            "M_B = ((Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2, (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2, (Ω1² − Ω2² + Ω3² − Ω4²) K_H)",
            "rows 2–4 of B_cross",
            "max scaled row difference",
        ],
        e27,
        residual_verdict(e27),
        format!("The cross moment rows of Eqs 18, 20, 21 match the consistent B (difference {e27:.1e}); they are the reference the other cross equations are checked against."),
    ));

    // E28: Eqs 24-27 against the consistent plus B.
    let mom27 = eq27_printed_moments(l, kf, kh);
    let mut e28 = 0.0_f64;
    for i in 0..3 {
        e28 = e28.max((mom27.row(i) - inputs.b_plus.row(i + 1)).amax() / scale_plus[i + 1]);
    }
    e28 = e28.max((eq24_printed_roll_row(l, kf) - inputs.b_plus.row(1)).amax() / (l * kf));
    e28 = e28.max((eq25_printed_pitch_row(l, kf) - inputs.b_plus.row(2)).amax() / (l * kf));
    out.push(record(
        [
            "E28",
            "Eqs 24–27",
            "M_B = ((Ω4² − Ω2²) L K_f, (Ω3² − Ω1²) L K_f, K_H (Ω1² − Ω2² + Ω3² − Ω4²))",
            "rows 2–4 of B_plus",
            "max scaled row difference",
        ],
        e28,
        residual_verdict(e28),
        format!("The plus moment rows of Eqs 24–27 match the consistent B (difference {e28:.1e})."),
    ));

    // E29: section 2.1 rotor order.
    let text_layout = [[l, 0.0], [-l, 0.0], [0.0, l], [0.0, -l]];
    let b_text = effectiveness_from_layout(&text_layout, [true, false, true, false], kf, kh);
    let e29 = scaled_b_difference(&b_text, &inputs.b_plus, &scale_plus);
    let rel_text = row_relations("text layout", &b_text, &inputs.b_plus, &scale_plus);
    out.push(record(
        [
            "E29",
            "Section 2.1 text",
            "rotors 1 to 4 are forward, backward, left and right",
            "rotors 1 to 4 are front, right, back, left (Eqs 24–25)",
            "max scaled difference between the B of the text's layout and Eq 27",
        ],
        e29,
        residual_verdict(e29),
        format!(
            "With rotors at front, back, left, right the effectiveness rows differ from Eq 27 by up to {e29:.3} (scaled): {}.",
            rel_text.join("; ")
        ),
    ));

    // E30: cross roll recipe.
    let dw_text_cross = Vector4::new(-delta, -delta, delta, delta);
    let e30 = direction_residual(&inputs.b_cross, dw_text_cross, &scale_cross);
    let du30 = (inputs.b_cross * dw_text_cross).component_div(&scale_cross) / delta;
    out.push(record(
        [
            "E30",
            "Results text (cross roll)",
            "to roll the cross frame right, raise motors 3 and 4, lower motors 1 and 2",
            "positive roll from u2 = (Ω3² + Ω4² − Ω1² − Ω2²) L K_f/√2 (Eq 21)",
            "max difference between the unit wrench direction of the recipe and a pure positive roll",
        ],
        e30,
        residual_verdict(e30),
        format!(
            "The recipe gives Δu/δ = ({:.2} K_f, {:.2} a, {:.2} a, {:.2} K_h) with a = L K_f/√2: a pure positive roll (residual {e30:.1e}).",
            du30[0], du30[1], du30[2], du30[3]
        ),
    ));

    // E31: Eq 43 x and z rows and Eq 44.
    let e31 = max_over_angles(|f, t, p| {
        let printed = eq43_printed_thrust_direction(f, t, p);
        let cons = thrust_direction(f, t, p);
        let x44 = eq44_printed((f, t, p), 1.0, 1.0, 0.0, 0.0);
        (printed[0] - cons[0])
            .abs()
            .max((printed[2] - cons[2]).abs())
            .max((x44 - cons[0]).abs())
    });
    out.push(record(
        [
            "E31",
            "Eq 43 (x, z rows), Eq 44",
            "(Sφ Sψ + Cφ Sθ Cψ) u1, (Cφ Cθ) u1; ẍ = (u1/m)(Sφ Sψ + Cφ Sθ Cψ) − (K_dx/m) ẋ",
            "x and z components of R e_z",
            "max|printed − R e_z| of the x and z rows over the test angles",
        ],
        e31,
        residual_verdict(e31),
        format!("The x and z rows of Eq 43 and Eq 44 agree with R e_z (difference {e31:.1e})."),
    ));

    // E32: drag sign.
    let v = Vector3::from(TEST_VELOCITY);
    let unit_kd = 1.0;
    let f_printed = -eq36_printed_drag(unit_kd, &v);
    let f_cons = quadratic_drag_force(unit_kd, &v);
    let p_printed = f_printed.dot(&v);
    let p_cons = f_cons.dot(&v);
    out.push(record(
        [
            "E32",
            "Eqs 35–36",
            "m r̈ = ... − F_d with F_d = K_d ṙ² (componentwise square)",
            "F_d = K_d |ṙ| ṙ (odd in the velocity), so that drag never does positive work",
            "drag power (−F_d)·ṙ per unit K_d at the test velocity, W per kg/m",
        ],
        p_printed,
        if p_printed > 0.0 { Verdict::Misprint } else { Verdict::Consistent },
        format!(
            "At ṙ = {} m/s the printed drag force per unit K_d is {} and does work {p_printed:.1} (positive: it pushes along the motion on the negative axes); the signed law gives {} and {p_cons:.1}.",
            fmt_vec(&v),
            fmt_vec(&f_printed),
            fmt_vec(&f_cons)
        ),
    ));

    // E33: figure of merit implied by Kh.
    let weight = inputs.mass * inputs.gravity;
    let p_ideal = ideal_hover_power(weight, 4.0, PROP_DIAMETER_M, AIR_DENSITY);
    let fm = p_ideal / p_hover;
    // Diameter at which the typical upper figure of merit would be reached.
    let p_needed = FIGURE_OF_MERIT_RANGE[1] * p_hover;
    let thrust = weight / 4.0;
    let area_needed = (4.0 * thrust.powf(1.5) / p_needed).powi(2) / (2.0 * AIR_DENSITY);
    let d_needed = (4.0 * area_needed / std::f64::consts::PI).sqrt();
    out.push(record(
        [
            "E33",
            "Table 1 (K_h) / Eq 47",
            "shaft power K_h Ω³ per rotor with K_h = 1.3858e-6 N·m·s²",
            "hover figure of merit P_ideal/P_shaft of about 0.5–0.75",
            "figure of merit P_ideal/P_h at hover (momentum theory, estimated diameter)",
        ],
        fm,
        if (FIGURE_OF_MERIT_RANGE[0]..=FIGURE_OF_MERIT_RANGE[1]).contains(&fm) {
            Verdict::Consistent
        } else {
            Verdict::Misprint
        },
        format!(
            "Momentum theory gives an ideal hover power of {p_ideal:.1} W for {:.3} m propellers at ρ = {AIR_DENSITY} kg/m³, so K_h implies a figure of merit {fm:.3} against P_h = {p_hover:.1} W; reaching {} would need a {:.3} m propeller (an estimate, not a misprint proof).",
            PROP_DIAMETER_M,
            FIGURE_OF_MERIT_RANGE[1],
            d_needed
        ),
    ));

    out
}

/// Eq 38 as printed: the angular-acceleration vector multiplied by the 3×3 J.
pub const EQ38_PRINTED_ACCELERATION: [&str; 4] = ["φ̈", "θ̈", "ψ̈", "ψ̈"];

/// Eq 38 as printed: the right-hand side (l u2, l u3, u1).
pub const EQ38_PRINTED_RHS: [&str; 3] = ["l u2", "l u3", "u1"];

#[cfg(test)]
mod tests {
    use super::*;

    const M: f64 = 0.841;
    const G: f64 = 9.81;
    const L: f64 = 0.30;
    const KF: f64 = 1.3328e-5;
    const KH: f64 = 1.3858e-6;
    const JR: f64 = 0.0045;

    fn b_plus() -> Matrix4<f64> {
        let e = L * KF;
        Matrix4::new(
            KF, KF, KF, KF, 0.0, -e, 0.0, e, -e, 0.0, e, 0.0, KH, -KH, KH, -KH,
        )
    }

    fn b_cross() -> Matrix4<f64> {
        let a = L * KF / 2f64.sqrt();
        Matrix4::new(KF, KF, KF, KF, -a, -a, a, a, -a, a, a, -a, KH, -KH, KH, -KH)
    }

    fn inputs() -> PaperInputs {
        PaperInputs {
            mass: M,
            gravity: G,
            arm_length: L,
            kf: KF,
            kh: KH,
            jr: JR,
            inertia_plus: [0.01105, 0.01111, 0.02179],
            inertia_cross: [0.01121, 0.01114, 0.02179],
            b_plus: b_plus(),
            b_cross: b_cross(),
        }
    }

    fn audit() -> Vec<Misprint> {
        audit_misprints(&inputs())
    }

    fn get(id: &str) -> Misprint {
        audit()
            .into_iter()
            .find(|m| m.id == id)
            .unwrap_or_else(|| panic!("no record {id}"))
    }

    fn inv(b: &Matrix4<f64>) -> Matrix4<f64> {
        b.try_inverse().expect("invertible")
    }

    #[test]
    fn rotation_printed_is_not_orthogonal_consistent_is() {
        for (f, t, p) in test_angles() {
            assert!(orthogonality_residual(&eq3_printed(f, t, p)) > 1e-2);
            let r = rotation_body_to_world(f, t, p);
            assert!(orthogonality_residual(&r) < 1e-12);
            let na = nalgebra::Rotation3::from_euler_angles(f, t, p);
            assert!((r - na.matrix()).amax() < 1e-12);
            let r2 = eq2_reconstructed_world_to_body(f, t, p);
            assert!((r2 - r.transpose()).amax() < 1e-12);
        }
    }

    #[test]
    fn euler_rate_matrices() {
        for (f, t, _) in test_angles() {
            let tm = euler_rate_matrix(f, t);
            let ti = euler_rate_matrix_inv(f, t);
            assert!((tm * ti - Matrix3::identity()).amax() < 1e-12);
            assert!((eq13_printed_t(f, t) * ti - Matrix3::identity()).amax() > 1e-2);
            assert!((tm * eq14_printed_tinv(f, t) - Matrix3::identity()).amax() > 1e-2);
        }
    }

    #[test]
    fn eq12_missing_term_matches_finite_difference() {
        // ω(t) = T⁻¹(η(t)) η̇(t) along η(t) = η0 + η̇0 t + ½ η̈0 t².
        let eta0 = Vector3::new(0.3, -0.5, 0.8);
        let eta_d = Vector3::new(0.7, -0.4, 1.1);
        let eta_dd = Vector3::new(-0.2, 0.5, 0.3);
        let omega = |t: f64| {
            let eta = eta0 + eta_d * t + eta_dd * (0.5 * t * t);
            let rate = eta_d + eta_dd * t;
            euler_rate_matrix_inv(eta[0], eta[1]) * rate
        };
        let h = 1e-6;
        let fd = (omega(h) - omega(-h)) / (2.0 * h);
        let analytic = euler_rate_matrix_inv(eta0[0], eta0[1]) * eta_dd
            + euler_rate_matrix_inv_derivative(eta0[0], eta0[1], eta_d[0], eta_d[1]) * eta_d;
        assert!((fd - analytic).amax() < 1e-7, "{fd} vs {analytic}");
        let eq12 = euler_rate_matrix_inv(eta0[0], eta0[1]) * eta_dd;
        assert!((fd - eq12).amax() > 1e-2);
    }

    #[test]
    fn consistent_b_matrices_match_layout() {
        let s = 1.0 / 2f64.sqrt();
        let plus = [[L, 0.0], [0.0, -L], [-L, 0.0], [0.0, L]];
        let cross = [
            [L * s, -L * s],
            [-L * s, -L * s],
            [-L * s, L * s],
            [L * s, L * s],
        ];
        let spins = [true, false, true, false];
        assert!((effectiveness_from_layout(&plus, spins, KF, KH) - b_plus()).amax() < 1e-18);
        assert!((effectiveness_from_layout(&cross, spins, KF, KH) - b_cross()).amax() < 1e-18);
    }

    #[test]
    fn mixers() {
        let sp = Vector4::new(KF, L * KF, L * KF, KH);
        let a = L * KF / 2f64.sqrt();
        let sc = Vector4::new(KF, a, a, KH);
        // The consistent inverses pass.
        assert!(scaled_mixer_residual(&b_plus(), &inv(&b_plus()), &sp) < 1e-12);
        assert!(scaled_mixer_residual(&b_cross(), &inv(&b_cross()), &sc) < 1e-12);
        // Eq 30 fails against both.
        let m30 = eq30_printed_mixer(L, KF, KH);
        assert!(scaled_mixer_residual(&b_plus(), &m30, &sp) > 1e-2);
        assert!(scaled_mixer_residual(&eq29_printed_b(L, KF, KH), &m30, &sp) > 1e-2);
        // Eq 23 has five rows and a missing entry.
        let m23 = eq23_printed_mixer(L, KF, KH);
        assert_eq!(m23.nrows(), 5);
        assert!(m23[(0, 2)].is_nan());
        // Repair: drop printed row 4 -> inverse; drop row 5 -> not.
        let r4 = eq23_repaired_mixer(L, KF, KH, 3).expect("in range");
        assert!((r4 - inv(&b_cross())).amax() * KF < 1e-12);
        assert!(scaled_mixer_residual(&b_cross(), &r4, &sc) < 1e-12);
        let r5 = eq23_repaired_mixer(L, KF, KH, 4).expect("in range");
        assert!(scaled_mixer_residual(&b_cross(), &r5, &sc) > 1e-2);
        assert!(eq23_repaired_mixer(L, KF, KH, 5).is_none());
    }

    #[test]
    fn printed_rows_differ_where_the_paper_is_wrong() {
        let b = b_cross();
        assert!((eq19_printed_pitch_row(L, KF) - b.row(2)).amax() > 1e-9);
        assert!((eq18_printed_roll_row(L, KF) - b.row(1)).amax() < 1e-18);
        assert!((eq21_printed_moments(L, KF, KH).row(1) - b.row(2)).amax() < 1e-18);
        let b22 = eq22_printed_b(L, KF, KH);
        assert!((b22.row(1) - b.row(2)).amax() < 1e-18);
        assert!((b22.row(2) - b.row(1)).amax() < 1e-18);
        assert!((b22.row(1) - b.row(1)).amax() > 1e-9);
        let b29 = eq29_printed_b(L, KF, KH);
        assert!((b29.row(2) + b_plus().row(2)).amax() < 1e-18);
        assert!((b29.row(2) - b_plus().row(2)).amax() > 1e-9);
        for i in [0, 1, 3] {
            assert!((b29.row(i) - b_plus().row(i)).amax() < 1e-18);
        }
    }

    #[test]
    fn angular_accelerations() {
        let inertia = [0.01105, 0.01111, 0.02179];
        let rates = Vector3::new(0.7, -1.1, 0.9);
        let moments = Vector3::new(0.02, -0.015, 0.004);
        let omega_r = -80.0;
        let cons = rigid_body_angular_acceleration(&rates, omega_r, &moments, inertia, JR);
        // Hand-expanded consistent equations (spec section 4).
        let [ix, iy, iz] = inertia;
        let (p, q, r) = (rates[0], rates[1], rates[2]);
        let hand = Vector3::new(
            (q * r * (iy - iz) - JR * q * omega_r + moments[0]) / ix,
            (p * r * (iz - ix) + JR * p * omega_r + moments[1]) / iy,
            (p * q * (ix - iy) + moments[2]) / iz,
        );
        assert!((cons - hand).amax() < 1e-12);
        let printed = eq39_41_printed(&rates, omega_r, &moments, inertia, JR, L);
        assert!((printed - cons).amax() > 1e-2);
        let no_l = eq39_41_printed_without_l(&rates, omega_r, &moments, inertia, JR);
        assert!((no_l[0] - cons[0]).abs() < 1e-12);
        assert!((no_l[1] - cons[1]).abs() > 1e-2);
        assert!((no_l[2] - cons[2]).abs() > 1e-2);
    }

    #[test]
    fn translation_rows() {
        for (f, t, p) in test_angles() {
            let pr = eq43_printed_thrust_direction(f, t, p);
            let c = thrust_direction(f, t, p);
            assert!((pr[0] - c[0]).abs() < 1e-12);
            assert!((pr[2] - c[2]).abs() < 1e-12);
            assert!((pr[1] - c[1]).abs() > 1e-2);
            assert!((eq45_printed((f, t, p), 1.0, 1.0, 0.0, 0.0) - c[1]).abs() > 1e-2);
            assert!((eq44_printed((f, t, p), 1.0, 1.0, 0.0, 0.0) - c[0]).abs() < 1e-12);
        }
    }

    #[test]
    fn gyroscopic_moment_formula() {
        let w = Vector3::new(0.7, -1.1, 0.9);
        let g = gyroscopic_moment(JR, 50.0, &w);
        assert!((g - Vector3::new(JR * 50.0 * w[1], -JR * 50.0 * w[0], 0.0)).amax() < 1e-15);
        assert!((eq9_printed_gyro(JR, 50.0) - g).amax() > 1e-2);
    }

    #[test]
    fn hover_numbers() {
        let omega_h = hover_rotor_speed(M, G, KF);
        assert!((omega_h - 393.39).abs() < 0.01, "{omega_h}");
        let p = hover_power(M, G, KF, KH);
        assert!((p - 4.0 * KH * omega_h.powi(3)).abs() < 1e-9);
        assert!((p - 337.5).abs() < 0.5, "{p}");
    }

    #[test]
    fn audit_verdicts() {
        let recs = audit();
        for (i, r) in recs.iter().enumerate() {
            assert_eq!(r.id, format!("E{}", i + 1), "ids are sequential");
            assert!(r.value.is_finite(), "{} value {}", r.id, r.value);
            assert!(!r.detail.is_empty());
        }
        use Verdict::*;
        let expected = [
            ("E1", Misprint),
            ("E2", Misprint),
            ("E3", Misprint),
            ("E4", Misprint),
            ("E5", Misprint),
            ("E6", CannotEvaluateAsPrinted),
            ("E7", Misprint),
            ("E8", Misprint),
            ("E9", Misprint),
            ("E10", Misprint),
            ("E11", CannotEvaluateAsPrinted),
            ("E12", Misprint),
            ("E13", Misprint),
            ("E14", Misprint),
            ("E15", Misprint),
            ("E16", Misprint),
            ("E17", Misprint),
            ("E18", Misprint),
            ("E19", Consistent),
            ("E20", Misprint),
            ("E21", Misprint),
            ("E22", Misprint),
            ("E23", Misprint),
            ("E24", Consistent),
            ("E25", Misprint),
            ("E26", Misprint),
            ("E27", Consistent),
            ("E28", Consistent),
            ("E29", Misprint),
            ("E30", Consistent),
            ("E31", Consistent),
            ("E32", Misprint),
            ("E33", Misprint),
        ];
        assert_eq!(recs.len(), expected.len());
        for (id, v) in expected {
            assert_eq!(get(id).verdict, v, "{id}: {}", get(id).detail);
        }
        // Residual-type misprints are far from the tolerance, consistent ones at rounding level.
        for id in ["E1", "E2", "E13", "E16", "E21"] {
            assert!(get(id).value > 1e-2, "{id}");
        }
        for id in ["E19", "E24", "E27", "E28", "E30", "E31"] {
            assert!(get(id).value < 1e-12, "{id}");
        }
        assert_eq!(get("E3").value, 1.0);
        assert_eq!(get("E10").value, 2.0);
        assert_eq!(get("E6").value, 5.0);
        assert!((get("E14").value - (hover_power(M, G, KF, KH) - 180.0)).abs() < 1e-9);
        assert!((get("E23").value - KH / KF).abs() < 1e-15);
    }

    #[test]
    fn verdict_serializes_snake_case() {
        let s = serde_json::to_string(&Verdict::CannotEvaluateAsPrinted).expect("serialize");
        assert_eq!(s, "\"cannot_evaluate_as_printed\"");
        let all = serde_json::to_string(&audit()).expect("serialize");
        assert!(all.contains("\"verdict\":\"misprint\""));
    }
}
