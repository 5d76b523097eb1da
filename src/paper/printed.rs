//! The paper's printed equations, each once: as code where they can be evaluated
//! (`eqN_printed*`, typos included), as data where a check reads their terms (the mixer
//! rows, moments and mixers of Eqs 10 and 18–30, Eq 38's shape), and their consistent
//! counterparts, in the crate's conventions: world z up, body x forward, y left, z up,
//! Z-Y-X Euler angles with R = R_z(ψ) R_y(θ) R_x(φ) (body → world), wrench
//! u = (u1, u2, u3, u4) = B (Ω1², Ω2², Ω3², Ω4²).
//!
//! Their readers: the misprint checks ([`crate::misprints`]), the convention search
//! ([`crate::conventions`], which tries every labelling on the data of Eqs 10 and
//! 18–30), the unit check ([`crate::units`]) and the as-printed configuration
//! ([`crate::audit::printed`]).

use super::Quote;
use super::quotes;
use crate::units::*;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

// ---------------------------------------------------------------------------
// Short renderings: what the misprint list shows as "printed"
// ---------------------------------------------------------------------------

pub use super::rendering::Rendering;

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

/// The labels of Eqs 2, 3 and 35 as printed: the misprint list's rendering.
pub static EQ2_3_LABELS_RENDERING: Rendering = Rendering::fixed(
    "Eq 3 labelled R_v^b (vehicle → body, Eq 2); Eq 35 rotates the thrust with R_v^b",
);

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

/// Eq 3 as printed: the misprint list's rendering.
pub static EQ3_RENDERING: Rendering = Rendering::fixed(
    "R = [[cθ cφ, sφ cψ − cφ sψ, cφ sθ cψ + sφ sψ], [cθ sφ, sφ sθ + cφ sψ, cφ sθ sψ − sφ cψ], [−sθ, sφ cθ, cφ cθ]]",
);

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

/// Eq 12 as printed: the misprint list's rendering.
pub static EQ12_RENDERING: Rendering = Rendering::fixed("(ṗ, q̇, ṙ) = T⁻¹ (φ̈, θ̈, ψ̈)");

/// Eq 13 as printed: T = [[1, sin φ tan θ, cos φ tan θ], [0, cos φ, −sin φ],
/// [0, sin φ, cos φ cos θ]] (third row wrong).
pub fn eq13_printed_t(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (tt, ct) = (theta.tan(), theta.cos());
    Matrix3::new(1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf, cf * ct)
}

/// Eq 13's third row as printed: the misprint list's rendering.
pub static EQ13_ROW3_RENDERING: Rendering = Rendering::fixed("T row 3 = (0, sφ, cφ cθ) (Eq 13)");

/// Eq 14 as printed: T⁻¹ = [[1, 0, −sin θ], [0, cos φ, sin φ cos θ],
/// [0, sin φ, cos φ cos θ]] (sign of the (3,2) entry wrong).
pub fn eq14_printed_tinv(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    Matrix3::new(1.0, 0.0, -st, 0.0, cf, sf * ct, 0.0, sf, cf * ct)
}

// ---------------------------------------------------------------------------
// Mixer rows, moments and mixers (Eqs 10, 18–30), as data
// ---------------------------------------------------------------------------

/// Eq 14's third row as printed: the misprint list's rendering.
pub static EQ14_ROW3_RENDERING: Rendering = Rendering::fixed("T⁻¹ row 3 = (0, sφ, cφ cθ) (Eq 14)");

/// The paper's unit of each wrench row: K_f for thrust, the lever ℓ for roll and pitch
/// (L K_f for the plus frame, L K_f/√2 for the cross, "the half dimension between the
/// two forces' action lines"), K_h for yaw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowUnits {
    /// K_f, N·s².
    pub kf: f64,
    /// ℓ, N·m·s²: K_f times the largest rotor offset from the body x axis.
    pub lever: f64,
    /// K_h, N·m·s².
    pub kh: f64,
}

impl RowUnits {
    /// The unit of wrench row `k` (0 thrust, 1 roll, 2 pitch, 3 yaw).
    pub fn of_row(&self, k: usize) -> f64 {
        match k {
            0 => self.kf,
            1 | 2 => self.lever,
            _ => self.kh,
        }
    }
}

/// Eq 10's coefficients of Ω1..Ω4: Ω_r = −Ω1 + Ω2 − Ω3 + Ω4.
pub const EQ10_COEFFICIENTS: [i8; 4] = [-1, 1, -1, 1];

/// Eq 18, the cross roll moment M_φ: (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2.
pub const EQ18_ROW: [i8; 4] = [-1, -1, 1, 1];
/// Eq 19, the cross pitch moment M_θ as printed: the same coefficients as Eq 18.
pub const EQ19_ROW: [i8; 4] = [-1, -1, 1, 1];
/// Eq 19 as printed: the misprint list's rendering.
pub static EQ19_RENDERING: Rendering =
    Rendering::fixed("M_θ = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2 (the same row as Eq 18's roll)");

/// Eq 20, the cross yaw moment M_φ: K_H (Ω1² − Ω2² + Ω3² − Ω4²).
pub const EQ20_ROW: [i8; 4] = [1, -1, 1, -1];
/// Eq 21, the cross M_B (roll, pitch, yaw rows).
pub const EQ21_ROWS: [[i8; 4]; 3] = [[-1, -1, 1, 1], [-1, 1, 1, -1], [1, -1, 1, -1]];
/// Eqs 18, 20 and 21 as printed (the cross M_B): the misprint list's rendering.
pub static EQ18_20_21_RENDERING: Rendering = Rendering::fixed(
    "M_B = ((Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2, (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2, (Ω1² − Ω2² + Ω3² − Ω4²) K_H)",
);

/// Eq 21's pitch row as printed (the consistent one E4 sets against Eq 19): the misprint list's rendering.
pub static EQ21_PITCH_ROW_RENDERING: Rendering =
    Rendering::fixed("M_θ = (Ω2² + Ω3² − Ω1² − Ω4²) L K_f/√2 (Eq 21 row 2)");

