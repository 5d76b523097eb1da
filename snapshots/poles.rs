//! Hover pole tables and ranks, one snapshot per frame and model (open loop with the
//! wrench inputs u1..u4, closed loop with the set-points), and plus against cross per
//! model with the first-order Ω_r sensitivities. Fixed precision: 6 decimals for poles,
//! 4 significant digits for the smallest accepted singular value.

use quadspec::dynamics::Model;
use quadspec::frame::Frame;
use quadspec::linearise::{compare_frames, hover_pole_table, omega_r_sensitivity};

#[test]
fn hover_pole_tables() {
    for frame in Frame::QUADS {
        for model in Model::ALL {
            let mut text = String::new();
            for closed in [false, true] {
                let t = hover_pole_table(frame, model, closed).unwrap();
                text.push_str(&t.render());
                text.push('\n');
            }
            crate::settings().bind(|| {
                insta::assert_snapshot!(format!("poles_{}_{}", frame.name(), model.name()), text);
            });
        }
    }
}

#[test]
fn plus_against_cross() {
    for model in Model::ALL {
        let mut text = String::new();
        for closed in [false, true] {
            let c = compare_frames(model, closed).unwrap();
            text.push_str(&format!(
                "{} loop, {} model, hover (Δ = cross − plus)\n",
                if closed { "closed" } else { "open" },
                model.name()
            ));
            text.push_str(&c.render());
            text.push('\n');
            if closed {
                text.push_str(&c.render_markdown());
                text.push('\n');
            }
        }
        for frame in Frame::QUADS {
            let s = omega_r_sensitivity(frame).unwrap();
            // exact zeros print as 0 (round-off of B⁺ is ~1e−13 rad/s per N·m)
            let f = |v: f64| crate::fixed(v, s[2].abs());
            text.push_str(&format!(
                "{}: ∂Ω_r/∂(u2, u3, u4) = ({}, {}, {}) rad/s per N·m\n",
                frame.name(),
                f(s[0]),
                f(s[1]),
                f(s[2])
            ));
        }
        crate::settings().bind(|| {
            insta::assert_snapshot!(format!("poles_plus_vs_cross_{}", model.name()), text);
        });
    }
}

/// The CLI prints the library's pole table (not a snapshot: the CLI also prints
/// measured residuals, which depend on the last bits), and bad input exits with 2.
#[test]
fn cli_linearise_prints_the_table_and_rejects_bad_input() {
    let bin = env!("CARGO_BIN_EXE_quadspec");
    let out = std::process::Command::new(bin)
        .args(["linearise", "--frame", "cross", "--closed-loop"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let table = hover_pole_table(Frame::Cross, Model::Paper, true)
        .unwrap()
        .render();
    assert!(text.contains(&table), "{text}");
    assert!(text.contains("euler_ref.roll") && text.contains("body_rates.p"));
    for bad in [
        &["linearise", "--frame", "tri"][..],
        &["linearise", "--trim", "forward:-3"],
        &["linearise", "--model", "exact"],
        &["linearise", "--outputs", "altitude"],
        &["linearise", "--trim", "forward:500"],
    ] {
        let out = std::process::Command::new(bin).args(bad).output().unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "{bad:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{bad:?}: {err}");
    }
    let dir = std::env::temp_dir().join(format!("quadspec-lin-{}", std::process::id()));
    let out = std::process::Command::new(bin)
        .args(["linearise", "--json", "--csv-dir"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["a"].as_array().map(|r| r.len()), Some(12));
    assert_eq!(json["table"]["controllability"]["rank"], 12);
    let a = std::fs::read_to_string(dir.join("A.csv")).unwrap();
    assert!(a.starts_with("row,position.x,") && a.lines().count() == 13);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The hover pole table of docs/model.md (between its marker comments) is the one the
/// linearisation produces now.
#[test]
fn docs_pole_table_matches_the_linearisation() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/model.md"))
        .expect("docs/model.md readable");
    let (start, end) = ("<!-- hover-poles:start -->", "<!-- hover-poles:end -->");
    let a = readme
        .find(start)
        .expect("docs/model.md has the start marker")
        + start.len();
    let b = readme.find(end).expect("docs/model.md has the end marker");
    let fresh = quadspec::linearise::compare_frames(quadspec::dynamics::Model::Paper, true)
        .expect("linearises")
        .render_markdown();
    assert!(
        readme[a..b].trim() == fresh.trim(),
        "docs/model.md's hover pole table differs; replace the block between the markers with:\n{fresh}"
    );
}
