//! The vehicle under control: plant, mixer and controller as one [`System`].
//!
//! Signal flow at every evaluation: Euler angles and body rates from the state → PID
//! moments (u2, u3, u4) and collective u1 → mixer B⁺ u, clipped by the motor limits →
//! commanded rotor speeds → (through the motor lag when τ_m > 0) actual rotor speeds →
//! wrench, Ω_r and power → rigid-body derivative. With a sampled controller the command
//! u is computed at the sample instants ([`ClosedLoop::sample`]) and held in between.

use crate::controller::{CollectiveTrim, Controller, Timing};
use crate::dynamics::{Plant, State};
use crate::integrate::System;
use crate::mixer::{Mix, Mixer};
use nalgebra::{SVector, Vector3, Vector4};

/// Everything a recorder wants to know about one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs<const R: usize> {
    /// (φ, θ, ψ), rad.
    pub euler: Vector3<f64>,
    /// The wrench command (u1, u2, u3, u4) before the mixer.
    pub command: Vector4<f64>,
    /// The mixer's result, with the limits.
    pub mix: Mix<R>,
    /// Actual rotor speeds, rad/s.
    pub speeds: SVector<f64, R>,
    /// Ω_r of the actual speeds, rad/s.
    pub omega_r: f64,
    /// Shaft power, W.
    pub power: f64,
    /// The wrench the rotors deliver.
    pub wrench: Vector4<f64>,
}

/// Plant + mixer + controller.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoop<const R: usize> {
    plant: Plant<R>,
    mixer: Mixer<R>,
    controller: Controller,
    setpoint: Vector3<f64>,
    trim: CollectiveTrim,
    held: Vector4<f64>,
}

impl<const R: usize> ClosedLoop<R> {
    /// The closed loop tracking the attitude `setpoint` (φ, θ, ψ in rad) about the
    /// collective `trim`.
    pub fn new(
        plant: Plant<R>,
        mixer: Mixer<R>,
        controller: Controller,
        setpoint: Vector3<f64>,
        trim: CollectiveTrim,
    ) -> Self {
        ClosedLoop {
            plant,
            mixer,
            controller,
            setpoint,
            held: Vector4::new(trim.u1, 0.0, 0.0, 0.0),
            trim,
        }
    }

    /// The plant.
    pub fn plant(&self) -> &Plant<R> {
        &self.plant
    }

    /// The mixer.
    pub fn mixer(&self) -> &Mixer<R> {
        &self.mixer
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The attitude set-point (φ, θ, ψ), rad.
    pub fn setpoint(&self) -> Vector3<f64> {
        self.setpoint
    }

    /// Changes the attitude set-point.
    pub fn set_setpoint(&mut self, setpoint: Vector3<f64>) {
        self.setpoint = setpoint;
    }

    /// The collective trim.
    pub fn trim(&self) -> &CollectiveTrim {
        &self.trim
    }

    /// The wrench command (u1, u2, u3, u4) a sampled controller holds (its initial value
    /// is (trim u1, 0, 0, 0); unused when continuous).
    pub fn held(&self) -> Vector4<f64> {
        self.held
    }

    /// The sample period of a sampled controller, s.
    pub fn sample_period(&self) -> Option<f64> {
        match self.controller.options().timing {
            Timing::Continuous => None,
            Timing::Sampled { rate_hz } => Some(1.0 / rate_hz),
        }
    }

    /// Sampled controller: computes and holds the command from `x`, and advances the
    /// controller states in `x` over one sample period. Does nothing when continuous.
    pub fn sample(&mut self, x: &mut State<R>) {
        let Some(ts) = self.sample_period() else {
            return;
        };
        let euler = self.plant.euler(x);
        let moments = self.controller.sample(
            &self.setpoint,
            &euler,
            &x.body_rates,
            &mut x.integral,
            &mut x.filter,
            ts,
        );
        let u1 = self.controller.collective(
            self.plant.params(),
            &self.trim,
            &euler,
            x.position.z,
            x.velocity.z,
        );
        self.held = Vector4::new(u1, moments.x, moments.y, moments.z);
    }

    /// The wrench command and the controller-state derivatives at (t, x).
    fn command(
        &self,
        x: &State<R>,
        euler: &Vector3<f64>,
    ) -> (Vector4<f64>, Vector3<f64>, Vector3<f64>) {
        match self.controller.options().timing {
            Timing::Sampled { .. } => (self.held, Vector3::zeros(), Vector3::zeros()),
            Timing::Continuous => {
                let out = self.controller.attitude(
                    &self.setpoint,
                    euler,
                    &x.body_rates,
                    &x.integral,
                    &x.filter,
                );
                let u1 = self.controller.collective(
                    self.plant.params(),
                    &self.trim,
                    euler,
                    x.position.z,
                    x.velocity.z,
                );
                let m = out.moments;
                (
                    Vector4::new(u1, m.x, m.y, m.z),
                    out.d_integral,
                    out.d_filter,
                )
            }
        }
    }

    /// Actual rotor speeds and their rates for the mixer result `mix`.
    fn rotors(&self, x: &State<R>, mix: &Mix<R>) -> (SVector<f64, R>, SVector<f64, R>) {
        let tau = self.plant.params().tau_m;
        let cmd = mix.speeds();
        if tau > 0.0 {
            (x.rotor_speeds, (cmd - x.rotor_speeds) / tau)
        } else {
            (cmd, SVector::zeros())
        }
    }

    /// The signals at (t, x).
    pub fn outputs(&self, x: &State<R>) -> Outputs<R> {
        let euler = self.plant.euler(x);
        let (command, _, _) = self.command(x, &euler);
        let mix = self.mixer.mix(&command, self.plant.options().limits);
        let (speeds, _) = self.rotors(x, &mix);
        Outputs {
            euler,
            command,
            mix,
            speeds,
            omega_r: self.plant.omega_r(&speeds),
            power: self.plant.power(&speeds),
            wrench: self.plant.wrench(&speeds),
        }
    }
}

impl<const R: usize> System for ClosedLoop<R> {
    type State = State<R>;

    fn derivative(&self, _t: f64, x: &State<R>) -> State<R> {
        let euler = self.plant.euler(x);
        let (command, d_integral, d_filter) = self.command(x, &euler);
        let mix = self.mixer.mix(&command, self.plant.options().limits);
        let (speeds, accel) = self.rotors(x, &mix);
        let mut d = self.plant.rigid_body(x, &speeds, &accel);
        d.rotor_speeds = accel;
        d.integral = d_integral;
        d.filter = d_filter;
        d
    }

    /// Normalises the quaternion, derives the other attitude and, with instantaneous
    /// motors, records the commanded speeds as the actual ones.
    fn project(&self, _t: f64, x: &mut State<R>) {
        self.plant.sync_attitude(x);
        if self.plant.params().tau_m == 0.0 {
            x.rotor_speeds = self.outputs(x).speeds;
        }
    }
}
