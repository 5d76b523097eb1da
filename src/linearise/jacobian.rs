//! The model about one trim and its analytic Jacobians: A = ∂f/∂x and B = ∂f/∂u of the
//! production right-hand sides, open and closed loop (the equations are in the parent
//! module's docs).

use super::*;

/// The model about one trim, for any rotor count R: the production right-hand sides
/// and their analytic Jacobians at any state.
#[derive(Debug, Clone)]
pub struct LinearModel<const R: usize> {
    plant: Plant<R>,
    mixer: Mixer<R>,
    closed: ClosedLoop<R>,
    spin: SVector<f64, R>,
    x0: SVector<f64, N>,
    w0: SVector<f64, R>,
    trim: TrimPoint,
}

pub(super) fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// ∂R/∂φ, ∂R/∂θ, ∂R/∂ψ of R = R_z(ψ) R_y(θ) R_x(φ).
pub fn rotation_partials(euler: &Vector3<f64>) -> [Matrix3<f64>; 3] {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    let (sp, cp) = euler.z.sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cf, -sf, 0.0, sf, cf);
    let ry = Matrix3::new(ct, 0.0, st, 0.0, 1.0, 0.0, -st, 0.0, ct);
    let rz = Matrix3::new(cp, -sp, 0.0, sp, cp, 0.0, 0.0, 0.0, 1.0);
    let drx = Matrix3::new(0.0, 0.0, 0.0, 0.0, -sf, -cf, 0.0, cf, -sf);
    let dry = Matrix3::new(-st, 0.0, ct, 0.0, 0.0, 0.0, -ct, 0.0, -st);
    let drz = Matrix3::new(-sp, -cp, 0.0, cp, -sp, 0.0, 0.0, 0.0, 0.0);
    [rz * ry * drx, rz * dry * rx, drz * ry * rx]
}

/// ∂T/∂φ and ∂T/∂θ of the Euler-rate matrix T(φ, θ) ([`euler_rate_matrix`]).
pub fn euler_rate_partials(euler: &Vector3<f64>) -> [Matrix3<f64>; 2] {
    let (sf, cf) = euler.x.sin_cos();
    let (st, ct) = euler.y.sin_cos();
    let tt = st / ct;
    let c2 = ct * ct;
    [
        Matrix3::new(
            0.0,
            cf * tt,
            -sf * tt,
            0.0,
            -sf,
            -cf,
            0.0,
            cf / ct,
            -sf / ct,
        ),
        Matrix3::new(
            0.0,
            sf / c2,
            cf / c2,
            0.0,
            0.0,
            0.0,
            0.0,
            sf * st / c2,
            cf * st / c2,
        ),
    ]
}

/// ∂d/∂v of the drag law d at velocity v.
pub fn drag_jacobian(law: DragLaw, kd: &Vector3<f64>, v: &Vector3<f64>) -> Matrix3<f64> {
    match law {
        DragLaw::None => Matrix3::zeros(),
        DragLaw::Linear => -Matrix3::from_diagonal(kd),
        DragLaw::Quadratic => {
            let s = v.norm();
            if s == 0.0 {
                Matrix3::zeros()
            } else {
                -(Matrix3::from_diagonal(kd) * s + kd.component_mul(v) * v.transpose() / s)
            }
        }
        DragLaw::QuadraticPerAxis => -Matrix3::from_diagonal(&(2.0 * kd.component_mul(&v.abs()))),
    }
}

/// The production state of a linearisation state (attitude both ways, PID states).
pub(super) fn production_state<const R: usize>(x: &[f64], w: &SVector<f64, R>) -> State<R> {
    let v3 = |k: usize| Vector3::new(x[k], x[k + 1], x[k + 2]);
    let euler = v3(6);
    let mut s = State::at_rest(euler, w.map(signed_sqrt));
    s.position = v3(0);
    s.velocity = v3(3);
    s.body_rates = v3(9);
    if x.len() >= 15 {
        s.integral = v3(12);
    }
    if x.len() >= 18 {
        s.filter = v3(15);
    }
    s
}

