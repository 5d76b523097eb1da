//! Trim: hover in closed form, straight flight by Newton's method on the tilt and the
//! collective.

use super::*;

/// The straight-flight trim's Newton iteration stops when ‖v̇‖ is below this fraction
/// of g: about 500 ε, the round-off of the acceleration's evaluation (a sum of terms of
/// size g), so that the iteration runs until only round-off is left.
pub const TRIM_NEWTON_TOLERANCE: f64 = 1e-13;

/// Most Newton steps of the straight-flight trim: from the fixed-point guess Newton
/// converges quadratically in a handful of steps where a trim exists; 50 bounds the
/// work where none does (it then stalls at a finite residual, reported as an error).
pub const TRIM_NEWTON_STEPS: usize = 50;

/// A straight-flight trim is accepted when ‖v̇‖ is below this fraction of g: four
/// orders above [`TRIM_NEWTON_TOLERANCE`] (a converged trim), and far below the
/// residual at which Newton stalls where no trim exists (1e−6 m/s² and more).
pub const TRIM_ACCEPT_TOLERANCE: f64 = 1e-9;

/// The central-difference step in φ and θ of the trim's Jacobian, rad: the difference's
/// truncation error (relative h² ≈ 1e−14) is at round-off and its round-off error
/// (ε/h ≈ 2e−9 relative) is ample for a Newton Jacobian, which needs a few digits only
/// (an inexact Jacobian slows Newton, it does not move the root it finds).
pub const TRIM_FD_ANGLE: f64 = 1e-7;

/// The central-difference step in u1 of the trim's Jacobian, as a fraction of the
/// weight (truncation 1e−12, round-off 2e−10 relative; see [`TRIM_FD_ANGLE`]).
pub const TRIM_FD_THRUST: f64 = 1e-6;

/// Newton on (φ, θ, u1) for v̇ = 0 of the production plant at velocity
/// V (cos χ, sin χ, 0) and ψ = χ. Returns (η, v, u1, iterations).
pub(super) fn forward_trim<const R: usize>(
    plant: &Plant<R>,
    mixer: &Mixer<R>,
    speed: f64,
    heading: f64,
) -> Result<(Vector3<f64>, Vector3<f64>, f64, usize)> {
    let velocity = Vector3::new(heading.cos(), heading.sin(), 0.0) * speed;
    let weight = plant.params().weight();
    // Initial guess: the fixed-point trim of the scenarios, solved in the heading frame.
    let local = Vector3::new(speed, 0.0, 0.0);
    let z0 = match crate::scenario::level_flight_trim(plant, mixer, local) {
        Ok(t) => Vector3::new(t.euler.x, t.euler.y, t.u1),
        Err(_) => Vector3::new(0.0, 0.0, weight),
    };
    let g = plant.params().gravity;
    let accel = straight_flight_acceleration(plant, mixer, velocity, heading);
    let newton = trim_newton(&accel, z0, g, weight);
    let (z, residual, iterations) = (newton.z, newton.residual(), newton.iterations());
    if !newton.accepted(g) {
        return Err(Error::invalid(
            "trim speed",
            speed,
            format!(
                "no straight-flight trim found (acceleration residual {residual:e} m/s² after {iterations} Newton steps)"
            ),
        ));
    }
    Ok((Vector3::new(z.x, z.y, heading), velocity, z.z, iterations))
}

/// v̇ of the production plant at velocity `velocity`, ψ = `heading` and
/// z = (φ, θ, u1): thrust u1 through the mixer, no moments, body rates zero.
pub(super) fn straight_flight_acceleration<'a, const R: usize>(
    plant: &'a Plant<R>,
    mixer: &'a Mixer<R>,
    velocity: Vector3<f64>,
    heading: f64,
) -> impl Fn(&Vector3<f64>) -> Vector3<f64> + 'a {
    move |z: &Vector3<f64>| {
        let eta = Vector3::new(z.x, z.y, heading);
        let w = mixer.matrix() * Vector4::new(z.z, 0.0, 0.0, 0.0);
        let mut s = State::at_rest(eta, w.map(signed_sqrt));
        s.quaternion = quaternion_from_euler(&eta);
        s.velocity = velocity;
        plant
            .rigid_body(&s, &s.rotor_speeds, &SVector::zeros())
            .velocity
    }
}

/// Newton's iterates on a trim's acceleration residual.
#[derive(Debug, Clone)]
pub(super) struct TrimNewton {
    /// The last iterate (φ, θ, u1).
    pub(super) z: Vector3<f64>,
    /// ‖v̇‖ at the start and after each Newton step.
    pub(super) residuals: Vec<f64>,
}

impl TrimNewton {
    pub(super) fn residual(&self) -> f64 {
        self.residuals.last().copied().unwrap_or(f64::NAN)
    }

    pub(super) fn iterations(&self) -> usize {
        self.residuals.len().saturating_sub(1)
    }

    /// A trim: ‖v̇‖ finite and at most [`TRIM_ACCEPT_TOLERANCE`] g, and a positive
    /// thrust (an inverted solution, u1 < 0, is no trim of a quadrotor).
    pub(super) fn accepted(&self, g: f64) -> bool {
        let r = self.residual();
        r.is_finite() && r <= TRIM_ACCEPT_TOLERANCE * g && self.z.z > 0.0
    }
}

/// Newton on `accel`(z) = 0 from `z0`, with central-difference Jacobians (steps
/// [`TRIM_FD_ANGLE`] in the angles, [`TRIM_FD_THRUST`] of `weight` in the thrust): it
/// stops at the first iterate with ‖v̇‖ ≤ [`TRIM_NEWTON_TOLERANCE`] g, after
/// [`TRIM_NEWTON_STEPS`], or at a singular Jacobian.
pub(super) fn trim_newton(
    accel: &dyn Fn(&Vector3<f64>) -> Vector3<f64>,
    z0: Vector3<f64>,
    g: f64,
    weight: f64,
) -> TrimNewton {
    let mut z = z0;
    let mut r = accel(&z);
    let mut residuals = vec![r.norm()];
    while r.norm() > TRIM_NEWTON_TOLERANCE * g && residuals.len() <= TRIM_NEWTON_STEPS {
        let mut jac = Matrix3::zeros();
        for k in 0..3 {
            let h = if k == 2 {
                TRIM_FD_THRUST * weight
            } else {
                TRIM_FD_ANGLE
            };
            let mut zp = z;
            let mut zm = z;
            zp[k] += h;
            zm[k] -= h;
            jac.set_column(k, &((accel(&zp) - accel(&zm)) / (2.0 * h)));
        }
        let Some(inv) = jac.try_inverse() else { break };
        z -= inv * r;
        r = accel(&z);
        residuals.push(r.norm());
    }
    TrimNewton { z, residuals }
}
