//! The attitude controller: one PID per axis, the collective, and how the
//! controller is timed.
//!
//! Per axis k ∈ {roll, pitch, yaw}, with angle error e_k = reference_k − angle_k (rad)
//! and output the moment command u_{k+1} (N·m):
//! - derivative on measurement (flight-controller practice, no set-point kick):
//!   u = K_p e + K_i ∫e dt − K_d ω_k, with ω_k the body rate (p, q, r);
//! - derivative on error, filtered (Simulink's PID block, filter coefficient N):
//!   u = K_p e + K_i ∫e dt + K_d N (e − x_f), ẋ_f = N (e − x_f), x_f(0) = 0.
//!
//! Collective: u1 = m g (the paper's "throttle control"), or a tilt-compensated
//! altitude hold u1 = m (g + k_p (z_ref − z) − k_d ż) / max(cφ cθ, [`MIN_TILT_COS`]).
//!
//! Timing: continuous (the integral and filter states are part of the ODE, as in a
//! Simulink model) or sampled at a fixed rate with a zero-order hold, as a flight
//! controller runs: at each sample the output is computed from the state, then the
//! integral is advanced by forward Euler (I += e T_s) and the filter by its exact
//! discretisation (x_f ← e + (x_f − e) e^{−N T_s}).

use crate::error::{Error, Result, ensure_positive};
use crate::params::{Gains, Params};
use nalgebra::Vector3;
use std::fmt;
use std::str::FromStr;

/// Tilt compensation of the altitude hold stops growing beyond this cos φ cos θ: at
/// 60° of tilt the collective is doubled, the most a thrust-to-weight ratio of 2 can
/// give; beyond it, dividing by cos φ cos θ → 0 would ask for unbounded thrust.
pub const MIN_TILT_COS: f64 = 0.5;

/// Derivative filter coefficient of Simulink's PID block (its default N), 1/s: the
/// filter's time constant 1/N = 10 ms is ten steps of 1 ms and well below the attitude
/// loop's response time.
pub const DEFAULT_FILTER_N: f64 = 100.0;

/// Where the derivative term acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DerivativeMode {
    /// −K_d ω_k.
    Measurement,
    /// K_d N (e − x_f).
    Error,
}

impl DerivativeMode {
    /// Both modes.
    pub const ALL: [DerivativeMode; 2] = [DerivativeMode::Measurement, DerivativeMode::Error];
    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            DerivativeMode::Measurement => "measurement",
            DerivativeMode::Error => "error",
        }
    }
}
crate::error::name_enum!(DerivativeMode, "derivative mode");

/// How the collective thrust u1 is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Collective {
    /// u1 = the trim value given (m g at hover).
    Constant,
    /// Tilt-compensated altitude hold about the initial altitude, gains in 1/s², 1/s.
    AltitudeHold {
        /// Position gain, 1/s².
        kp: f64,
        /// Velocity gain, 1/s.
        kd: f64,
    },
}

impl Collective {
    /// Default altitude-hold gains (ω_n = 2 rad/s, ζ = 0.75; not in the paper).
    pub const ALTITUDE_HOLD: Collective = Collective::AltitudeHold { kp: 4.0, kd: 3.0 };
}

/// Continuous or sampled controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Timing {
    /// States in the ODE.
    Continuous,
    /// Zero-order hold at `rate_hz`.
    Sampled {
        /// Sample rate, Hz.
        rate_hz: f64,
    },
}

/// The controller's options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerOptions {
    /// Derivative on measurement or on error.
    pub derivative: DerivativeMode,
    /// Filter coefficient N of derivative on error, 1/s.
    pub filter_n: f64,
    /// Collective law.
    pub collective: Collective,
    /// Continuous or sampled.
    pub timing: Timing,
}

impl Default for ControllerOptions {
    /// Derivative on measurement, N = 100, constant collective, continuous.
    fn default() -> Self {
        ControllerOptions {
            derivative: DerivativeMode::Measurement,
            filter_n: DEFAULT_FILTER_N,
            collective: Collective::Constant,
            timing: Timing::Continuous,
        }
    }
}

impl ControllerOptions {
    /// Checks N and the rates.
    pub fn validate(&self) -> Result<()> {
        ensure_positive("filter_n", self.filter_n)?;
        if let Timing::Sampled { rate_hz } = self.timing {
            ensure_positive("sample_rate_hz", rate_hz)?;
        }
        if let Collective::AltitudeHold { kp, kd } = self.collective {
            ensure_positive("altitude_kp", kp)?;
            ensure_positive("altitude_kd", kd)?;
        }
        Ok(())
    }
}

