//! `quadspec.Batch`: many quadrotors of one closed loop stepped by the library's step
//! kernel ([`FastQuad`]), their states held in one numpy array that Python reads and
//! writes in place.
//!
//! # Layout
//! The state is a C-contiguous float64 array of shape (n, [`COLUMNS`].len()), one row
//! per vehicle in the kernel's own order and units ([`quadspec::kernel::Quad`]:
//! position, velocity, Euler angles in rad, quaternion, body rates, rotor speeds,
//! energy, the PID integrals and filter states, the held command). `Batch.state` is
//! that array itself: nothing is copied per step, and a write into it is the state the
//! next step starts from. A step reads each row into the kernel's working registers,
//! takes one RK4 step and a controller sample ([`FastQuad::step_and_sample`]) and
//! writes the row back.
//!
//! The library's SIMD batch ([`quadspec::kernel::Batch`]) keeps its vehicles in blocks
//! of four lanes (a structure of arrays per block) that it does not expose, so a numpy
//! view of shape (n, state_len) over it is not possible; this type steps each vehicle
//! with the single-vehicle path of the same kernel instead, which the kernel documents
//! as bit-identical to its batch, and spreads the rows over the rayon thread pool.

use crate::{SimSettings, py_err};
use numpy::{PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quadspec::error::Error;
use quadspec::integrate::Integrator;
use quadspec::kernel::{FastQuad, Quad};
use quadspec::run::check_state;
use rayon::prelude::*;

/// The columns of a row, in order (units in the names).
pub const COLUMNS: [&str; 31] = [
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "roll_rad",
    "pitch_rad",
    "yaw_rad",
    "qw",
    "qx",
    "qy",
    "qz",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "omega_1_rad_s",
    "omega_2_rad_s",
    "omega_3_rad_s",
    "omega_4_rad_s",
    "energy_j",
    "integral_roll_rad_s",
    "integral_pitch_rad_s",
    "integral_yaw_rad_s",
    "filter_roll_rad",
    "filter_pitch_rad",
    "filter_yaw_rad",
    "held_u1_n",
    "held_u2_nm",
    "held_u3_nm",
    "held_u4_nm",
];

const WIDTH: usize = COLUMNS.len();

/// Rows per rayon task: about 40 µs of RK4 steps, large against the cost of a task.
const ROWS_PER_TASK: usize = 64;

fn load(row: &[f64]) -> Quad<f64> {
    let a3 = |k: usize| [row[k], row[k + 1], row[k + 2]];
    let a4 = |k: usize| [row[k], row[k + 1], row[k + 2], row[k + 3]];
    Quad {
        position: a3(0),
        velocity: a3(3),
        euler: a3(6),
        quaternion: a4(9),
        body_rates: a3(13),
        rotor_speeds: a4(16),
        energy: row[20],
        integral: a3(21),
        filter: a3(24),
        held: a4(27),
    }
}

fn store(q: &Quad<f64>, row: &mut [f64]) {
    let parts: [&[f64]; 10] = [
        &q.position,
        &q.velocity,
        &q.euler,
        &q.quaternion,
        &q.body_rates,
        &q.rotor_speeds,
        std::slice::from_ref(&q.energy),
        &q.integral,
        &q.filter,
        &q.held,
    ];
    let mut k = 0;
    for p in parts {
        row[k..k + p.len()].copy_from_slice(p);
        k += p.len();
    }
}

/// n quadrotors of one closed loop (same parameters, options and set-point), each with
/// its own state; see the module docs.
#[pyclass(module = "quadspec._quadspec")]
pub struct Batch {
    kernel: FastQuad,
    dt: f64,
    steps: u64,
    state: Py<PyArray2<f64>>,
}

/// Steps `rows` (whole rows of [`WIDTH`]) `k` times by `dt` from step `first`; the
/// first vehicle to leave the envelope stops it with [`Error::Diverged`] naming it.
fn step_rows(
    kernel: &FastQuad,
    rows: &mut [f64],
    dt: f64,
    first: u64,
    k: u64,
) -> quadspec::Result<()> {
    rows.par_chunks_mut(WIDTH * ROWS_PER_TASK)
        .enumerate()
        .try_for_each(|(task, chunk)| {
            for (j, row) in chunk.chunks_exact_mut(WIDTH).enumerate() {
                let mut q = load(row);
                for i in 1..=k {
                    kernel.step_and_sample(&mut q, dt);
                    let t = (first + i) as f64 * dt;
                    check_state(t, &kernel.store(&q)).map_err(|e| match e {
                        Error::Diverged {
                            time,
                            component,
                            value,
                        } => Error::Diverged {
                            time,
                            component: format!("vehicle {}: {component}", task * ROWS_PER_TASK + j),
                            value,
                        },
                        other => other,
                    })?;
                }
                store(&q, row);
            }
            Ok(())
        })
}

#[pymethods]
impl Batch {
    /// `n` vehicles of the closed loop `settings`, all at its initial state, sampled
    /// once as a run is at t = 0.
    #[new]
    fn new(py: Python<'_>, n: usize, settings: &SimSettings) -> PyResult<Self> {
        let cfg = &settings.0;
        let bad = |why: String| PyValueError::new_err(why);
        if cfg.rotor_count() != 4 {
            return Err(bad(format!(
                "Batch steps quadrotors only (the kernel's size); the frame {} has {} rotors",
                cfg.frame_name(),
                cfg.rotor_count()
            )));
        }
        if cfg.integrator != Integrator::Rk4 {
            return Err(bad(format!(
                "Batch steps with rk4 only (the kernel's integrator), not {}",
                cfg.integrator.name()
            )));
        }
        let grid = cfg.grid().map_err(|e| py_err(py, e))?;
        match cfg.stride(&grid).map_err(|e| py_err(py, e))? {
            None | Some(1) => {}
            Some(k) => {
                return Err(bad(format!(
                    "Batch samples the controller after every step: give timing = 1/dt or continuous, not a period of {k} steps"
                )));
            }
        }
        let (sys, x0) = quadspec::scenario::build::<4>(cfg).map_err(|e| py_err(py, e))?;
        let kernel = FastQuad::new(&sys);
        let mut q = kernel.load(&x0);
        kernel.sample(&mut q);
        let mut row = [0.0; WIDTH];
        store(&q, &mut row);
        let rows: Vec<f64> = std::iter::repeat_n(row, n).flatten().collect();
        let state = numpy::PyArray1::from_vec(py, rows).reshape([n, WIDTH])?;
        Ok(Batch {
            kernel,
            dt: cfg.dt,
            steps: 0,
            state: state.unbind(),
        })
    }

    /// `k` steps of dt for every vehicle, each an RK4 step and a controller sample,
    /// without the GIL; a vehicle that leaves the envelope raises `DivergenceError`
    /// (the rows stepped before it keep their new states).
    #[pyo3(signature = (k=1))]
    fn step(&mut self, py: Python<'_>, k: u64) -> PyResult<()> {
        let array = self.state.bind(py);
        let mut view = array.try_readwrite()?;
        let rows = view.as_slice_mut()?;
        let (kernel, dt, first) = (&self.kernel, self.dt, self.steps);
        py.detach(|| step_rows(kernel, rows, dt, first, k))
            .map_err(|e| py_err(py, e))?;
        self.steps += k;
        Ok(())
    }

    /// The state of every vehicle, shape (n, len(columns)): the array the steps update
    /// in place (not a copy).
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.state.bind(py).clone()
    }

    /// The names of the state's columns (units in the names).
    #[getter]
    fn columns(&self) -> Vec<&'static str> {
        COLUMNS.to_vec()
    }

    /// Time after the steps taken, s.
    #[getter]
    fn t(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// The step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of vehicles.
    fn __len__(&self, py: Python<'_>) -> usize {
        self.state.bind(py).shape()[0]
    }
}