/// Eq 21's roll and pitch rows as printed (the consistent ones E5 sets against Eq 22): the misprint list's rendering.
pub static EQ21_ROLL_PITCH_RENDERING: Rendering = Rendering::fixed(
    "u2 = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2, u3 = (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2 (Eq 21)",
);

/// Eq 21's roll row as printed, read as a roll recipe: the misprint list's rendering.
pub static EQ21_ROLL_ROW_RENDERING: Rendering =
    Rendering::fixed("positive roll from u2 = (Ω3² + Ω4² − Ω1² − Ω2²) L K_f/√2 (Eq 21)");

/// Eq 22, the cross inputs (u1 thrust, u2 roll, u3 pitch, u4 yaw).
pub const EQ22_ROWS: [[i8; 4]; 4] = [[1, 1, 1, 1], [-1, 1, 1, -1], [-1, -1, 1, 1], [1, -1, 1, -1]];
/// Eq 22's roll and pitch inputs as printed: the misprint list's rendering.
pub static EQ22_ROLL_PITCH_RENDERING: Rendering = Rendering::fixed(
    "u2 = (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2 (roll), u3 = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2 (pitch)",
);

/// Eq 24, the plus roll moment: (Ω4² − Ω2²) L K_f.
pub const EQ24_ROW: [i8; 4] = [0, -1, 0, 1];
/// Eq 24 as printed, read as a roll recipe: the misprint list's rendering.
pub static EQ24_ROLL_RENDERING: Rendering =
    Rendering::fixed("roll right = increase motor 4, decrease motor 2 (Eq 24)");

/// Eq 25, the plus pitch moment: (Ω3² − Ω1²) L K_f.
pub const EQ25_ROW: [i8; 4] = [-1, 0, 1, 0];
/// The pitch row of Eqs 25 and 27 as printed: the misprint list's rendering.
pub static EQ25_27_PITCH_RENDERING: Rendering =
    Rendering::fixed("u3 = L K_f (Ω3² − Ω1²) (Eqs 25, 27)");

/// Eq 26, the plus yaw moment: K_H (Ω1² − Ω2² + Ω3² − Ω4²).
pub const EQ26_ROW: [i8; 4] = [1, -1, 1, -1];
/// Eq 27, the plus M_B (roll, pitch, yaw rows).
pub const EQ27_ROWS: [[i8; 4]; 3] = [[0, -1, 0, 1], [-1, 0, 1, 0], [1, -1, 1, -1]];
/// Eqs 24–27 as printed (the plus M_B): the misprint list's rendering.
pub static EQ24_27_RENDERING: Rendering =
    Rendering::fixed("M_B = ((Ω4² − Ω2²) L K_f, (Ω3² − Ω1²) L K_f, K_H (Ω1² − Ω2² + Ω3² − Ω4²))");

/// Eqs 28–29, the plus inputs (u1..u4; the u-lines and the matrix agree).
pub const EQ29_ROWS: [[i8; 4]; 4] = [[1, 1, 1, 1], [0, -1, 0, 1], [1, 0, -1, 0], [1, -1, 1, -1]];

/// Eq 29's pitch input as printed: the misprint list's rendering.
pub static EQ29_PITCH_RENDERING: Rendering =
    Rendering::fixed("u3 = L K_f (Ω1² − Ω3²); matrix row 3 = (L K_f, 0, −L K_f, 0)");

/// The Results text's recipe for rolling the plus frame: the misprint list's rendering.
pub static PLUS_ROLL_RECIPE_RENDERING: Rendering =
    Rendering::fixed("to roll the plus frame right, increase motor 3 and decrease motor 1");

/// The Results text's recipe for rolling the cross frame: the misprint list's rendering.
pub static CROSS_ROLL_RECIPE_RENDERING: Rendering =
    Rendering::fixed("to roll the cross frame right, raise motors 3 and 4, lower motors 1 and 2");

/// A printed wrench equation (Eq 22 or 29) in SI units: row k of `rows` times the
/// unit of row k, u = B Ω².
pub fn wrench_matrix(rows: &[[i8; 4]; 4], u: &RowUnits) -> Matrix4<f64> {
    Matrix4::from_fn(|k, i| f64::from(rows[k][i]) * u.of_row(k))
}

/// An entry of a printed mixer, symbolically: ± 1/K_f, ± 1/ℓ (printed √2/(L K_f) for
/// the cross frame, 1/(L k_f) for the plus), ± 1/K_h, the misprinted ± k_H, 0, or lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Entry {
    /// 0.
    Zero,
    /// ±1/K_f.
    InvKf(i8),
    /// ±1/ℓ.
    InvLever(i8),
    /// ±1/K_h.
    InvKh(i8),
    /// ±K_h (printed in Eq 30 where 1/K_h belongs).
    Kh(i8),
    /// No entry printed.
    Missing,
}

impl Entry {
    /// The printed value (without the factor ¼), `None` when missing.
    pub fn value(self, u: &RowUnits) -> Option<f64> {
        match self {
            Entry::Zero => Some(0.0),
            Entry::InvKf(s) => Some(f64::from(s) / u.kf),
            Entry::InvLever(s) => Some(f64::from(s) / u.lever),
            Entry::InvKh(s) => Some(f64::from(s) / u.kh),
            Entry::Kh(s) => Some(f64::from(s) * u.kh),
            Entry::Missing => None,
        }
    }
}

use Entry::{InvKf as F, InvKh as H, InvLever as A, Kh, Missing, Zero as O};

/// Eq 23 as printed (the cross "motor mix algorithm", without the factor ¼): five rows,
/// the first with three entries (its lost one marked where the search assumes it).
pub const EQ23_PRINTED: [[Entry; 4]; 5] = [
    [F(1), A(-1), Missing, H(1)],
    [F(1), A(-1), A(1), H(-1)],
    [F(1), A(1), A(1), H(1)],
    [F(1), A(1), A(-1), H(1)],
    [F(1), A(1), A(-1), H(-1)],
];

/// Eq 23 as printed (its shape): the misprint list's rendering.
pub static EQ23_RENDERING: Rendering = Rendering::fixed(
    "(Ω1², ..., Ω4²) = ¼ M (u1, ..., u4) with a 5×4 M whose first row has three entries",
);