impl<const R: usize> LinearModel<R> {
    /// The model of `spec` about its trim (rotor count R must be the frame's).
    pub fn new(spec: &LinSpec) -> Result<Self> {
        if spec.frame.rotor_count() != R {
            return Err(Error::invalid(
                "frame",
                spec.frame,
                format!("has {} rotors, not {R}", spec.frame.rotor_count()),
            ));
        }
        if spec.params.tau_m != 0.0 {
            return Err(Error::invalid(
                "tau_m",
                spec.params.tau_m,
                "the linearisation models instantaneous motors only: set tau_m = 0",
            ));
        }
        if spec.controller.timing != Timing::Continuous {
            return Err(Error::invalid(
                "timing",
                spec.controller.timing,
                "the linearisation needs the continuous-time controller",
            ));
        }
        let params = spec.params;
        let geometry = spec.frame.geometry::<R>(params.arm_length)?;
        let mixer = Mixer::new(&geometry, &params)?;
        let plant = Plant::new(params, &geometry, spec.model);
        let controller = Controller::new(&params, spec.controller)?;
        let (euler, velocity, u1, iterations) = match spec.trim {
            TrimKind::Hover => (Vector3::zeros(), Vector3::zeros(), params.weight(), 0),
            TrimKind::Forward { speed, heading } => {
                ensure_non_negative("trim speed", speed)?;
                ensure_finite("trim heading", heading)?;
                forward_trim(&plant, &mixer, speed, heading)?
            }
        };
        let w0 = mixer.matrix() * Vector4::new(u1, 0.0, 0.0, 0.0);
        if let Some(i) = w0.iter().position(|w| *w <= 0.0) {
            return Err(Error::invalid(
                "trim",
                spec.trim,
                format!(
                    "rotor {} stops at the trim (Ω² = {:e}): ∂Ω/∂Ω² is unbounded",
                    i + 1,
                    w0[i]
                ),
            ));
        }
        let mix = mixer.mix(&Vector4::new(u1, 0.0, 0.0, 0.0), spec.model.limits);
        if mix.saturated {
            return Err(Error::invalid(
                "trim",
                spec.trim,
                format!(
                    "a motor limit is active at the trim (clipped by {:e} rad²/s²): the model is not differentiable there",
                    mix.clipped
                ),
            ));
        }
        let collective = CollectiveTrim {
            u1,
            vertical: u1 * euler.x.cos() * euler.y.cos(),
            z_ref: 0.0,
        };
        let closed = ClosedLoop::new(plant.clone(), mixer.clone(), controller, euler, collective);
        let mut x0 = SVector::<f64, N>::zeros();
        x0.fixed_rows_mut::<3>(3).copy_from(&velocity);
        x0.fixed_rows_mut::<3>(6).copy_from(&euler);
        let speeds = w0.map(signed_sqrt);
        let mut lm = LinearModel {
            spin: geometry.spin_signs(),
            trim: TrimPoint {
                kind: spec.trim.to_string(),
                euler: euler.into(),
                velocity: velocity.into(),
                u1,
                rotor_speeds_squared: w0.iter().copied().collect(),
                rotor_speeds: speeds.iter().copied().collect(),
                omega_r: plant.omega_r(&speeds),
                residual: 0.0,
                iterations,
            },
            plant,
            mixer,
            closed,
            x0,
            w0,
        };
        let f = lm.open_rhs(&x0, &w0);
        lm.trim.residual = f.rows(3, N - 3).norm();
        if !lm.trim.residual.is_finite() {
            return Err(Error::invalid(
                "trim",
                spec.trim,
                "the derivative at the trim is not finite",
            ));
        }
        Ok(lm)
    }

    /// The trim.
    pub fn trim(&self) -> &TrimPoint {
        &self.trim
    }

    /// The trim state (position at the origin).
    pub fn trim_state(&self) -> SVector<f64, N> {
        self.x0
    }

    /// Ω² at the trim.
    pub fn trim_inputs(&self) -> SVector<f64, R> {
        self.w0
    }

    /// The mixer.
    pub fn mixer(&self) -> &Mixer<R> {
        &self.mixer
    }

    /// The plant.
    pub fn plant(&self) -> &Plant<R> {
        &self.plant
    }

    /// The number of closed-loop states: 15, or 18 with derivative on error.
    pub fn closed_len(&self) -> usize {
        match self.closed.controller().options().derivative {
            DerivativeMode::Measurement => N + 3,
            DerivativeMode::Error => N + 6,
        }
    }

    /// The closed-loop trim state (PID states zero: the trim needs no moment).
    pub fn closed_trim_state(&self) -> DVector<f64> {
        let mut x = DVector::zeros(self.closed_len());
        x.rows_mut(0, N).copy_from(&self.x0);
        x
    }

    /// The set-point at the trim (the trim attitude).
    pub fn trim_setpoint(&self) -> Vector3<f64> {
        Vector3::new(self.x0[6], self.x0[7], self.x0[8])
    }

