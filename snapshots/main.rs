//! The snapshot suite: readable fixed-precision renderings of the model's matrices and
//! tables, one named snapshot per case, stored in the top-level `snapshots/` folder.
//! Review a change with `cargo insta review` (or `INSTA_UPDATE=always cargo test
//! --test snapshots` and `git diff snapshots/`).

mod audit;
mod document;
mod mixers;
mod plot;
mod poles;

/// insta settings shared by every snapshot: files under `snapshots/`, named by the
/// snapshot name alone.
pub fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s.set_omit_expression(true);
    s
}

/// Renders a matrix with row labels, column labels and fixed precision.
pub fn matrix_table<const R: usize, const C: usize>(
    m: &nalgebra::SMatrix<f64, R, C>,
    rows: &[String],
    cols: &[String],
) -> String {
    let mut out = format!("{:>14}", "");
    for c in cols {
        out.push_str(&format!(" {c:>13}"));
    }
    out.push('\n');
    for (i, r) in rows.iter().enumerate() {
        out.push_str(&format!("{r:>14}"));
        for j in 0..C {
            out.push_str(&format!(" {:>13}", fixed(m[(i, j)], m.amax())));
        }
        out.push('\n');
    }
    out
}

/// `v` in scientific notation with 6 decimals; 0 when below 1e−9 of `scale`
/// (round-off of an exact zero), so that snapshots do not depend on the last bit.
pub fn fixed(v: f64, scale: f64) -> String {
    if v.abs() <= 1e-9 * scale {
        "0".to_string()
    } else {
        format!("{v:.6e}")
    }
}