/// The controller's output and the derivative of its states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeOutput {
    /// (u2, u3, u4), N·m.
    pub moments: Vector3<f64>,
    /// d/dt of ∫e.
    pub d_integral: Vector3<f64>,
    /// d/dt of x_f.
    pub d_filter: Vector3<f64>,
}

/// The attitude PID of all three axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    gains: Gains,
    options: ControllerOptions,
}

impl Controller {
    /// A controller with the gains of `params` and `options`.
    pub fn new(params: &Params, options: ControllerOptions) -> Result<Self> {
        options.validate()?;
        Ok(Controller {
            gains: params.gains,
            options,
        })
    }

    /// The options.
    pub fn options(&self) -> &ControllerOptions {
        &self.options
    }

    /// The continuous-time law: output and state derivative at one instant.
    pub fn attitude(
        &self,
        setpoint: &Vector3<f64>,
        euler: &Vector3<f64>,
        rates: &Vector3<f64>,
        integral: &Vector3<f64>,
        filter: &Vector3<f64>,
    ) -> AttitudeOutput {
        let mut e = setpoint - euler;
        // The yaw error is an angle: wrap it to [−π, π), so that a yaw read back from
        // the quaternion (which jumps from π to −π) does not turn into a 2π error.
        e.z = wrap_angle(e.z);
        let n = self.options.filter_n;
        let mut moments = Vector3::zeros();
        let mut d_filter = Vector3::zeros();
        for k in 0..3 {
            let g = self.gains.axis(k);
            let d = match self.options.derivative {
                DerivativeMode::Measurement => -g.kd * rates[k],
                DerivativeMode::Error => {
                    d_filter[k] = n * (e[k] - filter[k]);
                    g.kd * d_filter[k]
                }
            };
            moments[k] = g.kp * e[k] + g.ki * integral[k] + d;
        }
        AttitudeOutput {
            moments,
            d_integral: e,
            d_filter,
        }
    }

    /// One sample of the sampled controller: the held output, and the integral and
    /// filter states advanced over `ts` seconds (see the module docs).
    pub fn sample(
        &self,
        setpoint: &Vector3<f64>,
        euler: &Vector3<f64>,
        rates: &Vector3<f64>,
        integral: &mut Vector3<f64>,
        filter: &mut Vector3<f64>,
        ts: f64,
    ) -> Vector3<f64> {
        let out = self.attitude(setpoint, euler, rates, integral, filter);
        let e = out.d_integral;
        *integral += e * ts;
        if self.options.derivative == DerivativeMode::Error {
            let decay = (-self.options.filter_n * ts).exp();
            *filter = e + (*filter - e) * decay;
        }
        out.moments
    }

    /// The collective u1, N, at attitude `euler`, altitude `z` and climb rate `vz`.
    pub fn collective(
        &self,
        params: &Params,
        trim: &CollectiveTrim,
        euler: &Vector3<f64>,
        z: f64,
        vz: f64,
    ) -> f64 {
        match self.options.collective {
            Collective::Constant => trim.u1,
            Collective::AltitudeHold { kp, kd } => {
                let tilt = (euler.x.cos() * euler.y.cos()).max(MIN_TILT_COS);
                (trim.vertical + params.mass * (kp * (trim.z_ref - z) - kd * vz)) / tilt
            }
        }
    }
}

/// `a` wrapped to [−π, π); an angle already in range is returned unchanged (bit for
/// bit), so that the wrap costs no round-off in normal flight.
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::PI;
    if (-PI..PI).contains(&a) {
        a
    } else {
        (a + PI).rem_euclid(2.0 * PI) - PI
    }
}

/// The trim the collective law works about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollectiveTrim {
    /// Trim collective, N (m g at hover).
    pub u1: f64,
    /// Its vertical component u1 cos φ cos θ at the trim attitude, N.
    pub vertical: f64,
    /// Altitude to hold, m.
    pub z_ref: f64,
}

impl CollectiveTrim {
    /// Hover at altitude `z_ref`: u1 = m g.
    pub fn hover(params: &Params, z_ref: f64) -> Self {
        CollectiveTrim {
            u1: params.weight(),
            vertical: params.weight(),
            z_ref,
        }
    }
}

impl fmt::Display for Timing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Timing::Continuous => f.write_str("continuous"),
            Timing::Sampled { rate_hz } => write!(f, "{rate_hz}"),
        }
    }
}

