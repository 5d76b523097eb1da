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

impl<const R: usize> Outputs<R> {
    /// The signals of actual rotor speeds `speeds` on `plant`, with the attitude, the
    /// wrench command and the mixer result that led to them.
    pub fn of(
        plant: &Plant<R>,
        euler: Vector3<f64>,
        command: Vector4<f64>,
        mix: Mix<R>,
        speeds: SVector<f64, R>,
    ) -> Self {
        Outputs {
            euler,
            command,
            mix,
            speeds,
            omega_r: plant.omega_r(&speeds),
            power: plant.power(&speeds),
            wrench: plant.wrench(&speeds),
        }
    }
}

/// The actual rotor speeds and their rates in state `x` for the mixer result `mix`
/// ([`crate::mixer::motor_response`]: first-order lags Ω̇_i = (Ω_cmd,i − Ω_i)/τ_m toward
/// the commanded speeds, or the commanded speeds themselves for τ_m = 0).
pub fn motors<const R: usize>(
    tau_m: f64,
    x: &State<R>,
    mix: &Mix<R>,
) -> (SVector<f64, R>, SVector<f64, R>) {
    crate::mixer::motor_response(tau_m, &x.rotor_speeds, &mix.speeds())
}

/// Plant + mixer + controller.
///
/// ```
/// use quadspec::{Frame, Model, ScenarioKind, SimConfig, integrate::rk4};
/// let cfg = SimConfig::new(Frame::Plus, Model::Reference, ScenarioKind::Hover);
/// let (sys, x0) = quadspec::scenario::build::<4>(&cfg)?; // the loop and its trim
/// let x1 = rk4(&sys, 0.0, &x0, 1e-3);
/// // At the hover trim one RK4 step leaves the vehicle where it was.
/// assert!((x1.position - x0.position).norm() < 1e-9);
/// # Ok::<(), quadspec::Error>(())
/// ```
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
        motors(self.plant.params().tau_m, x, mix)
    }

    /// The signals at (t, x).
    pub fn outputs(&self, x: &State<R>) -> Outputs<R> {
        let euler = self.plant.euler(x);
        let (command, _, _) = self.command(x, &euler);
        let mix = self.mixer.mix(&command, self.plant.options().limits);
        let (speeds, _) = self.rotors(x, &mix);
        Outputs::of(&self.plant, euler, command, mix, speeds)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{ControllerOptions, DerivativeMode};
    use crate::dynamics::ModelOptions;
    use crate::frame::Frame;
    use crate::params::Params;

    /// The plus quad under control, tracking (0.3, −0.2, 0.1) rad, with `tau_m` and
    /// `timing`.
    fn loop_of(tau_m: f64, timing: Timing) -> ClosedLoop<4> {
        let p = Params::paper_plus().with(|s| s.tau_m = tau_m).unwrap();
        let g = Frame::Plus.geometry::<4>(p.arm_length).unwrap();
        let mixer = Mixer::new(&g, &p).unwrap();
        let opts = ControllerOptions {
            derivative: DerivativeMode::Error,
            timing,
            ..Default::default()
        };
        let controller = Controller::new(&p, opts).unwrap();
        let plant = Plant::new(p, &g, ModelOptions::REFERENCE);
        ClosedLoop::new(
            plant,
            mixer,
            controller,
            Vector3::new(0.3, -0.2, 0.1),
            CollectiveTrim::hover(&p, 0.0),
        )
    }

    /// A state off the trim on every component the loop reads.
    fn state(cl: &ClosedLoop<4>) -> State<4> {
        let hover = cl.mixer().hover().map(f64::sqrt);
        let mut x = State::at_rest(Vector3::new(0.05, 0.02, -0.01), hover * 0.98);
        x.body_rates = Vector3::new(0.1, -0.2, 0.05);
        x.integral = Vector3::new(0.01, 0.02, -0.03);
        x.filter = Vector3::new(0.02, -0.01, 0.0);
        x
    }

    #[test]
    fn accessors() {
        let mut cl = loop_of(0.0, Timing::Continuous);
        assert_eq!(cl.setpoint(), Vector3::new(0.3, -0.2, 0.1));
        cl.set_setpoint(Vector3::new(0.0, 0.5, 0.0));
        assert_eq!(cl.setpoint(), Vector3::new(0.0, 0.5, 0.0));
        assert_eq!(cl.sample_period(), None);
        assert_eq!(cl.trim().u1, cl.plant().params().weight());
        assert_eq!(cl.controller().options().derivative, DerivativeMode::Error);
        let sampled = loop_of(0.0, Timing::Sampled { rate_hz: 250.0 });
        assert_eq!(sampled.sample_period(), Some(1.0 / 250.0));
    }

    #[test]
    fn continuous_derivative_and_outputs_follow_the_signal_flow() {
        let cl = loop_of(0.0, Timing::Continuous);
        let x = state(&cl);
        let euler = cl.plant().euler(&x);
        let law = cl.controller().attitude(
            &cl.setpoint(),
            &euler,
            &x.body_rates,
            &x.integral,
            &x.filter,
        );
        let out = cl.outputs(&x);
        let m = law.moments;
        assert_eq!(out.command, Vector4::new(cl.trim().u1, m.x, m.y, m.z));
        assert_eq!(out.euler, euler);
        let mix = cl.mixer().mix(&out.command, true);
        assert_eq!(out.mix, mix);
        // Instantaneous motors: the commanded speeds act, whatever the state holds.
        assert_eq!(out.speeds, mix.speeds());
        assert_eq!(out.omega_r, cl.plant().omega_r(&out.speeds));
        assert_eq!(out.power, cl.plant().power(&out.speeds));
        assert_eq!(out.wrench, cl.plant().wrench(&out.speeds));
        let d = cl.derivative(0.0, &x);
        let rigid = cl.plant().rigid_body(&x, &out.speeds, &SVector::zeros());
        assert_eq!(d.body_rates, rigid.body_rates);
        assert_eq!(d.velocity, rigid.velocity);
        assert_eq!(d.quaternion, rigid.quaternion);
        assert_eq!(d.rotor_speeds, SVector::<f64, 4>::zeros());
        assert_eq!(d.integral, law.d_integral);
        assert_eq!(d.filter, law.d_filter);
        assert!(d.filter.amax() > 0.0 && d.integral.amax() > 0.0);
    }

    #[test]
    fn motor_lag_drives_the_rotor_states() {
        let tau = 0.05;
        let cl = loop_of(tau, Timing::Continuous);
        let x = state(&cl);
        let out = cl.outputs(&x);
        // With a lag the actual speeds are the state's, not the command.
        assert_eq!(out.speeds, x.rotor_speeds);
        let cmd = out.mix.speeds();
        let d = cl.derivative(0.0, &x);
        let want = (cmd - x.rotor_speeds) / tau;
        assert!((d.rotor_speeds - want).amax() < 1e-9 * want.amax());
        assert!(want.amax() > 1.0);
        // Projection keeps the lagged speeds; without lag it writes the command.
        let mut y = x;
        cl.project(0.0, &mut y);
        assert_eq!(y.rotor_speeds, x.rotor_speeds);
        let instant = loop_of(0.0, Timing::Continuous);
        let mut z = x;
        instant.project(0.0, &mut z);
        assert_eq!(z.rotor_speeds, instant.outputs(&x).mix.speeds());
        assert!((z.quaternion.norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn sampled_controller_holds_its_command() {
        let mut cl = loop_of(0.0, Timing::Sampled { rate_hz: 200.0 });
        let x0 = state(&cl);
        let mut x = x0;
        cl.sample(&mut x);
        let euler = cl.plant().euler(&x0);
        let (mut i, mut f) = (x0.integral, x0.filter);
        let held = cl.controller().sample(
            &cl.setpoint(),
            &euler,
            &x0.body_rates,
            &mut i,
            &mut f,
            1.0 / 200.0,
        );
        assert_eq!((x.integral, x.filter), (i, f));
        let out = cl.outputs(&x);
        assert_eq!(
            out.command,
            Vector4::new(cl.trim().u1, held.x, held.y, held.z)
        );
        // Between samples the controller states do not move and the command is held
        // whatever the attitude does.
        let d = cl.derivative(0.0, &x);
        assert_eq!((d.integral, d.filter), (Vector3::zeros(), Vector3::zeros()));
        let mut tilted = x;
        tilted.quaternion = crate::dynamics::quaternion_from_euler(&Vector3::new(0.4, 0.0, 0.0));
        assert_eq!(cl.outputs(&tilted).command, out.command);
        // A continuous loop's sample() changes nothing.
        let mut cont = loop_of(0.0, Timing::Continuous);
        let mut y = x0;
        cont.sample(&mut y);
        assert_eq!(y, x0);
    }
}