/// Number of entries printed in each row of Eq 23.
pub const EQ23_PRINTED_ROW_LENGTHS: [usize; 5] = [3, 4, 4, 4, 4];

/// Eq 30 as printed (the plus mixer, without the factor ¼).
pub const EQ30_PRINTED: [[Entry; 4]; 4] = [
    [F(1), O, A(1), H(1)],
    [O, A(-1), O, H(-1)],
    [F(1), O, A(-1), H(1)],
    [F(1), A(1), O, Kh(-1)],
];

/// Eq 30 as printed: the misprint list's rendering.
pub static EQ30_RENDERING: Rendering = Rendering::fixed(
    "(Ω1², Ω2², Ω4²) = ¼ [[1/k_f, 0, 1/(L k_f), 1/k_H], [0, −1/(L k_f), 0, −1/k_H], [1/k_f, 0, −1/(L k_f), 1/k_H], [1/k_f, 1/(L k_f), 0, −k_H]] u",
);

/// The rotors on the left side of Eq 30 as printed.
pub const EQ30_PRINTED_LHS: [u8; 3] = [1, 2, 4];

/// The completions of Eq 23's first row: the lost entry is one of its two moment
/// entries, of either sign, next to the printed −√2/(L K_f).
pub const EQ23_COMPLETIONS: [(Entry, Entry); 3] = [(A(-1), A(-1)), (A(-1), A(1)), (A(1), A(-1))];

/// Eq 23 with its artefacts undone (its printed entries, a lost one restored): the misprint list's rendering.
pub static EQ23_ARTEFACT_READING_RENDERING: Rendering =
    Rendering::fixed("Eq 23 with row 1 completed by −√2/(L K_f) and the printed row 4 dropped");

/// A printed mixer (Eq 23 or 30) with the factor ¼, in SI units (Ω² = M u); `None`
/// when an entry is missing.
pub fn mixer_matrix(rows: &[[Entry; 4]; 4], u: &RowUnits) -> Option<Matrix4<f64>> {
    let mut m = Matrix4::zeros();
    for (i, row) in rows.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            m[(i, j)] = 0.25 * e.value(u)?;
        }
    }
    Some(m)
}

// ---------------------------------------------------------------------------
// Gyroscopic moment (Eq 9)
// ---------------------------------------------------------------------------

/// Eq 4 as printed (the angular balance): the misprint list's rendering.
pub static EQ4_RENDERING: Rendering = Rendering::fixed("J W + W × J W + M_G = M_B − M_d");

/// Eq 9 as printed: M_G = (0, 0, J_r Ω_r) (unit N·m·s, not a moment).
pub fn eq9_printed_gyro(jr: f64, omega_r: f64) -> Vector3<f64> {
    Vector3::new(0.0, 0.0, jr * omega_r)
}

/// Eq 9 as printed: the misprint list's rendering.
pub static EQ9_RENDERING: Rendering = Rendering::fixed("M_G = (0, 0, J_r Ω_r)");

/// Consistent gyroscopic moment ω × (J_r Ω_r e_z) = J_r Ω_r (q, −p, 0), N·m.
pub fn gyroscopic_moment(jr: f64, omega_r: f64, body_rates: &Vector3<f64>) -> Vector3<f64> {
    body_rates.cross(&Vector3::new(0.0, 0.0, jr * omega_r))
}

