//! The draws: one relative error factor per parameter of Tables 1–2 ([`Drawn`]), their
//! distributions ([`Uncertainty`]) and draw k of a seed ([`draw`]).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::params::{Params, ParamsSpec};
use crate::stats::Stream;

/// A parameter of Tables 1–2 the Monte Carlo study draws one relative error factor for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Drawn {
    /// m.
    Mass,
    /// L.
    ArmLength,
    /// K_f.
    Kf,
    /// K_h.
    Kh,
    /// J_r (of the configuration).
    Jr,
    /// I_x and I_y (one factor: the frames are 4-fold symmetric).
    InertiaXy,
    /// I_z.
    InertiaZ,
    /// K_dx and K_dy (one factor, as for the inertias).
    DragXy,
    /// K_dz.
    DragZ,
}

impl Drawn {
    /// Every drawn factor, in drawing order (the order of [`Draw::factors`]).
    pub const ALL: [Drawn; 9] = [
        Drawn::Mass,
        Drawn::ArmLength,
        Drawn::Kf,
        Drawn::Kh,
        Drawn::Jr,
        Drawn::InertiaXy,
        Drawn::InertiaZ,
        Drawn::DragXy,
        Drawn::DragZ,
    ];

    /// The `[uncertainty]` key.
    pub fn key(self) -> &'static str {
        match self {
            Drawn::Mass => "mass",
            Drawn::ArmLength => "arm_length",
            Drawn::Kf => "kf",
            Drawn::Kh => "kh",
            Drawn::Jr => "jr",
            Drawn::InertiaXy => "inertia_xy",
            Drawn::InertiaZ => "inertia_z",
            Drawn::DragXy => "drag_xy",
            Drawn::DragZ => "drag_z",
        }
    }

    /// The parameter's symbol ("I_x = I_y", "K_dz", "m").
    pub fn symbol(self) -> &'static str {
        match self {
            Drawn::Mass => "m",
            Drawn::ArmLength => "L",
            Drawn::Kf => "K_f",
            Drawn::Kh => "K_h",
            Drawn::Jr => "J_r",
            Drawn::InertiaXy => "I_x = I_y",
            Drawn::InertiaZ => "I_z",
            Drawn::DragXy => "K_dx = K_dy",
            Drawn::DragZ => "K_dz",
        }
    }

    /// Position in [`Drawn::ALL`].
    pub(super) fn index(self) -> usize {
        Drawn::ALL.iter().position(|d| *d == self).unwrap_or(0)
    }

    /// Multiplies this parameter's table values in `spec` by `f` (J_r is the
    /// configuration's: see [`Draw::jr_factor`]).
    fn scale(self, spec: &mut ParamsSpec, f: f64) {
        match self {
            Drawn::Mass => spec.mass *= f,
            Drawn::ArmLength => spec.arm_length *= f,
            Drawn::Kf => spec.kf *= f,
            Drawn::Kh => spec.kh *= f,
            Drawn::Jr => {}
            Drawn::InertiaXy => {
                spec.inertia[0] *= f;
                spec.inertia[1] *= f;
            }
            Drawn::InertiaZ => spec.inertia[2] *= f,
            Drawn::DragXy => {
                spec.drag[0] *= f;
                spec.drag[1] *= f;
            }
            Drawn::DragZ => spec.drag[2] *= f,
        }
    }
}

/// How one factor is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// 1: the table value.
    Fixed,
    /// Log-uniform over [1 − f, 1 + f].
    Relative(f64),
    /// Log-uniform over [1/f, f] (f > 1).
    Factor(f64),
}

impl Distribution {
    /// Checks the distribution for parameter `key`.
    fn validate(&self, key: &str) -> Result<()> {
        match *self {
            Distribution::Fixed => Ok(()),
            Distribution::Relative(f) if f.is_finite() && f > 0.0 && f < 1.0 => Ok(()),
            Distribution::Relative(f) => Err(Error::invalid(
                format!("uncertainty.{key}.relative"),
                f,
                "must be a fraction strictly between 0 and 1",
            )),
            Distribution::Factor(f) if f.is_finite() && f > 1.0 => Ok(()),
            Distribution::Factor(f) => Err(Error::invalid(
                format!("uncertainty.{key}.factor"),
                f,
                "must be a finite number greater than 1 (the factor is drawn in [1/f, f])",
            )),
        }
    }

    /// The interval [lo, hi] of the factor.
    pub fn bounds(&self) -> [f64; 2] {
        match *self {
            Distribution::Fixed => [1.0, 1.0],
            Distribution::Relative(f) => [1.0 - f, 1.0 + f],
            Distribution::Factor(f) => [1.0 / f, f],
        }
    }

    /// A factor drawn from `s` (1 without drawing when fixed).
    fn draw(&self, s: &mut Stream) -> f64 {
        match *self {
            Distribution::Fixed => 1.0,
            _ => {
                let [lo, hi] = self.bounds();
                s.log_uniform(lo, hi)
            }
        }
    }
}

/// The distributions of every drawn factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Uncertainty {
    /// Per parameter, in [`Drawn::ALL`] order.
    pub distributions: Vec<(Drawn, Distribution)>,
}