impl FromStr for Timing {
    type Err = Error;
    /// `continuous`, or a sample rate in Hz.
    fn from_str(s: &str) -> Result<Timing> {
        if s.trim().eq_ignore_ascii_case("continuous") {
            return Ok(Timing::Continuous);
        }
        let rate: f64 = s.trim().parse().map_err(|_| {
            Error::invalid("sample_rate_hz", s, "must be `continuous` or a rate in Hz")
        })?;
        ensure_positive("sample_rate_hz", rate)?;
        Ok(Timing::Sampled { rate_hz: rate })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_roll_error_gives_positive_roll_moment() {
        let p = Params::paper_plus();
        let c = Controller::new(&p, ControllerOptions::default()).unwrap();
        let z = Vector3::zeros();
        let out = c.attitude(&Vector3::new(0.5, 0.0, 0.0), &z, &z, &z, &z);
        assert!(out.moments.x > 0.0 && out.moments.y == 0.0 && out.moments.z == 0.0);
    }

    #[test]
    fn yaw_error_is_wrapped_across_pi() {
        // heading 179° with the quaternion read-back at −179° is a 2° error, not 358°
        let p = Params::paper_plus();
        let c = Controller::new(&p, ControllerOptions::default()).unwrap();
        let z = Vector3::zeros();
        let sp = Vector3::new(0.0, 0.0, 179f64.to_radians());
        let yaw = Vector3::new(0.0, 0.0, -179f64.to_radians());
        let out = c.attitude(&sp, &yaw, &z, &z, &z);
        let want = -2f64.to_radians();
        assert!(
            (out.d_integral.z - want).abs() < 1e-12,
            "{}",
            out.d_integral.z
        );
        assert!((out.moments.z - p.gains.yaw.kp * want).abs() < 1e-12);
    }

    #[test]
    fn derivative_on_error_kicks() {
        let p = Params::paper_plus();
        let opts = ControllerOptions {
            derivative: DerivativeMode::Error,
            ..Default::default()
        };
        let c = Controller::new(&p, opts).unwrap();
        let z = Vector3::zeros();
        let out = c.attitude(&Vector3::new(0.5, 0.0, 0.0), &z, &z, &z, &z);
        let g = p.gains.roll;
        let want = g.kp * 0.5 + g.kd * DEFAULT_FILTER_N * 0.5;
        assert!((out.moments.x - want).abs() < 1e-12);
    }

    /// Distinct values on every axis, so that a swapped sign or operator shows.
    fn inputs() -> [Vector3<f64>; 5] {
        [
            Vector3::new(0.5, -0.2, 0.9),   // set-point
            Vector3::new(0.1, 0.3, -0.4),   // Euler angles
            Vector3::new(1.5, -2.5, 0.75),  // body rates
            Vector3::new(0.02, -0.03, 0.5), // integrals
            Vector3::new(0.2, -0.1, 0.05),  // filter states
        ]
    }

    #[test]
    fn attitude_law_on_measurement_term_by_term() {
        let p = Params::paper_plus();
        let c = Controller::new(&p, ControllerOptions::default()).unwrap();
        let [sp, eu, w, i, f] = inputs();
        let out = c.attitude(&sp, &eu, &w, &i, &f);
        for k in 0..3 {
            let g = p.gains.axis(k);
            let e = sp[k] - eu[k];
            let want = g.kp * e + g.ki * i[k] - g.kd * w[k];
            // One rounding per operation: a few ulps of the largest term.
            assert!((out.moments[k] - want).abs() < 1e-15, "axis {k}");
            assert_eq!(out.d_integral[k], e);
            assert_eq!(out.d_filter[k], 0.0);
        }
    }

    #[test]
    fn attitude_law_on_error_term_by_term() {
        let p = Params::paper_cross();
        let opts = ControllerOptions {
            derivative: DerivativeMode::Error,
            filter_n: 40.0,
            ..Default::default()
        };
        let c = Controller::new(&p, opts).unwrap();
        let [sp, eu, w, i, f] = inputs();
        let out = c.attitude(&sp, &eu, &w, &i, &f);
        for k in 0..3 {
            let g = p.gains.axis(k);
            let e = sp[k] - eu[k];
            let df = 40.0 * (e - f[k]);
            assert!((out.d_filter[k] - df).abs() < 1e-13, "axis {k}");
            let want = g.kp * e + g.ki * i[k] + g.kd * df;
            assert!((out.moments[k] - want).abs() < 1e-13, "axis {k}");
            assert_eq!(out.d_integral[k], e);
        }
    }

    #[test]
    fn sampled_step_advances_integral_and_filter() {
        let p = Params::paper_plus();
        let ts = 0.004;
        for mode in DerivativeMode::ALL {
            let opts = ControllerOptions {
                derivative: mode,
                filter_n: 50.0,
                ..Default::default()
            };
            let c = Controller::new(&p, opts).unwrap();
            let [sp, eu, w, i0, f0] = inputs();
            let (mut i, mut f) = (i0, f0);
            let held = c.sample(&sp, &eu, &w, &mut i, &mut f, ts);
            // The output is the continuous law at the sample instant, before the update.
            assert_eq!(held, c.attitude(&sp, &eu, &w, &i0, &f0).moments);
            let e = sp - eu;
            assert!((i - (i0 + e * ts)).amax() < 1e-16);
            match mode {
                DerivativeMode::Measurement => assert_eq!(f, f0),
                DerivativeMode::Error => {
                    let decay = (-50.0 * ts).exp();
                    let want = e + (f0 - e) * decay;
                    assert!((f - want).amax() < 1e-15, "{f} vs {want}");
                }
            }
        }
    }

    #[test]
    fn collective_laws() {
        let p = Params::paper_plus();
        let trim = CollectiveTrim {
            u1: 9.0,
            vertical: 8.5,
            z_ref: 2.0,
        };
        let constant = Controller::new(&p, ControllerOptions::default()).unwrap();
        let tilt = Vector3::new(0.3, -0.2, 1.0);
        assert_eq!(constant.collective(&p, &trim, &tilt, 1.0, 0.5), 9.0);
        let hold = Controller::new(
            &p,
            ControllerOptions {
                collective: Collective::AltitudeHold { kp: 4.0, kd: 3.0 },
                ..Default::default()
            },
        )
        .unwrap();
        let (z, vz) = (1.5, 0.25);
        let got = hold.collective(&p, &trim, &tilt, z, vz);
        let cos = 0.3f64.cos() * 0.2f64.cos();
        let want = (8.5 + p.mass * (4.0 * (2.0 - z) - 3.0 * vz)) / cos;
        assert!((got - want).abs() < 1e-13, "{got} vs {want}");
        // Beyond MIN_TILT_COS the compensation stops growing.
        let steep = Vector3::new(1.2, 0.9, 0.0);
        let got = hold.collective(&p, &trim, &steep, z, vz);
        let want = (8.5 + p.mass * (4.0 * (2.0 - z) - 3.0 * vz)) / MIN_TILT_COS;
        assert!((got - want).abs() < 1e-13, "{got} vs {want}");
    }

    #[test]
    fn hover_trim_is_the_weight() {
        let p = Params::paper_cross();
        let t = CollectiveTrim::hover(&p, 3.0);
        assert_eq!((t.u1, t.vertical, t.z_ref), (p.weight(), p.weight(), 3.0));
    }

    #[test]
    fn options_are_validated() {
        let p = Params::paper_plus();
        let bad = [
            ControllerOptions {
                filter_n: 0.0,
                ..Default::default()
            },
            ControllerOptions {
                timing: Timing::Sampled { rate_hz: -1.0 },
                ..Default::default()
            },
            ControllerOptions {
                collective: Collective::AltitudeHold { kp: 0.0, kd: 3.0 },
                ..Default::default()
            },
            ControllerOptions {
                collective: Collective::AltitudeHold { kp: 4.0, kd: -3.0 },
                ..Default::default()
            },
        ];
        for o in bad {
            assert!(o.validate().is_err(), "{o:?}");
            assert!(Controller::new(&p, o).is_err(), "{o:?}");
        }
        let good = ControllerOptions {
            timing: Timing::Sampled { rate_hz: 250.0 },
            collective: Collective::ALTITUDE_HOLD,
            ..Default::default()
        };
        let c = Controller::new(&p, good).unwrap();
        assert_eq!(*c.options(), good);
    }

    #[test]
    fn names_and_timing_round_trip() {
        for m in DerivativeMode::ALL {
            assert_eq!(m.name().parse::<DerivativeMode>().unwrap(), m);
        }
        assert_eq!(DerivativeMode::Error.name(), "error");
        assert_eq!(DerivativeMode::Measurement.to_string(), "measurement");
        assert_eq!("continuous".parse::<Timing>().unwrap(), Timing::Continuous);
        assert_eq!(
            " 250 ".parse::<Timing>().unwrap(),
            Timing::Sampled { rate_hz: 250.0 }
        );
        assert_eq!(Timing::Sampled { rate_hz: 250.0 }.to_string(), "250");
        assert_eq!(Timing::Continuous.to_string(), "continuous");
        assert!("fast".parse::<Timing>().is_err());
        assert!("0".parse::<Timing>().is_err());
    }
}