/// Residual rotor speed, Eq 10: Ω_r = −Ω1 + Ω2 − Ω3 + Ω4 ([`EQ10_COEFFICIENTS`]).
pub fn residual_rotor_speed(rotor_speeds: &Vector4<f64>) -> f64 {
    (0..4)
        .map(|i| f64::from(EQ10_COEFFICIENTS[i]) * rotor_speeds[i])
        .sum()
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

/// Eq 39 as printed, with the factor l dropped: the misprint list's rendering.
pub static EQ39_WITHOUT_L_RENDERING: Rendering =
    Rendering::fixed("φ̈ = ψ̇θ̇ (I_y − I_z)/I_x − (J_r/I_x) θ̇ Ω_r + u2/I_x");

/// Eqs 40–41 as printed, with the factor l dropped: the misprint list's rendering.
pub static EQ40_41_WITHOUT_L_RENDERING: Rendering = Rendering::fixed(
    "θ̈ = ψ̇φ̇ (I_y − I_x)/I_z + (J_r/I_x) θ̇ Ω_r + u3/I_y; ψ̈ = φ̇θ̇ (I_y − I_z)/I_x + u4/I_z (l dropped)",
);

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

/// Eq 43's y row as printed: the misprint list's rendering.
pub static EQ43_Y_ROW_RENDERING: Rendering = Rendering::fixed("y row: (Sφ Sψ − Cφ Sθ Cψ) u1");

/// Eq 44 as printed: ẍ = (u1/m)(Sφ Sψ + Cφ Sθ Cψ) − (K_dx/m) ẋ.
pub fn eq44_printed(angles: (f64, f64, f64), u1: f64, mass: f64, kdx: f64, x_dot: f64) -> f64 {
    let (sf, cf) = angles.0.sin_cos();
    let st = angles.1.sin();
    let (sp, cp) = angles.2.sin_cos();
    u1 / mass * (sf * sp + cf * st * cp) - kdx / mass * x_dot
}

/// Eq 43's x and z rows and Eq 44 as printed: the misprint list's rendering.
pub static EQ43_X_Z_EQ44_RENDERING: Rendering = Rendering::fixed(
    "(Sφ Sψ + Cφ Sθ Cψ) u1, (Cφ Cθ) u1; ẍ = (u1/m)(Sφ Sψ + Cφ Sθ Cψ) − (K_dx/m) ẋ",
);

/// Eq 45 as printed: ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ.
pub fn eq45_printed(angles: (f64, f64, f64), u1: f64, mass: f64, kdy: f64, y_dot: f64) -> f64 {
    let (sf, cf) = angles.0.sin_cos();
    let st = angles.1.sin();
    let (sp, cp) = angles.2.sin_cos();
    u1 / mass * (cf * sp * st + sf * cp) - kdy / mass * y_dot
}

/// Eq 45 as printed: the misprint list's rendering.
pub static EQ45_RENDERING: Rendering =
    Rendering::fixed("ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ");

/// Eq 46 as printed: ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ, a second copy
/// of Eq 45 where the z equation should stand.
pub fn eq46_printed(angles: (f64, f64, f64), u1: f64, mass: f64, kdy: f64, y_dot: f64) -> f64 {
    eq45_printed(angles, u1, mass, kdy, y_dot)
}

/// Eq 46 as printed (Eq 45 again): the misprint list's rendering.
pub static EQ46_RENDERING: Rendering =
    Rendering::fixed("ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ (again)");

/// Eq 36 as printed, F_d = K_d ṙ² read componentwise (K_d ṙ_i²), entering
/// Eq 35 as −F_d.
pub fn eq36_printed_drag(kd: f64, velocity: &Vector3<f64>) -> Vector3<f64> {
    velocity.map(|v| kd * v * v)
}

/// Eqs 36 and 42 with Table 1's unit of K_d, as printed: the misprint list's rendering.
pub static EQ36_42_DRAG_UNITS_RENDERING: Rendering =
    Rendering::fixed("F_d = K_d ṙ² (Eq 36) and m r̈ = ... − K_d ṙ (Eq 42), K_d in kg/m (Table 1)");

/// Eqs 35–36's drag as printed: the misprint list's rendering.
pub static EQ35_36_DRAG_RENDERING: Rendering =
    Rendering::fixed("m r̈ = ... − F_d with F_d = K_d ṙ²");

/// Consistent per-component quadratic drag force −K_d |ṙ_i| ṙ_i (the force, not
/// the subtracted term).
pub fn quadratic_drag_force(kd: f64, velocity: &Vector3<f64>) -> Vector3<f64> {
    velocity.map(|v| -kd * v.abs() * v)
}

// ---------------------------------------------------------------------------
// Power and parameters (Eq 47, Table 1)
// ---------------------------------------------------------------------------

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

/// Orthogonality residual max|RᵀR − I|.
pub fn orthogonality_residual(r: &Matrix3<f64>) -> f64 {
    (r.transpose() * r - Matrix3::identity()).amax()
}

/// Eq 38 as printed: the misprint list's rendering.
pub static EQ38_RENDERING: Rendering =
    Rendering::fixed("J (φ̈, θ̈, ψ̈, ψ̈) + ω × Jω + [p q r] + (0, 0, J_r Ω) = (l u2, l u3, u1)");

/// Eq 4 with its drag moment, and its substitution, Eq 38, without it, as printed: the
/// misprint list's rendering (Eq 4 as [`EQ4_RENDERING`] renders it).
pub fn eq4_38_drag_moment_rendering() -> Rendering {
    Rendering::computed(format!(
        "Eq 4: {}; Eq 38 ('substituting each term'): no M_d",
        EQ4_RENDERING.text()
    ))
}

/// Eq 38 as printed: the angular-acceleration vector multiplied by the 3×3 J.
pub const EQ38_PRINTED_ACCELERATION: [&str; 4] = ["φ̈", "θ̈", "ψ̈", "ψ̈"];

/// The input terms of Eqs 38–41 as printed: the misprint list's rendering.
pub static EQ38_41_INPUTS_RENDERING: Rendering = Rendering::fixed(
    "right side of Eq 38 (l u2, l u3, u1); (l/I_x) u2, (l/I_y) u3, (l/I_z) u4 in Eqs 39–41",
);

/// Eq 38 as printed: the right-hand side (l u2, l u3, u1).
pub const EQ38_PRINTED_RHS: [&str; 3] = ["l u2", "l u3", "u1"];

// ---------------------------------------------------------------------------
// What the text says about the equations (names, frames, cross-references)
// ---------------------------------------------------------------------------

/// Section 2.1's rotor-order sentence: the misprint list's rendering.
pub static ROTOR_ORDER_RENDERING: Rendering = Rendering::fixed(
    "the linear movement of the quadcopter as the actuators from 1 to 4 are forward, backward, left and right, and level",
);

/// The figure numbers the Results text cites: the misprint list's rendering.
pub static FIGURE_NUMBERS_RENDERING: Rendering =
    Rendering::fixed("figure numbers cited in the Results text");

/// The axis the sentence above Eq 19 names: the misprint list's rendering.
pub static EQ19_AXIS_RENDERING: Rendering =
    Rendering::fixed("the pitching moment M_θ about the X-axis (above Eq 19)");

/// The abstract's and the conclusion's words for Ω_r: the misprint list's rendering.
pub static RESIDUAL_SPEED_WORDS_RENDERING: Rendering = Rendering::fixed(
    "Ω_r 'small in the cross quadcopter' (abstract); 'the absence of residual rotational velocity' (conclusion)",
);

/// The paper's own axes and its plus section's pitch axis: the misprint list's rendering.
pub static PITCH_AXIS_RENDERING: Rendering = Rendering::fixed(
    "pitch is about Y (the paper's axes: X out of the nose, Y out of the left side; its plus section: 'the pitching moment about Y-axis')",
);

/// An attitude angle by its meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AngleName {
    /// Rotation about the body x axis.
    Roll,
    /// Rotation about the body y axis.
    Pitch,
    /// Rotation about the body z axis.
    Yaw,
}

/// Eq 3's legend, "where Φ, Θ, Ψ the pitch, roll, and yaw angles": the names of
/// (Φ, Θ, Ψ).
pub const EQ3_LEGEND_NAMES: [AngleName; 3] = [AngleName::Pitch, AngleName::Roll, AngleName::Yaw];

/// Eq 3's legend as printed: the misprint list's rendering.
pub static EQ3_LEGEND_RENDERING: Rendering =
    Rendering::fixed("\"where Φ, Θ, Ψ the pitch, roll, and yaw angles\" (Eq 3's legend)");

/// The Nomenclature, "Ø roll angle, Θ pitch angle, Ψ yaw angle": the names of
/// (Φ, Θ, Ψ).
pub const NOMENCLATURE_NAMES: [AngleName; 3] = [AngleName::Roll, AngleName::Pitch, AngleName::Yaw];

