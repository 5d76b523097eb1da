//! `quadspec simulate --configuration`: the audit's named configurations as presets.
//! The command [`reproduce_command`] prints for an audit run parses, and its summary
//! carries the audit's numbers of that run to the bit; a flag still overrides the
//! preset; the as-printed configuration flies on the printed loop, and a choice it has
//! no place for is a typed error.

use quadspec::audit::AuditConfig;
use quadspec::audit::runs::{Counterfactual, RunMetrics, RunPlan, RunRequest, reproduce_command};
use quadspec::audit::setup::{Conditions, NamedConfig, Setup};
use quadspec::frame::Frame;
use quadspec::scenario::ScenarioKind;
use std::process::{Command, Output};

fn quadspec(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The audit's run `req` of `named` under `conditions`, flown as the audit flies it.
fn audit_run(
    named: NamedConfig,
    req: RunRequest,
    conditions: Conditions,
    cfg: &AuditConfig,
) -> RunMetrics {
    let setup = Setup {
        conditions,
        ..named.setup()
    };
    let mut plan = RunPlan::default();
    plan.add(&setup, &[req], false);
    let store = plan.run(cfg, &|_, _| {}).expect("the run flies");
    store.of(&setup).get(req).expect("planned").clone()
}

/// The summary of the command line `line` ("quadspec simulate …"), parsed and as printed.
fn run_line(line: &str) -> (serde_json::Value, String) {
    let words: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(words[0], "quadspec", "{line}");
    let out = quadspec(&words[1..]);
    assert!(
        out.status.success(),
        "{line}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    (serde_json::from_str(&text).expect("JSON"), text)
}

/// The number printed for `key` (each key the test reads is printed once), read with
/// the standard library's correctly rounded parser: serde_json's default float parser
/// may miss the printed value by an ulp.
fn number(text: &str, key: &str) -> f64 {
    let pattern = format!("\"{key}\": ");
    let at = text
        .find(&pattern)
        .unwrap_or_else(|| panic!("no {key} in {text}"))
        + pattern.len();
    let rest = &text[at..];
    let end = rest.find([',', '\n', '}']).unwrap_or(rest.len());
    rest[..end]
        .trim()
        .parse()
        .unwrap_or_else(|e| panic!("{key}: {e}"))
}

/// The summary's numbers equal the audit run's, bit for bit.
fn assert_same(line: &str, s: &str, m: &RunMetrics) {
    let mut pairs = vec![
        ("max_abs_roll_deg", m.max_abs_euler_deg[0]),
        ("max_abs_pitch_deg", m.max_abs_euler_deg[1]),
        ("max_abs_yaw_deg", m.max_abs_euler_deg[2]),
        ("max_abs_omega_r", m.max_abs_omega_r),
        ("energy_j", m.energy_j),
    ];
    if m.scenario.step_setpoint().norm() > 0.0 {
        let r = m.response.as_ref().expect("a step's metrics");
        pairs.extend([
            ("step_deg", m.step_deg),
            ("max_cross_axis_deg", m.max_cross_axis_deg),
            ("overshoot_pct", r.overshoot_pct),
        ]);
    }
    for (key, audit) in pairs {
        assert_eq!(
            number(s, key).to_bits(),
            audit.to_bits(),
            "{line}: {key} {} against the audit's {audit}",
            number(s, key)
        );
    }
}

#[test]
fn the_printed_command_reproduces_the_audits_run_to_the_bit() {
    let paper = AuditConfig::paper();
    let quick = AuditConfig::quick();
    let speed = |v| Conditions {
        speed_m_s: Some(v),
        step_deg: None,
    };
    let step = |v| Conditions {
        speed_m_s: None,
        step_deg: Some(v),
    };
    let cases = [
        (
            NamedConfig::Physical,
            RunRequest::plain(Frame::Plus, ScenarioKind::Roll45),
            Conditions::default(),
            &paper,
        ),
        (
            NamedConfig::PaperFaithful,
            RunRequest::plain(Frame::Cross, ScenarioKind::ForwardDiag),
            speed(7.5),
            &paper,
        ),
        (
            NamedConfig::Physical,
            RunRequest {
                frame: Frame::Plus,
                scenario: ScenarioKind::Pitch45,
                counterfactual: Counterfactual::NoRotorInertia,
            },
            step(15.0),
            &paper,
        ),
        (
            NamedConfig::PaperFaithful,
            RunRequest::plain(Frame::Plus, ScenarioKind::Yaw45),
            Conditions::default(),
            &quick,
        ),
        (
            NamedConfig::Physical,
            RunRequest::plain(Frame::Cross, ScenarioKind::Forward),
            speed(12.25),
            &quick,
        ),
    ];
    for (named, req, conditions, cfg) in cases {
        let line = reproduce_command(named, &req, conditions, cfg).expect("simulate flies it");
        assert!(
            line.contains(&format!("--configuration {}", named.name())),
            "{line}"
        );
        let (_, printed) = run_line(&line);
        assert_same(&line, &printed, &audit_run(named, req, conditions, cfg));
    }
}

#[test]
fn a_flag_overrides_the_preset() {
    let (preset, _) = run_line("quadspec simulate --configuration physical --duration 0.5 --json");
    assert_eq!(preset["model"], "reference");
    assert_eq!(preset["options"]["limits"], true);
    assert_eq!(preset["options"]["derivative"], "error");
    let (over, _) = run_line(
        "quadspec simulate --configuration physical --limits off --derivative measurement --model paper --duration 0.5 --json",
    );
    assert_eq!(over["model"], "paper");
    assert_eq!(over["options"]["limits"], false);
    assert_eq!(over["options"]["derivative"], "measurement");
    // The choices not overridden stay the preset's.
    assert_eq!(over["options"]["tau_m"], preset["options"]["tau_m"]);
    assert_eq!(over["options"]["jr"], preset["options"]["jr"]);
}

/// Every plain run of the as-printed configuration the claims need (quick grid): the
/// command flies it on the printed loop, with the audit's numbers to the bit where it
/// does not diverge and the audit's divergence (time, component, value) where it does.
#[test]
fn the_as_printed_runs_are_reproduced_with_their_divergences() {
    use quadspec::audit::claims::registry;
    let cfg = AuditConfig::quick();
    let mut reqs: Vec<RunRequest> = Vec::new();
    for c in registry() {
        for r in c.needs() {
            if r.counterfactual != Counterfactual::EqualDrag && !reqs.contains(&r) {
                reqs.push(r);
            }
        }
    }
    let (mut flown, mut diverged) = (0, 0);
    for req in reqs {
        let named = NamedConfig::AsPrinted;
        let line = reproduce_command(named, &req, Conditions::default(), &cfg).expect("a command");
        let m = audit_run(named, req, Conditions::default(), &cfg);
        let words: Vec<&str> = line.split_whitespace().collect();
        let out = quadspec(&words[1..]);
        match &m.diverged {
            None => {
                assert!(
                    out.status.success(),
                    "{line}: {}",
                    String::from_utf8_lossy(&out.stderr)
                );
                let text = String::from_utf8(out.stdout).expect("UTF-8");
                assert_same(&line, &text, &m);
                flown += 1;
            }
            Some(d) => {
                assert_eq!(out.status.code(), Some(1), "{line}");
                let expected = quadspec::error::Error::Diverged {
                    time: d.time_s,
                    component: d.component.clone(),
                    value: d.value,
                };
                assert_eq!(
                    String::from_utf8_lossy(&out.stderr).trim(),
                    format!("error: {expected}"),
                    "{line}"
                );
                diverged += 1;
            }
        }
    }
    assert!(
        flown > 0 && diverged > 0,
        "{flown} flown, {diverged} diverged"
    );
}

#[test]
fn a_choice_the_printed_equations_have_no_place_for_and_an_unknown_name_exit_2() {
    for (flags, needle) in [
        (&["--model", "reference"][..], "invalid `model` = reference"),
        (&["--tau-m", "0.03"][..], "invalid `tau_m` = 0.03"),
        (&["--c9", "on"][..], "invalid `c9` = on"),
        (&["--frame", "hexa-x"][..], "invalid `frame` = hexa-x"),
        (&["--drag", "quadratic"][..], "invalid `drag` = quadratic"),
    ] {
        let mut args = vec!["simulate", "--configuration", "as-printed"];
        args.extend_from_slice(flags);
        let out = quadspec(&args);
        assert_eq!(out.status.code(), Some(2), "{flags:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.trim().starts_with(&format!(
                "error: {needle}: the paper's equations as printed"
            )) && err.trim().lines().count() == 1,
            "{flags:?}: {err}"
        );
    }
    let cfg = AuditConfig::paper();
    let equal_drag = RunRequest {
        counterfactual: Counterfactual::EqualDrag,
        ..RunRequest::plain(Frame::Plus, ScenarioKind::Forward)
    };
    assert!(
        reproduce_command(
            NamedConfig::Physical,
            &equal_drag,
            Conditions::default(),
            &cfg
        )
        .is_err()
    );
    let out = quadspec(&["simulate", "--configuration", "simulink"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim(),
        "error: unknown configuration `simulink`: expected one of paper-faithful, physical, as-printed"
    );
}
