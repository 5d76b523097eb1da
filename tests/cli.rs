//! The `quadspec` binary: the summary's field names, the CSV, and one-line errors with
//! exit status 2 for bad input.

use std::process::{Command, Output};

fn quadspec(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("quadspec-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// `--engine` reaches the engine it names (the summary says which flew), falls back to
/// the readable model where the kernel does not fly the run, and refuses a name it
/// does not know with exit status 2.
#[test]
fn the_engine_flag_chooses_the_engine() {
    let engine = |extra: &[&str]| -> String {
        let mut args = vec![
            "simulate",
            "--scenario",
            "yaw45",
            "--duration",
            "0.2",
            "--json",
        ];
        args.extend_from_slice(extra);
        let out = quadspec(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        v["engine"].as_str().expect("an engine").to_string()
    };
    assert_eq!(engine(&[]), "kernel");
    assert_eq!(engine(&["--engine", "kernel"]), "kernel");
    assert_eq!(engine(&["--engine", "readable"]), "readable");
    assert_eq!(engine(&["--integrator", "dopri5"]), "readable");
    assert_eq!(engine(&["--frame", "octa-x"]), "readable");
    let out = quadspec(&["simulate", "--engine", "warp"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim(),
        "error: unknown engine `warp`: expected one of kernel, readable"
    );
}

#[test]
fn simulate_json_has_the_documented_fields() {
    let out = quadspec(&[
        "simulate",
        "--frame",
        "plus",
        "--scenario",
        "roll45",
        "--derivative",
        "error",
        "--duration",
        "3",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let mut keys: Vec<&str> = v
        .as_object()
        .expect("object")
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    let mut want = vec![
        "frame",
        "model",
        "options",
        "duration_s",
        "dt_s",
        "integrator",
        "engine",
        "final_state",
        "max_abs_roll_deg",
        "max_abs_pitch_deg",
        "max_abs_yaw_deg",
        "max_abs_omega_r",
        "energy_j",
        "mean_power_w",
        "saturated_fraction",
        "step_response",
    ];
    want.sort_unstable();
    assert_eq!(keys, want);
    assert_eq!(v["frame"], "plus");
    // The step kernel flies a quadrotor with RK4 (the default engine).
    assert_eq!(v["engine"], "kernel");
    assert_eq!(v["options"]["derivative"], "error");
    assert!(v["max_abs_roll_deg"].as_f64().expect("number") > 10.0);
    let mut step: Vec<&str> = v["step_response"]
        .as_object()
        .expect("a step scenario has a step response")
        .keys()
        .map(String::as_str)
        .collect();
    step.sort_unstable();
    assert_eq!(
        step,
        [
            "end_s",
            "final_error_pct",
            "max_cross_axis_deg",
            "overshoot_pct",
            "rise_from_s",
            "rise_time_s",
            "settled",
            "settling_time_s",
            "step_deg"
        ]
    );
}

#[test]
fn simulate_writes_a_csv_with_units_in_the_header() {
    let path = tmp("hover.csv");
    let p = path.to_str().expect("utf-8 path");
    let out = quadspec(&[
        "simulate",
        "--frame",
        "cross",
        "--duration",
        "0.01",
        "--csv",
        p,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&path).expect("csv written");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    assert!(header.starts_with("t_s,x_m,y_m,z_m"), "{header}");
    let columns = header.split(',').count();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 11, "t = 0 and 10 steps");
    for row in rows {
        assert_eq!(row.split(',').count(), columns);
    }
}

fn assert_bad_input(args: &[&str], needle: &str) {
    let out = quadspec(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.contains(needle), "{args:?}: `{err}` lacks `{needle}`");
    assert!(out.stdout.is_empty());
}

#[test]
fn bad_input_exits_2_with_one_line() {
    assert_bad_input(
        &["simulate", "--frame", "triangle"],
        "unknown frame `triangle`",
    );
    assert_bad_input(
        &["simulate", "--scenario", "loop"],
        "unknown scenario `loop`",
    );
    assert_bad_input(&["simulate", "--dt", "0"], "`dt` = 0");
    assert_bad_input(
        &["simulate", "--dt", "2", "--duration", "1"],
        "must not exceed the duration",
    );
    assert_bad_input(&["simulate", "--jr", "-1"], "`jr` = -1");
    assert_bad_input(&["simulate", "--jr", "NaN"], "finite");
    assert_bad_input(&["simulate", "--thrust-to-weight", "0.5"], "cannot hover");
    assert_bad_input(&["simulate", "--c9", "maybe"], "expected on or off");
}

#[test]
fn bad_config_files_exit_2_with_one_line() {
    let typo = tmp("typo.toml");
    std::fs::write(&typo, "frame = \"plus\"\n[params]\nmas = 1.0\n").expect("write");
    assert_bad_input(
        &["simulate", "--config", typo.to_str().expect("path")],
        "mas",
    );
    let zero = tmp("zero.toml");
    std::fs::write(&zero, "[params]\nmass = 0.0\n").expect("write");
    assert_bad_input(
        &["simulate", "--config", zero.to_str().expect("path")],
        "`mass` = 0",
    );
    let missing = tmp("missing.toml");
    assert_bad_input(
        &["simulate", "--config", missing.to_str().expect("path")],
        "missing.toml",
    );
}

#[test]
fn params_prints_a_config_that_loads_back() {
    let out = quadspec(&["params", "--frame", "cross"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).expect("utf-8");
    assert!(text.contains("[params.gains.roll]"), "{text}");
    let path = tmp("cross.toml");
    std::fs::write(&path, text.replace("jr = 0.0045", "jr = 0.00125")).expect("write");
    let run = quadspec(&[
        "simulate",
        "--config",
        path.to_str().expect("path"),
        "--duration",
        "0.01",
        "--json",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).expect("json");
    assert_eq!(v["frame"], "cross");
    assert_eq!(v["options"]["jr"], 0.00125);
}

/// The sorted keys of a JSON object.
fn keys(v: &serde_json::Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().expect("object").keys().cloned().collect();
    k.sort_unstable();
    k
}

#[test]
fn simulate_and_replay_share_the_grid_checks_and_the_summary() {
    // The same grid errors, word for word, from the one engine.
    for grid in [
        ["--dt", "2", "--duration", "1"],
        ["--dt", "0", "--duration", "1"],
        ["--dt", "0.001", "--duration", "1e6"],
    ] {
        let sim = quadspec(&[&["simulate"][..], &grid[..]].concat());
        let rep = quadspec(
            &[
                &["replay", "--rotor-speeds", "393,393,393,393"][..],
                &grid[..],
            ]
            .concat(),
        );
        assert_eq!(sim.status.code(), Some(2), "{grid:?}");
        assert_eq!(rep.status.code(), Some(2), "{grid:?}");
        assert_eq!(sim.stderr, rep.stderr, "{grid:?}");
    }
    // One summary type: the replay's is the closed loop's with its input and initial
    // state instead of the controller's options and the step response of a scenario
    // (and its final state under `final`).
    let sim = quadspec(&["simulate", "--duration", "0.01", "--json"]);
    let rep = quadspec(&[
        "replay",
        "--rotor-speeds",
        "393,393,393,393",
        "--duration",
        "0.01",
        "--json",
    ]);
    let sim: serde_json::Value = serde_json::from_slice(&sim.stdout).expect("JSON");
    let rep: serde_json::Value = serde_json::from_slice(&rep.stdout).expect("JSON");
    let mut want = keys(&sim);
    want.retain(|k| k != "final_state" && k != "step_response");
    want.extend(["final", "input", "initial"].map(String::from));
    want.sort_unstable();
    assert_eq!(keys(&rep), want);
    let mut options = keys(&sim["options"]);
    let controller = [
        "derivative",
        "filter_n",
        "collective",
        "timing",
        "scenario",
        "speed",
    ];
    options.retain(|k| !controller.contains(&k.as_str()));
    assert_eq!(keys(&rep["options"]), options);
    assert_eq!(keys(&rep["final"]), keys(&sim["final_state"]));
}

#[test]
fn a_setting_of_the_other_command_is_an_error() {
    let file = tmp("replay-only.toml");
    std::fs::write(&file, "[input]\nvalues = [393, 393, 393, 393]\n").expect("write");
    assert_bad_input(
        &["simulate", "--config", file.to_str().expect("path")],
        "`input` does not apply to `simulate`",
    );
    let file = tmp("simulate-only.toml");
    std::fs::write(&file, "scenario = \"roll45\"\n").expect("write");
    assert_bad_input(
        &[
            "replay",
            "--rotor-speeds",
            "393,393,393,393",
            "--config",
            file.to_str().expect("path"),
        ],
        "`scenario` does not apply to `replay`",
    );
    let file = tmp("step-only.toml");
    std::fs::write(&file, "step_deg = 15.0\n").expect("write");
    assert_bad_input(
        &[
            "replay",
            "--rotor-speeds",
            "393,393,393,393",
            "--config",
            file.to_str().expect("path"),
        ],
        "`step_deg` does not apply to `replay`",
    );
}

/// `quadspec authority` prints the support samples, the volume, the isotropic radius
/// and the per-axis maxima for every preset, and the same numbers as JSON.
#[test]
fn authority_prints_the_set_of_every_preset() {
    for frame in [
        "plus",
        "cross",
        "hexa-plus",
        "hexa-x",
        "octa-plus",
        "octa-x",
    ] {
        let out = quadspec(&["authority", "--frame", frame]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{frame}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        for needle in [
            "volume",
            "isotropic radius",
            "roll ",
            "pitch ",
            "yaw ",
            "45.0 deg",
        ] {
            assert!(text.contains(needle), "{frame}: no `{needle}` in\n{text}");
        }
        let out = quadspec(&[
            "authority",
            "--frame",
            frame,
            "--json",
            "--thrust-to-weight",
            "3",
        ]);
        assert!(out.status.success());
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        assert_eq!(v["frame"], frame);
        assert!(v["volume_n3m3"].as_f64().expect("volume") > 0.0);
        assert!(v["isotropic_radius_nm"].as_f64().expect("radius") > 0.0);
        assert_eq!(v["axes"].as_array().expect("axes").len(), 3);
        assert_eq!(v["roll_pitch"].as_array().expect("samples").len(), 24);
        assert!(v["vertices"].as_array().expect("vertices").len() >= 6);
    }
}

/// `--collective` moves the set: at a lower collective the roll authority of the
/// cross frame falls, and `--svg` writes both figures.
#[test]
fn authority_collective_and_svg() {
    let roll = |extra: &[&str]| -> f64 {
        let mut args = vec!["authority", "--frame", "cross", "--json"];
        args.extend_from_slice(extra);
        let out = quadspec(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        v["axes"][0]["support_positive"].as_f64().expect("a number")
    };
    let hover = roll(&[]);
    let low = roll(&["--collective", "4"]);
    assert!(low < hover, "{low} vs {hover}");
    let path = tmp("authority.svg");
    let out = quadspec(&[
        "authority",
        "--frame",
        "plus",
        "--svg",
        path.to_str().expect("utf-8"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for p in [path.clone(), path.with_file_name("authority-yaw.svg")] {
        let svg = std::fs::read_to_string(&p).expect("the figure is written");
        assert!(svg.starts_with("<svg") || svg.contains("<svg"), "{p:?}");
    }
}

/// Bad input to `quadspec authority`: exit status 2, nothing on stdout, one line on
/// stderr that says what to change.
#[test]
fn authority_bad_input_exits_2_with_one_line() {
    for (args, needle) in [
        (vec!["--collective", "100"], "outside the range"),
        (vec!["--collective", "-1"], "outside the range"),
        (vec!["--collective", "nan"], "collective"),
        (vec!["--thrust-to-weight", "none"], "unbounded"),
        (vec!["--thrust-to-weight", "0.5"], "greater than 1"),
        (vec!["--frame", "tri"], "unknown frame"),
    ] {
        let mut all = vec!["authority"];
        all.extend_from_slice(&args);
        let out = quadspec(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// `accuracy`: the study's default step passes on a few quick draws (exit 0, the table
/// on stdout); a step RK4 cannot hold (50 ms against the derivative filter's 100 1/s)
/// fails with exit 1 naming the step; no draws is bad input (exit 2, one line).
#[test]
fn accuracy_passes_the_default_step_and_fails_a_coarse_one() {
    let o = quadspec(&["accuracy", "--quick", "--draws", "2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("| C1 | paper-faithful |"), "{table}");
    assert!(table.contains("passes"), "{table}");
    let o = quadspec(&["accuracy", "--quick", "--draws", "2", "--study-dt", "0.05"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("h = 0.05 s is not accurate enough"), "{err}");
    let o = quadspec(&["accuracy", "--draws", "0"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("at least 1"), "{err}");
}