    /// The production open-loop right-hand side at Euler-angle state `x` and squared
    /// speeds `w`: [`Plant::rigid_body`] (quaternion set from η for the reference
    /// model), with η̇ = T(η) ω ([`euler_rate_matrix`]) for the reference model.
    pub fn open_rhs(&self, x: &SVector<f64, N>, w: &SVector<f64, R>) -> SVector<f64, N> {
        let s = production_state(x.as_slice(), w);
        let d = self
            .plant
            .rigid_body(&s, &s.rotor_speeds, &SVector::zeros());
        self.pack(&s, &d)
    }

    fn pack(&self, s: &State<R>, d: &State<R>) -> SVector<f64, N> {
        let eta_dot = match self.plant.options().model {
            Model::Paper => d.euler,
            Model::Reference => euler_rate_matrix(&s.euler) * s.body_rates,
        };
        let mut f = SVector::<f64, N>::zeros();
        f.fixed_rows_mut::<3>(0).copy_from(&d.position);
        f.fixed_rows_mut::<3>(3).copy_from(&d.velocity);
        f.fixed_rows_mut::<3>(6).copy_from(&eta_dot);
        f.fixed_rows_mut::<3>(9).copy_from(&d.body_rates);
        f
    }

    /// The production closed-loop right-hand side ([`ClosedLoop`]'s derivative) at the
    /// closed-loop state `x` and attitude set-point `setpoint`.
    pub fn closed_rhs(&self, x: &DVector<f64>, setpoint: &Vector3<f64>) -> DVector<f64> {
        let mut cl = self.closed.clone();
        cl.set_setpoint(*setpoint);
        let s = production_state(x.as_slice(), &self.w0);
        let d = cl.derivative(0.0, &s);
        let mut f = DVector::zeros(self.closed_len());
        f.rows_mut(0, N).copy_from(&self.pack(&s, &d));
        f.rows_mut(N, 3).copy_from(&d.integral);
        if self.closed_len() > N + 3 {
            f.rows_mut(N + 3, 3).copy_from(&d.filter);
        }
        f
    }

    /// ∂Ω_r/∂w_i = s_i / (2 |Ω_i|) at squared speeds `w`.
    pub fn omega_r_gradient(&self, w: &SVector<f64, R>) -> SVector<f64, R> {
        SVector::from_fn(|i, _| self.spin[i] / (2.0 * signed_sqrt(w[i]).abs()))
    }