/// The Nomenclature's angle names as printed: the misprint list's rendering.
pub static NOMENCLATURE_RENDERING: Rendering =
    Rendering::fixed("Φ roll, Θ pitch, Ψ yaw (the Nomenclature)");

/// A direction a frame's axis is said to point, in a local east-north-up basis (Earth)
/// or a forward-left-up one (body).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AxisDirection {
    /// North (Earth).
    North,
    /// East (Earth).
    East,
    /// Up, away from the Earth's centre or out of the top.
    Up,
    /// Out of the nose (body).
    Forward,
    /// Out of the left side (body).
    Left,
}

impl AxisDirection {
    /// The unit vector: Earth directions in (east, north, up), body ones in (forward,
    /// left, up); both bases are right-handed.
    pub fn vector(self) -> Vector3<f64> {
        match self {
            AxisDirection::East | AxisDirection::Forward => Vector3::x(),
            AxisDirection::North | AxisDirection::Left => Vector3::y(),
            AxisDirection::Up => Vector3::z(),
        }
    }
}

/// Section 2.1: the Earth frame's i, j, k "are directed north, east, and upward".
pub const EARTH_AXES: [AxisDirection; 3] =
    [AxisDirection::North, AxisDirection::East, AxisDirection::Up];

/// Section 2.1: the body frame's x "out the nose", y "out the left side", z "to the top".
pub const BODY_AXES: [AxisDirection; 3] = [
    AxisDirection::Forward,
    AxisDirection::Left,
    AxisDirection::Up,
];

/// Section 2.1's Earth and body axes as printed: the misprint list's rendering.
pub static FRAME_AXES_RENDERING: Rendering = Rendering::fixed(
    "i, j, k of the Earth frame directed north, east, and upward; the body frame x nose, y left, z top, initially matching it",
);

/// The sign of the triple product (x × y) · z of three named axes: +1 for a
/// right-handed set, −1 for a left-handed one, 0 when two coincide.
pub fn handedness(axes: &[AxisDirection; 3]) -> f64 {
    let [x, y, z] = axes.map(AxisDirection::vector);
    x.cross(&y).dot(&z).signum() * f64::from(u8::from(x.cross(&y).norm() > 0.5))
}

/// What a numbered equation of the paper is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EquationKind {
    /// A rotation matrix (Eqs 2, 3).
    Rotation,
    /// The rotational balance J Ẇ + W × J W + M_G = M_B − M_d and its rows (Eqs 4,
    /// 38–41).
    RotationalBalance,
    /// A vector of body rates or their derivatives, or the inertia (Eqs 5–7).
    BodyVector,
    /// The moment vector M_B (Eqs 1, 8, 21, 27).
    MomentVector,
    /// The gyroscopic moment (Eq 9).
    GyroscopicMoment,
    /// The residual rotor speed (Eq 10).
    ResidualSpeed,
    /// Euler rates and the matrix T (Eqs 11–14).
    EulerRates,
    /// The weight (Eq 15).
    Weight,
    /// A rotor's thrust F_i = K_f Ω_i² (Eq 16).
    RotorThrust,
    /// A rotor's hub torque M_i = K_h Ω_i² (Eq 17).
    HubTorque,
    /// One moment of the frame (Eqs 18–20, 24–26).
    FrameMoment,
    /// The control inputs u1..u4 (Eqs 22, 28–29).
    ControlInputs,
    /// A motor mix, u to Ω² (Eqs 23, 30).
    MotorMix,
    /// The drag law (Eqs 31, 36) or its constant (Eq 37).
    Drag,
    /// The translational balance m r̈ = ... (Eqs 35, 42–46).
    TranslationalBalance,
    /// Total thrust, power and the rest (Eqs 32–34, 47).
    Other,
}

/// The kind of the paper's Eq `n` (1–47).
pub fn equation_kind(n: u8) -> EquationKind {
    use EquationKind::*;
    match n {
        2 | 3 => Rotation,
        4 | 38..=41 => RotationalBalance,
        5..=7 => BodyVector,
        1 | 8 | 21 | 27 => MomentVector,
        9 => GyroscopicMoment,
        10 => ResidualSpeed,
        11..=14 => EulerRates,
        15 => Weight,
        16 => RotorThrust,
        17 => HubTorque,
        18..=20 | 24..=26 => FrameMoment,
        22 | 28 | 29 => ControlInputs,
        23 | 30 => MotorMix,
        31 | 36 | 37 => Drag,
        35 | 42..=46 => TranslationalBalance,
        _ => Other,
    }
}

/// A sentence of the paper that points at an equation by number, and the kind of
/// equation its sentence is about.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct EquationReference {
    /// The sentence.
    pub quote: Quote,
    /// The equation number it cites.
    pub cited: u8,
    /// What the sentence needs the equation to be.
    pub needs: EquationKind,
}

const fn reference(quote: Quote, cited: u8, needs: EquationKind) -> EquationReference {
    EquationReference {
        quote,
        cited,
        needs,
    }
}

/// Every cross-reference of the text to a numbered equation (a sentence that cites
/// several equations gives one entry each).
pub const EQUATION_REFERENCES: [EquationReference; 17] = {
    use EquationKind::*;
    use quotes::text as t;
    [
        reference(t::REF_EQ16, 16, RotorThrust),
        reference(t::REF_EQ17, 17, HubTorque),
        reference(t::REF_CROSS_EQ8, 8, MomentVector),
        reference(t::REF_EQ23_MIX, 23, MotorMix),
        reference(t::REF_PLUS_EQ8, 8, MomentVector),
        reference(t::REF_EQ7, 7, RotorThrust),
        reference(t::REF_EQ13, 13, TranslationalBalance),
        reference(t::REF_EQ23_FORCE, 23, TranslationalBalance),
        reference(quotes::EQ38_INTRO, 2, RotationalBalance),
        reference(t::REF_EQ23_TRANSLATION, 23, TranslationalBalance),
        reference(quotes::claims::SAME_PID, 23, MotorMix),
        reference(quotes::claims::SAME_PID_END, 30, MotorMix),
        reference(t::REF_MIX_EQUATIONS, 10, MotorMix),
        reference(t::REF_MIX_EQUATIONS, 23, MotorMix),
        reference(t::REF_MIX_EQUATIONS, 30, MotorMix),
        reference(t::REF_EQ17_POWER, 17, HubTorque),
        reference(t::REF_EQ10, 10, ResidualSpeed),
    ]
};