/// The default spread of the measured and estimated parameters (±10 %).
pub const DEFAULT_RELATIVE: f64 = 0.1;

/// The default factor of J_r about each configuration's own value: from half to twice
/// it (a propeller's thin-rod estimate without or with a motor bell of the same order).
pub const DEFAULT_JR_FACTOR: f64 = 2.0;

impl Uncertainty {
    /// The defaults of the module table.
    pub fn paper() -> Self {
        Uncertainty {
            distributions: Drawn::ALL
                .iter()
                .map(|&d| {
                    (
                        d,
                        match d {
                            Drawn::Jr => Distribution::Factor(DEFAULT_JR_FACTOR),
                            _ => Distribution::Relative(DEFAULT_RELATIVE),
                        },
                    )
                })
                .collect(),
        }
    }

    /// The distribution of `d`.
    pub fn of(&self, d: Drawn) -> Distribution {
        self.distributions
            .iter()
            .find(|(x, _)| *x == d)
            .map_or(Distribution::Fixed, |(_, dist)| *dist)
    }

    /// Checks every distribution.
    pub fn validate(&self) -> Result<()> {
        for (d, dist) in &self.distributions {
            dist.validate(d.key())?;
        }
        Ok(())
    }

    /// `self` with the `[uncertainty]` table of a TOML text applied; `origin` names the
    /// text in errors.
    pub fn with_toml(&self, text: &str, origin: &str) -> Result<Self> {
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct File {
            #[serde(default)]
            uncertainty: std::collections::BTreeMap<String, Spec>,
        }
        #[derive(serde::Deserialize)]
        #[serde(untagged)]
        enum Spec {
            Word(String),
            Table(Table),
        }
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Table {
            relative: Option<f64>,
            factor: Option<f64>,
        }
        let file: File = crate::config::parse_toml(text, origin)?;
        let mut out = self.clone();
        for (key, spec) in file.uncertainty {
            let d = Drawn::ALL
                .into_iter()
                .find(|d| d.key() == key)
                .ok_or_else(|| Error::UnknownName {
                    kind: "uncertain parameter",
                    value: key.clone(),
                    expected: Drawn::ALL.map(Drawn::key).join(", "),
                })?;
            let dist = match spec {
                Spec::Word(w) if w == "fixed" => Distribution::Fixed,
                Spec::Word(w) => {
                    return Err(Error::invalid(
                        format!("uncertainty.{key}"),
                        w,
                        "must be \"fixed\" or a table with `relative` or `factor`",
                    ));
                }
                Spec::Table(Table {
                    relative: Some(f),
                    factor: None,
                }) => Distribution::Relative(f),
                Spec::Table(Table {
                    relative: None,
                    factor: Some(f),
                }) => Distribution::Factor(f),
                Spec::Table(_) => {
                    return Err(Error::invalid(
                        format!("uncertainty.{key}"),
                        "{…}",
                        "needs exactly one of `relative` (a fraction f: [1 − f, 1 + f]) and `factor` (f > 1: [1/f, f])",
                    ));
                }
            };
            dist.validate(&key)?;
            match out.distributions.iter_mut().find(|(x, _)| *x == d) {
                Some(slot) => slot.1 = dist,
                None => out.distributions.push((d, dist)),
            }
        }
        Ok(out)
    }
}

/// Inertia factor pairs to try before giving up on a physical body.
pub const MAX_INERTIA_TRIES: usize = 1000;

/// The triangle inequalities of a rigid body's principal inertias.
fn physical(i: &[f64; 3]) -> bool {
    i[0] <= i[1] + i[2] && i[1] <= i[0] + i[2] && i[2] <= i[0] + i[1]
}

/// One draw: a factor per parameter and the two frames' parameters they make.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// The draw's index.
    pub index: u64,
    /// The factors, in [`Drawn::ALL`] order.
    pub factors: [f64; 9],
    /// The plus frame's parameters (Tables 1–2 times the factors; J_r as in Table 1:
    /// the configuration's J_r times [`Draw::jr_factor`] is what flies).
    pub plus: Params,
    /// The cross frame's.
    pub cross: Params,
}

impl Draw {
    /// The factor of `d`.
    pub fn factor(&self, d: Drawn) -> f64 {
        self.factors[d.index()]
    }

    /// The factor on the configuration's own J_r.
    pub fn jr_factor(&self) -> f64 {
        self.factor(Drawn::Jr)
    }
}

