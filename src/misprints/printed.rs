//! The paper's printed equations as code (`eqN_printed*`, typos included) and their
//! consistent counterparts, in the crate's conventions: world z up, body x forward, y
//! left, z up, Z-Y-X Euler angles with R = R_z(ψ) R_y(θ) R_x(φ) (body → world), wrench
//! u = (u1, u2, u3, u4) = B (Ω1², Ω2², Ω3², Ω4²). The convention-fixing equations (the
//! mixer rows and mixers of Eqs 18–30, Eq 10, the rotor recipes) are data in
//! [`crate::conventions`], where every labelling is tried.

use nalgebra::{Matrix3, Vector3, Vector4};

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

/// Orthogonality residual max|RᵀR − I|.
pub fn orthogonality_residual(r: &Matrix3<f64>) -> f64 {
    (r.transpose() * r - Matrix3::identity()).amax()
}

/// Eq 38 as printed: the angular-acceleration vector multiplied by the 3×3 J.
pub const EQ38_PRINTED_ACCELERATION: [&str; 4] = ["φ̈", "θ̈", "ψ̈", "ψ̈"];

/// Eq 38 as printed: the right-hand side (l u2, l u3, u1).
pub const EQ38_PRINTED_RHS: [&str; 3] = ["l u2", "l u3", "u1"];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::misprints::{TEST_ANGLES_DEG, test_angles};

    const M: f64 = 0.841;
    const G: f64 = 9.81;
    const L: f64 = 0.30;
    const KF: f64 = 1.3328e-5;
    const KH: f64 = 1.3858e-6;
    const JR: f64 = 0.0045;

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

    #[test]
    fn hover_numbers() {
        let omega_h = hover_rotor_speed(M, G, KF);
        assert!((omega_h - 393.39).abs() < 0.01, "{omega_h}");
        let p = hover_power(M, G, KF, KH);
        assert!((p - 4.0 * KH * omega_h.powi(3)).abs() < 1e-9);
        assert!((p - 337.5).abs() < 0.5, "{p}");
    }

    #[test]
    fn test_angles_are_the_named_ones() {
        assert_eq!(test_angles().count(), TEST_ANGLES_DEG.len());
    }
}