    /// Analytic A = ∂f/∂x (12 × 12) and B_w = ∂f/∂w (12 × R) at any state `x` and
    /// squared speeds `w` (every w_i ≠ 0).
    pub fn open_jacobians(
        &self,
        x: &SVector<f64, N>,
        w: &SVector<f64, R>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, R>) {
        let p = self.plant.params();
        let o = self.plant.options();
        let reference = o.model == Model::Reference;
        let m = p.mass;
        let kd = Vector3::from(p.drag);
        let v = Vector3::new(x[3], x[4], x[5]);
        let eta = Vector3::new(x[6], x[7], x[8]);
        let om = Vector3::new(x[9], x[10], x[11]);
        let b = self.mixer.effectiveness();
        let u = b * w;
        let u1 = u[0];
        let rot = rotation_from_euler(&eta);
        let dr = rotation_partials(&eta);
        let speeds = w.map(signed_sqrt);
        let omega_r = self.spin.dot(&speeds);
        let grad_r = self.omega_r_gradient(w);
        let mut a = SMatrix::<f64, N, N>::zeros();
        let mut bw = SMatrix::<f64, N, R>::zeros();
        // ṙ = v
        a.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&Matrix3::identity());
        // v̇ = (u1/m) R e_z + F/m − g e_z
        let (df_dv, df_deta) = if reference {
            let vb = rot.transpose() * v;
            let db = drag_jacobian(o.drag, &kd, &vb);
            let fb = o.drag.force(&kd, &vb);
            let dv = rot * db * rot.transpose();
            let de = dr.map(|dk| dk * fb + rot * db * (dk.transpose() * v));
            (dv, de)
        } else {
            (drag_jacobian(o.drag, &kd, &v), [Vector3::zeros(); 3])
        };
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&(df_dv / m));
        for k in 0..3 {
            let col = dr[k].column(2) * (u1 / m) + df_deta[k] / m;
            a.fixed_view_mut::<3, 1>(3, 6 + k).copy_from(&col);
        }
        let thrust_dir = rot.column(2) / m;
        for i in 0..R {
            bw.fixed_view_mut::<3, 1>(3, i)
                .copy_from(&(thrust_dir * b[(0, i)]));
        }
        // η̇
        if reference || o.exact_euler_rates {
            let t = euler_rate_matrix(&eta);
            let dt = euler_rate_partials(&eta);
            a.fixed_view_mut::<3, 3>(6, 9).copy_from(&t);
            a.fixed_view_mut::<3, 1>(6, 6).copy_from(&(dt[0] * om));
            a.fixed_view_mut::<3, 1>(6, 7).copy_from(&(dt[1] * om));
        } else {
            a.fixed_view_mut::<3, 3>(6, 9)
                .copy_from(&Matrix3::identity());
        }
        // J ω̇ = M − ω × Jω − g_G J_r Ω_r (q, −p, 0) − c9 J_r Ω_r e_z
        let j = Matrix3::from_diagonal(&Vector3::from(p.inertia));
        let mut dm_dw = SMatrix::<f64, 3, R>::from_fn(|r, c| b[(r + 1, c)]);
        let mut dm_dom = skew(&(j * om)) - skew(&om) * j;
        if o.gyroscopic {
            dm_dom -= p.jr * omega_r * Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            let g = Vector3::new(om.y, -om.x, 0.0) * p.jr;
            dm_dw -= g * grad_r.transpose();
        }
        if o.c9 {
            for i in 0..R {
                dm_dw[(2, i)] -= p.jr * grad_r[i];
            }
        }
        for r in 0..3 {
            let inv = 1.0 / p.inertia[r];
            for c in 0..3 {
                a[(9 + r, 9 + c)] = dm_dom[(r, c)] * inv;
            }
            for c in 0..R {
                bw[(9 + r, c)] = dm_dw[(r, c)] * inv;
            }
        }
        (a, bw)
    }

    /// The command u = (u1..u4) at the closed-loop state `x` and set-point, with
    /// ∂u/∂x (4 × n) and ∂u/∂setpoint (4 × 3).
    pub fn command_jacobians(
        &self,
        x: &DVector<f64>,
        setpoint: &Vector3<f64>,
    ) -> (Vector4<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = self.closed_len();
        let params = self.plant.params();
        let ctrl = self.closed.controller().options();
        let trim = self.closed.trim();
        let mut du = DMatrix::zeros(4, n);
        let mut dsp = DMatrix::zeros(4, 3);
        let mut u = Vector4::zeros();
        let eta = Vector3::new(x[6], x[7], x[8]);
        match ctrl.collective {
            Collective::Constant => u[0] = trim.u1,
            Collective::AltitudeHold { kp, kd } => {
                let raw = eta.x.cos() * eta.y.cos();
                let tilt = raw.max(MIN_TILT_COS);
                let num = trim.vertical + params.mass * (kp * (trim.z_ref - x[2]) - kd * x[5]);
                u[0] = num / tilt;
                du[(0, 2)] = -params.mass * kp / tilt;
                du[(0, 5)] = -params.mass * kd / tilt;
                if raw > MIN_TILT_COS {
                    du[(0, 6)] = num * eta.x.sin() * eta.y.cos() / (tilt * tilt);
                    du[(0, 7)] = num * eta.x.cos() * eta.y.sin() / (tilt * tilt);
                }
            }
        }
        for k in 0..3 {
            let g = params.gains.axis(k);
            let e = setpoint[k] - eta[k];
            let row = k + 1;
            u[row] = g.kp * e + g.ki * x[N + k];
            du[(row, 6 + k)] = -g.kp;
            dsp[(row, k)] = g.kp;
            du[(row, N + k)] = g.ki;
            match ctrl.derivative {
                DerivativeMode::Measurement => {
                    u[row] -= g.kd * x[9 + k];
                    du[(row, 9 + k)] = -g.kd;
                }
                DerivativeMode::Error => {
                    let nf = ctrl.filter_n;
                    u[row] += g.kd * nf * (e - x[N + 3 + k]);
                    du[(row, 6 + k)] -= g.kd * nf;
                    dsp[(row, k)] += g.kd * nf;
                    du[(row, N + 3 + k)] = -g.kd * nf;
                }
            }
        }
        (u, du, dsp)
    }

    /// Analytic closed-loop A (n × n) and B (n × 3, set-point inputs) at the
    /// closed-loop state `x` and set-point (motor limits inactive).
    pub fn closed_jacobians(
        &self,
        x: &DVector<f64>,
        setpoint: &Vector3<f64>,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.closed_len();
        let (u, du, dsp) = self.command_jacobians(x, setpoint);
        let w = self.mixer.matrix() * u;
        let xo = SVector::<f64, N>::from_fn(|i, _| x[i]);
        let (a, bw) = self.open_jacobians(&xo, &w);
        let g = DMatrix::from_fn(N, 4, |i, j| (bw * self.mixer.matrix())[(i, j)]);
        let mut acl = DMatrix::zeros(n, n);
        let mut bcl = DMatrix::zeros(n, 3);
        acl.view_mut((0, 0), (N, N)).copy_from(&a);
        let top = &g * &du;
        let mut view = acl.view_mut((0, 0), (N, n));
        view += &top;
        bcl.view_mut((0, 0), (N, 3)).copy_from(&(&g * &dsp));
        for k in 0..3 {
            // İ = η_ref − η
            acl[(N + k, 6 + k)] = -1.0;
            bcl[(N + k, k)] = 1.0;
            if n > N + 3 {
                let nf = self.closed.controller().options().filter_n;
                acl[(N + 3 + k, 6 + k)] = -nf;
                acl[(N + 3 + k, N + 3 + k)] = -nf;
                bcl[(N + 3 + k, k)] = nf;
            }
        }
        (acl, bcl)
    }

    /// The state names of the open or closed loop.
    pub fn state_names(&self, closed_loop: bool) -> Vec<String> {
        let mut names: Vec<String> = STATE_NAMES.iter().map(|s| s.to_string()).collect();
        if closed_loop {
            names.extend((0..3).map(|k| component_name("integral", k)));
            if self.closed_len() > N + 3 {
                names.extend((0..3).map(|k| component_name("filter", k)));
            }
        }
        names
    }

    /// The linear model at the trim.
    pub fn linearise(&self, spec: &LinSpec) -> Result<Linearisation> {
        let states = self.state_names(spec.closed_loop);
        let (a, b, inputs, omega_c, omega_d) = if spec.closed_loop {
            let x = self.closed_trim_state();
            let sp = self.trim_setpoint();
            let (a, b) = self.closed_jacobians(&x, &sp);
            let (_, du, dsp) = self.command_jacobians(&x, &sp);
            let gm = self.omega_r_gradient(&self.w0).transpose() * self.mixer.matrix();
            let gm = DMatrix::from_row_slice(1, 4, gm.as_slice());
            let inputs = ["euler_ref.roll", "euler_ref.pitch", "euler_ref.yaw"];
            (a, b, inputs.map(String::from).to_vec(), &gm * du, &gm * dsp)
        } else {
            let (a, bw) = self.open_jacobians(&self.x0, &self.w0);
            let grad = self.omega_r_gradient(&self.w0);
            let a = DMatrix::from_fn(N, N, |i, j| a[(i, j)]);
            match spec.inputs {
                InputKind::RotorSquared => (
                    a,
                    DMatrix::from_fn(N, R, |i, j| bw[(i, j)]),
                    (1..=R).map(|i| format!("w{i}")).collect(),
                    DMatrix::zeros(1, N),
                    DMatrix::from_fn(1, R, |_, j| grad[j]),
                ),
                InputKind::Wrench => {
                    let bu = bw * self.mixer.matrix();
                    let gu = grad.transpose() * self.mixer.matrix();
                    (
                        a,
                        DMatrix::from_fn(N, 4, |i, j| bu[(i, j)]),
                        (1..=4).map(|i| format!("u{i}")).collect(),
                        DMatrix::zeros(1, N),
                        DMatrix::from_fn(1, 4, |_, j| gu[j]),
                    )
                }
            }
        };
        let n = states.len();
        let m = inputs.len();
        let mut c = DMatrix::zeros(spec.outputs.len(), n);
        let mut d = DMatrix::zeros(spec.outputs.len(), m);
        for (row, name) in spec.outputs.iter().enumerate() {
            if name == "omega_r" {
                c.row_mut(row).copy_from(&omega_c.row(0));
                d.row_mut(row).copy_from(&omega_d.row(0));
            } else if let Some(k) = states.iter().position(|s| s == name) {
                c[(row, k)] = 1.0;
            } else {
                return Err(Error::UnknownName {
                    kind: "output",
                    value: name.clone(),
                    expected: format!("omega_r, {}", states.join(", ")),
                });
            }
        }
        Ok(Linearisation {
            frame: spec.frame,
            model: spec.model.model,
            closed_loop: spec.closed_loop,
            trim: self.trim.clone(),
            states,
            inputs,
            outputs: spec.outputs.clone(),
            a,
            b,
            c,
            d,
        })
    }
}