/// Draw `index` under `seed`: one factor per parameter, in [`Drawn::ALL`] order, the
/// inertia pair redrawn until both frames are physical bodies.
pub fn draw(u: &Uncertainty, seed: u64, index: u64) -> Result<Draw> {
    let mut s = Stream::new(seed, index);
    let (plus0, cross0) = (Params::paper_plus().spec(), Params::paper_cross().spec());
    let mut factors = [1.0; 9];
    let mut k = 0;
    while k < Drawn::ALL.len() {
        let d = Drawn::ALL[k];
        if d == Drawn::InertiaXy {
            let (dxy, dz) = (u.of(Drawn::InertiaXy), u.of(Drawn::InertiaZ));
            let mut tries = 0;
            loop {
                let (fxy, fz) = (dxy.draw(&mut s), dz.draw(&mut s));
                let ok = [plus0, cross0].iter().all(|t| {
                    physical(&[t.inertia[0] * fxy, t.inertia[1] * fxy, t.inertia[2] * fz])
                });
                if ok {
                    factors[k] = fxy;
                    factors[k + 1] = fz;
                    break;
                }
                tries += 1;
                if tries >= MAX_INERTIA_TRIES {
                    return Err(Error::invalid(
                        "uncertainty.inertia_z",
                        format!("{dz:?} with inertia_xy {dxy:?}"),
                        format!(
                            "no physical inertia (I_z ≤ I_x + I_y in both frames) in {MAX_INERTIA_TRIES} draws: narrow the distributions"
                        ),
                    ));
                }
            }
            k += 2;
        } else {
            factors[k] = u.of(d).draw(&mut s);
            k += 1;
        }
    }
    let make = |mut spec: ParamsSpec| -> Result<Params> {
        for (d, f) in Drawn::ALL.iter().zip(factors) {
            d.scale(&mut spec, f);
        }
        Params::new(spec)
    };
    Ok(Draw {
        index,
        factors,
        plus: make(plus0)?,
        cross: make(cross0)?,
    })
}

/// The names of the drawn factors, in the order of [`Draw::factors`].
pub fn columns() -> Vec<String> {
    Drawn::ALL.iter().map(|d| d.symbol().to_string()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_depend_only_on_seed_and_index_and_stay_in_their_ranges() {
        let u = Uncertainty::paper();
        let a = draw(&u, 7, 42).expect("draw");
        assert_eq!(a, draw(&u, 7, 42).expect("draw"));
        assert_ne!(draw(&u, 7, 43).expect("draw"), a);
        for d in Drawn::ALL {
            let [lo, hi] = u.of(d).bounds();
            assert!((lo..=hi).contains(&a.factor(d)), "{d:?}: {}", a.factor(d));
        }
        assert_eq!(columns().len(), Drawn::ALL.len());
    }

    /// Both frames are one airframe: every parameter Tables 1–2 give both frames is
    /// the same number in both, bit for bit, and each frame's own entries are its
    /// table value times the same factor (so the tables' differences are kept).
    #[test]
    fn paired_draws_share_the_shared_parameters_bit_for_bit() {
        let u = Uncertainty::paper();
        let (tp, tc) = (Params::paper_plus(), Params::paper_cross());
        for k in 0..200 {
            let d = draw(&u, 11, k).expect("draw");
            let (p, c) = (&d.plus, &d.cross);
            for (a, b) in [
                (p.mass, c.mass),
                (p.arm_length, c.arm_length),
                (p.kf, c.kf),
                (p.kh, c.kh),
                (p.jr, c.jr),
                (p.inertia[2], c.inertia[2]),
                (p.drag[2], c.drag[2]),
            ] {
                assert_eq!(a.to_bits(), b.to_bits(), "draw {k}");
            }
            let fxy = d.factor(Drawn::InertiaXy);
            let fd = d.factor(Drawn::DragXy);
            for i in 0..2 {
                assert_eq!(p.inertia[i].to_bits(), (tp.inertia[i] * fxy).to_bits());
                assert_eq!(c.inertia[i].to_bits(), (tc.inertia[i] * fxy).to_bits());
                assert_eq!(p.drag[i].to_bits(), (tp.drag[i] * fd).to_bits());
                assert_eq!(c.drag[i].to_bits(), (tc.drag[i] * fd).to_bits());
            }
            assert!(physical(&p.inertia) && physical(&c.inertia), "draw {k}");
        }
    }

    #[test]
    fn the_toml_table_overrides_and_rejects_what_it_cannot_use() {
        let u = Uncertainty::paper()
            .with_toml(
                "[uncertainty]\nmass = { relative = 0.05 }\njr = { factor = 3 }\ndrag_xy = \"fixed\"\n",
                "t",
            )
            .expect("valid");
        assert_eq!(u.of(Drawn::Mass), Distribution::Relative(0.05));
        assert_eq!(u.of(Drawn::Jr), Distribution::Factor(3.0));
        assert_eq!(u.of(Drawn::DragXy), Distribution::Fixed);
        let d = draw(&u, 1, 0).expect("draw");
        assert_eq!(d.plus.drag[0], Params::paper_plus().drag[0]);
        for bad in [
            "[uncertainty]\nmass = { relative = 1.5 }\n",
            "[uncertainty]\nmas = \"fixed\"\n",
            "[uncertainty]\njr = { factor = 0.5 }\n",
            "[uncertainty]\njr = { range = [1e-5, 1e-3] }\n",
            "[uncertainty]\nkf = { relative = 0.1, factor = 2.0 }\n",
            "[uncertainty]\nkh = \"wide\"\n",
        ] {
            assert!(Uncertainty::paper().with_toml(bad, "t").is_err(), "{bad}");
        }
    }
}