/// The equation numbers the text cites: the misprint list's rendering.
pub static EQUATION_NUMBERS_RENDERING: Rendering =
    Rendering::fixed("equation numbers cited in the text");

/// Newton's second law for the vehicle, which the sentence above Eq 31 announces and
/// its legend describes ("F is the difference value between thrust force and gravity,
/// where r̈ is the acceleration"): the term it needs, m r̈, with its unit.
pub const NEWTON_TERM: (&str, Dim) = ("m r̈", KG.times(M_PER_S2));

// ---------------------------------------------------------------------------
// Units of the printed terms (the unit check's data)
// ---------------------------------------------------------------------------

/// Eq 31 under its heading as printed: the misprint list's rendering.
pub static EQ31_HEADING_RENDERING: Rendering =
    Rendering::fixed("Newton's second law ... : F_d = K_d ṙ² (Eq 31)");

fn unit_check(id: &str, description: &str, lhs: Dim, terms: &[(&str, Dim)]) -> UnitCheck {
    UnitCheck {
        id: id.to_string(),
        description: description.to_string(),
        lhs,
        rhs_terms: terms.iter().map(|(t, d)| ((*t).to_string(), *d)).collect(),
    }
}

/// The paper's equations as printed, term by term with their units (Table 1's units
/// for the constants): the data of the unit check ([`crate::units::UnitCheck`]).
///
/// Symbols: K_f [`N_S2`], K_h [`N_M_S2`], J_r and I_x, I_y, I_z [`KG_M2`],
/// K_d [`KG_PER_M`], L (l) [`M`], m [`KG`], g [`M_PER_S2`], ρ [`KG_PER_M3`],
/// A [`M2`], angular speeds Ω_i, Ω_r, p, q, r, φ̇, θ̇, ψ̇ [`RAD_PER_S`], u1 [`N`],
/// u2..u4 [`N_M`] (Eqs 22 and 29 define them as moments).
pub fn printed_equation_units() -> Vec<UnitCheck> {
    let kf = N_S2;
    let kh = N_M_S2;
    let jr = KG_M2;
    let inertia = KG_M2;
    let kd = KG_PER_M;
    let l = M;
    let mass = KG;
    let g = M_PER_S2;
    let omega = RAD_PER_S;
    let rate = RAD_PER_S;
    let accel = M_PER_S2;
    let speed = M_PER_S;
    let u1 = N;
    let u_moment = N_M;
    vec![
        unit_check(
            "Eq 4",
            "Angular balance J W + W × J W + M_G = M_B − M_d, a moment balance (N·m)",
            N_M,
            &[
                ("J W", inertia * rate),
                ("W × J W", rate * inertia * rate),
                ("M_G", N_M),
                ("M_B", N_M),
                ("M_d", N_M),
            ],
        ),
        unit_check(
            "Eq 9",
            "Gyroscopic moment M_G = (0, 0, J_r Ω_r), a moment (N·m) in Eq 4",
            N_M,
            &[("J_r Ω_r", jr * omega)],
        ),
        unit_check("Eq 15", "Weight F_g = m g (N)", N, &[("m g", mass * g)]),
        unit_check(
            "Eq 16",
            "Rotor thrust F_i = K_f Ω_i² (N)",
            N,
            &[("K_f Ω_i²", kf * omega.pow(2))],
        ),
        unit_check(
            "Eq 17",
            "Hub torque M_i = K_h Ω_i² (N·m)",
            N_M,
            &[("K_h Ω_i²", kh * omega.pow(2))],
        ),
        unit_check(
            "Eq 18",
            "Cross roll moment M_φ = (Ω4² + Ω3² − Ω1² − Ω2²) L K_f/√2 (N·m)",
            N_M,
            &[("Ω_i² L K_f / √2", omega.pow(2) * l * kf)],
        ),
        unit_check(
            "Eq 20",
            "Yaw moment M_ψ = K_H (Ω1² − Ω2² + Ω3² − Ω4²) (N·m)",
            N_M,
            &[("K_H Ω_i²", kh * omega.pow(2))],
        ),
        unit_check(
            "Eq 22 u1",
            "Collective thrust u1 = (Σ Ω_i²) K_f (N)",
            u1,
            &[("Ω_i² K_f", omega.pow(2) * kf)],
        ),
        unit_check(
            "Eq 22 u2",
            "Roll input u2 = (Ω3² + Ω2² − Ω1² − Ω4²) L K_f/√2, a moment (N·m)",
            u_moment,
            &[("Ω_i² L K_f / √2", omega.pow(2) * l * kf)],
        ),
        unit_check(
            "Eq 23",
            "Cross mixer Ω_i² = ¼ (u1/K_f ± √2 u2/(L K_f) ± √2 u3/(L K_f) ± u4/K_H) (s⁻²)",
            omega.pow(2),
            &[
                ("u1 / K_f", u1 / kf),
                ("√2 u2 / (L K_f)", u_moment / (l * kf)),
                ("√2 u3 / (L K_f)", u_moment / (l * kf)),
                ("u4 / K_H", u_moment / kh),
            ],
        ),
        unit_check(
            "Eq 30 row 4",
            "Plus mixer, printed row 4: Ω4² = ¼ (u1/k_f + u2/(L k_f) − k_H u4) (s⁻²)",
            omega.pow(2),
            &[
                ("u1 / k_f", u1 / kf),
                ("u2 / (L k_f)", u_moment / (l * kf)),
                ("k_H u4", kh * u_moment),
            ],
        ),
        unit_check(
            "Eq 31",
            "Under 'Newton's second law': F_d = K_d ṙ² with Table 1's K_d in kg/m (N)",
            N,
            &[("K_d ṙ²", kd * speed.pow(2))],
        ),
        unit_check(
            "Eq 35",
            "Translation m r̈ = (0, 0, −m g) + R (0, 0, F_th) − F_d (N)",
            mass * accel,
            &[("m g", mass * g), ("R F_th", DIMENSIONLESS * N), ("F_d", N)],
        ),
        unit_check(
            "Eq 36",
            "Quadratic drag F_d = K_d ṙ² with Table 1's K_d in kg/m (N)",
            N,
            &[("K_d ṙ²", kd * speed.pow(2))],
        ),
        unit_check(
            "Eq 37",
            "Drag constant K_d = ½ ρ C_D A, Table 1's unit kg/m",
            kd,
            &[("½ ρ C_D A", DIMENSIONLESS * KG_PER_M3 * DIMENSIONLESS * M2)],
        ),
        unit_check(
            "Eq 38",
            "Angular balance J ω̇ + ω × J ω + [p q r] + (0, 0, J_r Ω) = (l u2, l u3, u1) (N·m)",
            inertia * RAD_PER_S2,
            &[
                ("ω × J ω", rate * inertia * rate),
                ("[p q r]", rate),
                ("J_r Ω", jr * omega),
                ("l u2", l * u_moment),
                ("l u3", l * u_moment),
                ("u1", u1),
            ],
        ),
        unit_check(
            "Eq 39",
            "Roll acceleration φ̈ (s⁻²)",
            RAD_PER_S2,
            &[
                ("ψ̇ θ̇ (I_y − I_z)/I_x", rate * rate * inertia / inertia),
                ("(J_r/I_x) θ̇ Ω_r", jr / inertia * rate * omega),
                ("(l/I_x) u2", l / inertia * u_moment),
            ],
        ),
        unit_check(
            "Eq 40",
            "Pitch acceleration θ̈ (s⁻²)",
            RAD_PER_S2,
            &[
                ("ψ̇ φ̇ (I_y − I_x)/I_z", rate * rate * inertia / inertia),
                ("(J_r/I_x) θ̇ Ω_r", jr / inertia * rate * omega),
                ("(l/I_y) u3", l / inertia * u_moment),
            ],
        ),
        unit_check(
            "Eq 41",
            "Yaw acceleration ψ̈ (s⁻²)",
            RAD_PER_S2,
            &[
                ("φ̇ θ̇ (I_y − I_z)/I_x", rate * rate * inertia / inertia),
                ("(l/I_z) u4", l / inertia * u_moment),
            ],
        ),
        unit_check(
            "Eq 42",
            "Translation m r̈ = (0, 0, −m g) + R_b^v (0, 0, u1) − K_d ṙ with Table 1's K_d in kg/m (N)",
            mass * accel,
            &[
                ("m g", mass * g),
                ("R_b^v u1", DIMENSIONLESS * u1),
                ("K_d ṙ", kd * speed),
            ],
        ),
        unit_check(
            "Eq 43",
            "Translation, expanded: m r̈ = (0, 0, −m g) + (trig) u1 − K_d ṙ (N)",
            mass * accel,
            &[
                ("m g", mass * g),
                ("(Sφ Sψ + Cφ Sθ Cψ) u1", DIMENSIONLESS * u1),
                ("K_d ẋ", kd * speed),
            ],
        ),
        unit_check(
            "Eq 44",
            "ẍ = (u1/m)(Sφ Sψ + Cφ Sθ Cψ) − (K_dx/m) ẋ (m·s⁻²)",
            accel,
            &[
                ("(u1/m)(Sφ Sψ + Cφ Sθ Cψ)", u1 / mass),
                ("(K_dx/m) ẋ", kd / mass * speed),
            ],
        ),
        unit_check(
            "Eq 45",
            "ÿ = (u1/m)(Cφ Sψ Sθ + Sφ Cψ) − (K_dy/m) ẏ (m·s⁻²)",
            accel,
            &[
                ("(u1/m)(Cφ Sψ Sθ + Sφ Cψ)", u1 / mass),
                ("(K_dy/m) ẏ", kd / mass * speed),
            ],
        ),
        unit_check(
            "Eq 47",
            "Motor power P = M_i Ω_i (W)",
            W,
            &[("M_i Ω_i", N_M * omega)],
        ),
    ]
}

