//! The `audit` command: outputs, determinism, the model facts its verdicts rest on.
//!
//! These tests run the quick configuration ([`AuditConfig::quick`]: 2-s scenarios,
//! three-point sweeps) so that they stay affordable in the dev profile; the full
//! paper configuration, whose summary table is in the README, runs once in the
//! snapshot suite (snapshots/audit.rs), which checks the README against it.

use quadspec::audit::{
    AuditConfig, AuditReport, ClaimVerdict, OMEGA_R_ABSENT_FRACTION, render_json, run_audit,
    write_outputs,
};
use quadspec::error::Error;
use quadspec::plot::svg_texts;
use std::path::PathBuf;
use std::sync::OnceLock;

fn quick() -> &'static AuditReport {
    static REPORT: OnceLock<AuditReport> = OnceLock::new();
    REPORT.get_or_init(|| run_audit(&AuditConfig::quick(), &|_, _| {}).expect("quick audit runs"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadspec-audit-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn writes_markdown_json_and_figures_with_text_labels() {
    let r = quick();
    let dir = scratch("outputs");
    let written = write_outputs(r, &dir).expect("outputs written");
    assert!(dir.join("audit.md").is_file() && dir.join("audit.json").is_file());
    let svgs: Vec<&PathBuf> = written
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    // 3 manoeuvres × 2 frames, Ω_r of 3 manoeuvres, power of hover + 3 manoeuvres.
    assert!(svgs.len() >= 13, "{} figures", svgs.len());
    for name in [
        "roll45_plus.svg",
        "pitch45_cross.svg",
        "yaw45_plus.svg",
        "omega_r_roll45.svg",
        "power_hover.svg",
    ] {
        assert!(dir.join("figures").join(name).is_file(), "{name} missing");
    }
    for path in svgs {
        let svg = std::fs::read_to_string(path).expect("svg readable");
        let texts = svg_texts(&svg);
        let has = |needle: &str| texts.iter().any(|t| t.contains(needle));
        assert!(has("time t (s)"), "{}: no x-axis label", path.display());
        assert!(
            has("(deg)") || has("(rad/s)") || has("(W)"),
            "{}: no y-axis unit",
            path.display()
        );
        assert!(
            has("model"),
            "{}: title does not name the model",
            path.display()
        );
        assert!(has("plus") || has("cross"), "{}: no frame", path.display());
        // A legend entry: a series label such as "roll φ", "plus frame", "plus Ω_r".
        assert!(
            has("set-point") || has("plus frame") || has("plus Ω_r"),
            "{}: no legend: {texts:?}",
            path.display()
        );
    }
    let md = std::fs::read_to_string(dir.join("audit.md")).expect("md");
    for c in ["C1", "C2", "C3", "C4", "C5", "C6", "C7"] {
        assert!(md.contains(&format!("### {c}:")), "no section for {c}");
    }
    assert!(md.contains("## Misprints") && md.contains("## Dimensional analysis"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn json_has_claims_and_misprints_with_verdicts() {
    let json: serde_json::Value =
        serde_json::from_str(&render_json(quick()).expect("json")).expect("valid json");
    let claims = json["claims"].as_array().expect("claims");
    let ids: Vec<&str> = claims.iter().filter_map(|c| c["id"].as_str()).collect();
    assert_eq!(ids, ["C1", "C2", "C3", "C4", "C5", "C6", "C7"]);
    for c in claims {
        assert!(c["verdict"].is_string() && c["conditions"].is_string());
        assert_eq!(c["combinations"].as_array().map(Vec::len), Some(64));
        let nums = c["baseline"]["numbers"].as_array().expect("numbers");
        assert!(!nums.is_empty());
        for n in nums {
            assert!(n["value"].as_f64().is_some_and(f64::is_finite), "{n}");
        }
    }
    let mis = json["misprints"].as_array().expect("misprints");
    assert!(mis.len() >= 15);
    assert_eq!(mis[0]["id"], "E1");
    assert!(mis.iter().all(|m| m["verdict"].is_string()));
    assert!(
        json["hover_power"]["fixes"]
            .as_array()
            .is_some_and(|f| f.len() == 3)
    );
    assert!(
        json["sensitivity"]
            .as_array()
            .is_some_and(|s| !s.is_empty())
    );
}

/// rayon's thread count must not change a single byte of the report.
#[test]
fn report_does_not_depend_on_thread_count() {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let r1 = one
        .install(|| run_audit(&AuditConfig::quick(), &|_, _| {}))
        .expect("audit");
    let j1 = render_json(&r1).expect("json");
    let jn = render_json(quick()).expect("json");
    assert!(
        j1 == jn,
        "the report differs between 1 thread and the default pool"
    );
}

/// The model facts the verdicts rest on, checked on the audit's own runs: the cross
/// frame's Ω_r stays at its trim value (zero) for pure roll and pitch in every
/// combination, and C4 fails everywhere (the hover power does not depend on the
/// controller or the model).
#[test]
fn cross_frame_has_no_residual_speed_for_pure_roll_and_pitch() {
    let r = quick();
    let c2 = r.claims.iter().find(|c| c.id == "C2").expect("C2");
    let omega_h = r.hover_power.frames[1].omega_h;
    for (k, o) in c2.combinations.iter().enumerate() {
        let cross = o
            .numbers
            .iter()
            .find(|n| n.name == "cross: largest |Ω_r|")
            .expect("cross Ω_r number");
        assert!(
            cross.value <= OMEGA_R_ABSENT_FRACTION * omega_h,
            "combination {}: cross Ω_r {}",
            k + 1,
            cross.value
        );
    }
    let c4 = r.claims.iter().find(|c| c.id == "C4").expect("C4");
    assert_eq!(c4.verdict, ClaimVerdict::DoesNotHold);
}

#[test]
fn bad_audit_settings_are_typed_errors() {
    let cfg = AuditConfig {
        duration: -1.0,
        ..AuditConfig::quick()
    };
    match run_audit(&cfg, &|_, _| {}) {
        Err(e @ Error::InvalidValue { .. }) => assert!(e.is_bad_input()),
        other => panic!("expected an invalid-value error, got {other:?}"),
    }
}

#[test]
fn cli_audit_quick_writes_report_and_reports_progress() {
    let dir = scratch("cli");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .args(["audit", "--quick", "--out"])
        .arg(&dir)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("simulations"), "no progress line: {stderr}");
    assert!(dir.join("audit.md").is_file() && dir.join("figures").is_dir());
    // An output folder that cannot be created is a failure of the run (exit 1).
    let blocker = dir.join("audit.md");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .args(["audit", "--quick", "--out"])
        .arg(&blocker)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr
            .lines()
            .last()
            .is_some_and(|l| l.starts_with("error: ")),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
