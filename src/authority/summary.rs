//! The numbers of one attainable moment set, as `quadspec authority` prints them and
//! `audit.json` carries them.

use super::{AttainableSet, Polytope};
use crate::error::Result;
use nalgebra::Vector3;
use serde::Serialize;
use std::fmt::Write as _;

/// Spacing of the roll-pitch directions sampled in a summary, degrees: 24 directions,
/// which include both body axes and both diagonals of every preset.
pub const SAMPLE_STEP_DEG: u32 = 15;

/// Both measures along one body axis, both ways.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisAuthority {
    /// `roll`, `pitch` or `yaw`.
    pub axis: &'static str,
    /// h(+e), N·m.
    pub support_positive: f64,
    /// h(−e), N·m.
    pub support_negative: f64,
    /// p(+e), N·m (`None` when 0 is not attainable).
    pub pure_positive: Option<f64>,
    /// p(−e), N·m.
    pub pure_negative: Option<f64>,
}

/// Both measures along one roll-pitch direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectionSample {
    /// Angle from the roll axis towards the pitch axis, degrees.
    pub angle_deg: f64,
    /// h(d), N·m.
    pub support_nm: f64,
    /// p(d), N·m (`None` when 0 is not attainable).
    pub pure_nm: Option<f64>,
}

/// The numbers of one set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AuthoritySummary {
    /// Frame name.
    pub frame: String,
    /// Rotors.
    pub rotors: usize,
    /// Collective thrust T, N.
    pub collective_n: f64,
    /// The collectives at which the set is non-empty, N.
    pub collective_range_n: [f64; 2],
    /// Ω²_min and Ω²_max, rad²/s².
    pub omega_squared_limits: [f64; 2],
    /// Volume, N³·m³.
    pub volume_n3m3: f64,
    /// Radius of the largest ball about 0 inside (isotropic authority), N·m.
    pub isotropic_radius_nm: Option<f64>,
    /// Both measures along each body axis.
    pub axes: Vec<AxisAuthority>,
    /// Both measures every [`SAMPLE_STEP_DEG`] degrees in the roll-pitch plane.
    pub roll_pitch: Vec<DirectionSample>,
    /// The polytope's vertices (roll, pitch, yaw), N·m.
    pub vertices: Vec<[f64; 3]>,
    /// Number of facets.
    pub facets: usize,
}

impl AuthoritySummary {
    /// The numbers of `set`.
    pub fn new(set: &AttainableSet) -> Result<AuthoritySummary> {
        let poly: Polytope = set.polytope()?;
        let pure = |d: &Vector3<f64>| -> Result<Option<f64>> {
            if set.zero_inside() {
                set.pure(d).map(Some)
            } else {
                Ok(None)
            }
        };
        let mut axes = Vec::new();
        for (axis, e) in [
            ("roll", Vector3::x()),
            ("pitch", Vector3::y()),
            ("yaw", Vector3::z()),
        ] {
            axes.push(AxisAuthority {
                axis,
                support_positive: set.support(&e)?.value,
                support_negative: set.support(&-e)?.value,
                pure_positive: pure(&e)?,
                pure_negative: pure(&-e)?,
            });
        }
        let mut roll_pitch = Vec::new();
        for k in 0..360 / SAMPLE_STEP_DEG {
            let angle_deg = f64::from(k * SAMPLE_STEP_DEG);
            let a = angle_deg.to_radians();
            let d = Vector3::new(a.cos(), a.sin(), 0.0);
            roll_pitch.push(DirectionSample {
                angle_deg,
                support_nm: set.support(&d)?.value,
                pure_nm: pure(&d)?,
            });
        }
        let (lo, hi) = set.collective_range();
        let limits = set.limits();
        Ok(AuthoritySummary {
            frame: set.frame().to_string(),
            rotors: set.rotors(),
            collective_n: set.collective(),
            collective_range_n: [lo, hi],
            omega_squared_limits: [limits.w_min, limits.w_max],
            volume_n3m3: poly.volume,
            isotropic_radius_nm: poly.inscribed_radius(),
            axes,
            roll_pitch,
            vertices: poly.vertices.iter().map(|v| [v.x, v.y, v.z]).collect(),
            facets: poly.facets.len(),
        })
    }

    /// As JSON (plain numbers and strings always serialise).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// As text, one quantity a line.
    pub fn render(&self) -> String {
        let opt =
            |v: Option<f64>| v.map_or("n/a (0 not attainable)".to_string(), |v| format!("{v:.6}"));
        let mut o = String::new();
        let _ = writeln!(
            o,
            "{}: attainable moment set at collective {:.6} N (attainable collectives [{:.6}, {:.6}] N; Ω² in [{:.3}, {:.3}] rad²/s², {} rotors)",
            self.frame,
            self.collective_n,
            self.collective_range_n[0],
            self.collective_range_n[1],
            self.omega_squared_limits[0],
            self.omega_squared_limits[1],
            self.rotors
        );
        let _ = writeln!(
            o,
            "  volume {:.6e} N³·m³, {} vertices, {} facets",
            self.volume_n3m3,
            self.vertices.len(),
            self.facets
        );
        let _ = writeln!(
            o,
            "  isotropic radius (largest moment ball about 0) {} N·m",
            opt(self.isotropic_radius_nm)
        );
        let _ = writeln!(
            o,
            "  per axis, N·m: support h(+e) h(−e) | largest pure moment p(+e) p(−e)"
        );
        for a in &self.axes {
            let _ = writeln!(
                o,
                "    {:<5} {:10.6} {:10.6} | {:>10} {:>10}",
                a.axis,
                a.support_positive,
                a.support_negative,
                opt(a.pure_positive),
                opt(a.pure_negative)
            );
        }
        let _ = writeln!(
            o,
            "  roll-pitch directions (angle from roll towards pitch), N·m: support h | pure p"
        );
        for s in &self.roll_pitch {
            let _ = writeln!(
                o,
                "    {:5.1} deg {:10.6} | {:>10}",
                s.angle_deg,
                s.support_nm,
                opt(s.pure_nm)
            );
        }
        o.trim_end().to_string()
    }
}