/// Every rendering of what the paper prints that the misprint list shows: this
/// module's and [`super::tables::renderings`].
pub fn renderings() -> Vec<Rendering> {
    let mut out = vec![
        NOMENCLATURE_RENDERING.clone(),
        PITCH_AXIS_RENDERING.clone(),
        EQ25_27_PITCH_RENDERING.clone(),
        EQ24_ROLL_RENDERING.clone(),
        EQ21_ROLL_ROW_RENDERING.clone(),
        EQ21_ROLL_PITCH_RENDERING.clone(),
        EQ21_PITCH_ROW_RENDERING.clone(),
        EQ3_RENDERING.clone(),
        EQ13_ROW3_RENDERING.clone(),
        EQ14_ROW3_RENDERING.clone(),
        EQ12_RENDERING.clone(),
        EQ2_3_LABELS_RENDERING.clone(),
        EQ4_RENDERING.clone(),
        EQ9_RENDERING.clone(),
        EQ39_WITHOUT_L_RENDERING.clone(),
        EQ40_41_WITHOUT_L_RENDERING.clone(),
        EQ38_RENDERING.clone(),
        eq4_38_drag_moment_rendering(),
        EQ38_41_INPUTS_RENDERING.clone(),
        EQ43_Y_ROW_RENDERING.clone(),
        EQ43_X_Z_EQ44_RENDERING.clone(),
        EQ45_RENDERING.clone(),
        EQ46_RENDERING.clone(),
        EQ36_42_DRAG_UNITS_RENDERING.clone(),
        EQ35_36_DRAG_RENDERING.clone(),
        EQ19_RENDERING.clone(),
        EQ18_20_21_RENDERING.clone(),
        EQ22_ROLL_PITCH_RENDERING.clone(),
        EQ24_27_RENDERING.clone(),
        EQ29_PITCH_RENDERING.clone(),
        PLUS_ROLL_RECIPE_RENDERING.clone(),
        CROSS_ROLL_RECIPE_RENDERING.clone(),
        EQ23_RENDERING.clone(),
        EQ30_RENDERING.clone(),
        EQ23_ARTEFACT_READING_RENDERING.clone(),
        ROTOR_ORDER_RENDERING.clone(),
        FIGURE_NUMBERS_RENDERING.clone(),
        EQ19_AXIS_RENDERING.clone(),
        RESIDUAL_SPEED_WORDS_RENDERING.clone(),
        EQ3_LEGEND_RENDERING.clone(),
        FRAME_AXES_RENDERING.clone(),
        EQUATION_NUMBERS_RENDERING.clone(),
        EQ31_HEADING_RENDERING.clone(),
    ];
    out.extend(super::tables::renderings());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: f64 = 0.30;
    const JR: f64 = 0.0045;

    /// Attitudes (φ, θ, ψ) in radians, away from θ = ±90°.
    fn test_angles() -> impl Iterator<Item = (f64, f64, f64)> {
        [
            [20.0, -35.0, 50.0],
            [-40.0, 15.0, -120.0],
            [55.0_f64, 40.0, 10.0],
        ]
        .into_iter()
        .map(|a| (a[0].to_radians(), a[1].to_radians(), a[2].to_radians()))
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
    fn angular_accelerations() {
        let inertia = [0.01105, 0.01111, 0.02179];
        let rates = Vector3::new(0.7, -1.1, 0.9);
        let moments = Vector3::new(0.02, -0.015, 0.004);
        let omega_r = -80.0;
        let cons = rigid_body_angular_acceleration(&rates, omega_r, &moments, inertia, JR);
        // Hand-expanded rigid-body equations (Euler, with the rotors' gyroscopic term).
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

    use crate::units::UnitCheck;

    fn find(id: &str) -> UnitCheck {
        printed_equation_units()
            .into_iter()
            .find(|c| c.id == id)
            .unwrap_or_else(|| panic!("no unit check {id}"))
    }

    #[test]
    fn ids_are_unique() {
        let table = printed_equation_units();
        let mut ids: Vec<&str> = table.iter().map(|c| c.id.as_str()).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), table.len());
    }

    #[test]
    fn eq9_is_angular_momentum_not_moment() {
        let c = find("Eq 9");
        assert!(!c.consistent());
        let mm = c.mismatches();
        assert_eq!(mm.len(), 1);
        assert_eq!(mm[0].1, N_M_S);
        assert_eq!(c.lhs, N_M);
    }

    #[test]
    fn eq4_has_an_angular_momentum_among_moments() {
        let c = find("Eq 4");
        let mm = c.mismatches();
        assert_eq!(mm.len(), 1);
        assert_eq!((mm[0].0.as_str(), mm[0].1), ("J W", N_M_S));
        assert_eq!(c.term("W × J W"), Some(N_M));
    }

    #[test]
    fn eq47_power_is_watts() {
        let c = find("Eq 47");
        assert!(c.consistent());
        assert_eq!(c.lhs, W);
        assert!(c.mismatches().is_empty());
    }

    #[test]
    fn constants_and_drag_law() {
        assert!(find("Eq 15").consistent());
        assert!(find("Eq 16").consistent());
        assert!(find("Eq 17").consistent());
        assert!(find("Eq 18").consistent());
        assert!(find("Eq 20").consistent());
        assert!(find("Eq 36").consistent());
        assert!(find("Eq 37").consistent());
        assert!(find("Eq 23").consistent());
        assert!(find("Eq 35").consistent());
    }

    #[test]
    fn euler_equations_double_count_the_arm() {
        for id in ["Eq 39", "Eq 40", "Eq 41"] {
            let c = find(id);
            let mm = c.mismatches();
            assert_eq!(mm.len(), 1, "{id}: {mm:?}");
            assert!(mm[0].0.starts_with("(l/"));
            assert_eq!(mm[0].1, M_PER_S2, "{id}");
        }
        let c39 = find("Eq 39");
        assert_eq!(c39.term("(J_r/I_x) θ̇ Ω_r"), Some(RAD_PER_S2));
        assert_eq!(c39.term("ψ̇ θ̇ (I_y − I_z)/I_x"), Some(RAD_PER_S2));
    }

    #[test]
    fn linear_drag_with_table1_unit_mismatches() {
        for id in ["Eq 42", "Eq 43"] {
            let c = find(id);
            assert_eq!(c.lhs, N);
            let mm = c.mismatches();
            assert_eq!(mm.len(), 1, "{id}");
            assert_eq!(mm[0].1, KG_PER_S);
        }
        for id in ["Eq 44", "Eq 45"] {
            let c = find(id);
            let mm = c.mismatches();
            assert_eq!(mm.len(), 1, "{id}");
            assert_eq!(mm[0].1, PER_S);
        }
    }

    #[test]
    fn eq38_and_eq30_row4() {
        let c = find("Eq 38");
        let names: Vec<String> = c.mismatches().into_iter().map(|(t, _)| t).collect();
        assert_eq!(names, ["[p q r]", "J_r Ω", "l u2", "l u3", "u1"]);
        let c = find("Eq 30 row 4");
        let mm = c.mismatches();
        assert_eq!(mm.len(), 1);
        assert_eq!(mm[0].0, "k_H u4");
    }

    /// A right-handed triad counts +1, the same with two axes swapped −1.
    #[test]
    fn handedness_tells_the_two_triads_apart() {
        use AxisDirection::*;
        assert_eq!(handedness(&[East, North, Up]), 1.0);
        assert_eq!(handedness(&BODY_AXES), 1.0);
        assert_eq!(handedness(&EARTH_AXES), -1.0);
        assert_eq!(handedness(&[North, North, Up]), 0.0);
    }

    /// The references that are right pass the kind check (its must-pass twins), and the
    /// six that point elsewhere fail it.
    #[test]
    fn equation_references_right_and_wrong() {
        let wrong: Vec<u8> = EQUATION_REFERENCES
            .iter()
            .filter(|r| equation_kind(r.cited) != r.needs)
            .map(|r| r.cited)
            .collect();
        assert_eq!(wrong, [7, 13, 23, 2, 23, 10]);
        assert_eq!(EQUATION_REFERENCES.len() - wrong.len(), 11);
        for r in &EQUATION_REFERENCES {
            assert!(
                r.quote.text.contains(&r.cited.to_string()),
                "{} not in {:?}",
                r.cited,
                r.quote.text
            );
        }
    }
}
