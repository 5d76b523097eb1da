//! `quadspec sweep`: its rows are `quadspec simulate --json`'s numbers, its shards merge
//! to the unsharded outputs byte for byte, and bad input is refused with exit 2 and
//! nothing written. The runs are short (0.3 s at 2 ms) to keep the suite cheap.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_quadspec")
}

fn run(args: &[&str]) -> Output {
    Command::new(bin()).args(args).output().expect("runs")
}

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadspec-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8")
}

const BASE: &str = "duration = 0.3\ndt = 0.002\n";

/// The random design's base: a step.
const STEP_BASE: &str = "duration = 0.3\ndt = 0.002\nscenario = \"roll45\"\n";

/// Both frames, a step and the forward flight, three rotor inertias, two speeds: 24
/// points.
fn grid() -> String {
    format!(
        "metrics = [\"max_abs_roll_deg\", \"max_abs_pitch_deg\", \"max_abs_omega_r\", \"energy_j\", \
         \"mean_power_w\", \"saturated_fraction\", \"overshoot_pct\", \"rise_time_s\", \"settled\", \
         \"final_error_pct\", \"max_cross_axis_deg\"]\n\
         [base]\n{BASE}\n[design]\nkind = \"grid\"\n\
         [[axis]]\nkey = \"frame\"\nvalues = [\"plus\", \"cross\"]\n\
         [[axis]]\nkey = \"scenario\"\nvalues = [\"roll45\", \"forward\"]\n\
         [[axis]]\nkey = \"params.jr\"\nvalues = [0.001, 0.0045, 0.01]\n\
         [[axis]]\nkey = \"speed\"\nvalues = [2.0, 7.5]\n"
    )
}

/// A random design under a named configuration: a drawn step angle and frame.
fn random() -> String {
    format!(
        "metrics = [\"max_abs_roll_deg\", \"overshoot_pct\", \"max_cross_axis_deg\", \"step_deg\"]\n\
         configuration = \"physical\"\n\
         [base]\n{STEP_BASE}[design]\nkind = \"random\"\nseed = 11\npoints = 5\n\
         [[axis]]\nkey = \"frame\"\nvalues = [\"plus\", \"cross\"]\n\
         [[axis]]\nkey = \"step_deg\"\nmin = 5.0\nmax = 40.0\n"
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).expect("read")).expect("json")
}

/// The simulate flag of each axis key used here.
fn flag(key: &str) -> &'static str {
    match key {
        "frame" => "--frame",
        "scenario" => "--scenario",
        "params.jr" => "--jr",
        "speed" => "--speed",
        "step_deg" => "--step-deg",
        other => panic!("no flag for {other}"),
    }
}

/// Every kept metric of the sampled rows is, bit for bit, what `quadspec simulate
/// --json` prints for the point's settings (the same engine flies both: the kernel).
fn rows_match_simulate(
    dir: &Path,
    (sweep, base): (&str, &str),
    configuration: Option<&str>,
    sample: &[usize],
) {
    let file = write(dir, "sweep.toml", sweep);
    let base = write(dir, "base.toml", base);
    let out = dir.join("out");
    ok(run(&["sweep", "--config", s(&file), "--out", s(&out)]));
    let doc = json(&out.join("sweep.json"));
    let axes: Vec<String> = doc["axes"]
        .as_array()
        .expect("axes")
        .iter()
        .map(|a| a.as_str().expect("key").to_string())
        .collect();
    for &k in sample {
        let row = &doc["rows"][k];
        assert_eq!(row["point"], k);
        let mut args = vec!["simulate".to_string(), "--json".into()];
        args.extend(["--config".into(), s(&base).into()]);
        if let Some(c) = configuration {
            args.extend(["--configuration".into(), c.into()]);
        }
        for a in &axes {
            let v = &row[a.as_str()];
            let text = v
                .as_str()
                .map_or_else(|| v.to_string(), ToString::to_string);
            args.extend([flag(a).to_string(), text]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = ok(run(&args));
        let sim: serde_json::Value = serde_json::from_slice(&o.stdout).expect("simulate JSON");
        assert_eq!(row["engine"], sim["engine"], "point {k}");
        for m in doc["metrics"].as_array().expect("metrics") {
            let name = m["name"].as_str().expect("name");
            let expected = sim
                .get(name)
                .or_else(|| sim["step_response"].get(name))
                .unwrap_or(&serde_json::Value::Null);
            // serde_json reads both with float_roundtrip: equal values are equal bits.
            match (row[name].as_f64(), expected.as_f64()) {
                (Some(a), Some(b)) => assert_eq!(a.to_bits(), b.to_bits(), "point {k}: {name}"),
                _ => assert_eq!(&row[name], expected, "point {k}: {name}"),
            }
        }
    }
}

#[test]
fn a_grids_rows_are_what_simulate_prints_for_its_points() {
    let dir = scratch("grid-rows");
    rows_match_simulate(&dir, (&grid(), BASE), None, &[0, 7, 13, 23]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_random_designs_rows_are_what_simulate_prints_for_its_points() {
    let dir = scratch("random-rows");
    rows_match_simulate(&dir, (&random(), STEP_BASE), Some("physical"), &[1, 4]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The CSV: units in the header, one row per point in index order.
#[test]
fn the_csv_header_names_the_axes_and_the_metrics_with_units() {
    let dir = scratch("csv");
    let file = write(&dir, "sweep.toml", &random());
    let out = dir.join("out");
    ok(run(&["sweep", "--config", s(&file), "--out", s(&out)]));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).expect("csv");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some(
            "point,frame,step_deg,engine,failure,max_abs_roll_deg [deg],overshoot_pct [%],max_cross_axis_deg [deg],step_deg [deg]"
        )
    );
    let points: Vec<&str> = lines.map(|l| l.split(',').next().expect("point")).collect();
    assert_eq!(points, ["0", "1", "2", "3", "4"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every file under `dir` with its bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("dir")
        .map(|e| {
            let p = e.expect("entry").path();
            (
                p.file_name().expect("name").to_string_lossy().into_owned(),
                std::fs::read(&p).expect("file"),
            )
        })
        .collect();
    out.sort();
    out
}

/// Shards 1/1, 2 and 3 (passed in any order, from one folder or several) merge to the
/// unsharded run's outputs byte for byte; a missing, doubled or foreign shard is an
/// error (exit 2, one line) and writes nothing.
#[test]
fn shards_merge_to_the_unsharded_outputs_and_a_bad_set_writes_nothing() {
    let dir = scratch("shards");
    let file = write(&dir, "sweep.toml", &grid());
    let single = dir.join("single");
    ok(run(&["sweep", "--config", s(&file), "--out", s(&single)]));
    let expected = files(&single);
    assert_eq!(expected.len(), 2);
    let fly = |m: usize, folder: &Path| {
        for k in 1..=m {
            ok(run(&[
                "sweep",
                "--config",
                s(&file),
                "--shard",
                &format!("{k}/{m}"),
                "--out",
                s(folder),
            ]));
        }
    };
    for m in [1, 2, 3] {
        let sh = dir.join(format!("m{m}"));
        fly(m, &sh);
        let paths: Vec<String> = (1..=m)
            .rev()
            .map(|k| s(&sh.join(format!("sweep-shard-{k}-of-{m}.jsonl"))).to_string())
            .collect();
        for order in [false, true] {
            let merged = dir.join(format!("merged-{m}-{order}"));
            let mut args = vec!["sweep", "--merge"];
            if order {
                args.push(s(&sh));
            } else {
                args.extend(paths.iter().map(String::as_str));
            }
            args.extend(["--out", s(&merged)]);
            ok(run(&args));
            assert!(files(&merged) == expected, "{m} shards, folder {order}");
        }
    }
    let merged = dir.join("refused");
    let refuse = |args: &[&str], needle: &str| {
        let mut all = vec!["sweep", "--merge"];
        all.extend(args);
        all.extend(["--out", s(&merged)]);
        let o = run(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(!merged.exists());
    };
    let m3 = dir.join("m3");
    let one = m3.join("sweep-shard-1-of-3.jsonl");
    let three = m3.join("sweep-shard-3-of-3.jsonl");
    refuse(&[s(&one), s(&three)], "missing shard 2 of 3");
    refuse(&[s(&m3), s(&one)], "shard 1/3 is doubled");
    // A shard of another sweep file (a longer run): foreign.
    let other = write(&dir, "other.toml", &grid().replace("0.3", "0.4"));
    let foreign = dir.join("foreign");
    ok(run(&[
        "sweep",
        "--config",
        s(&other),
        "--shard",
        "2/3",
        "--out",
        s(&foreign),
    ]));
    refuse(
        &[
            s(&one),
            s(&foreign.join("sweep-shard-2-of-3.jsonl")),
            s(&three),
        ],
        "foreign shard: its sweep hash",
    );
    // An audit shard folder is not a sweep's.
    refuse(&[s(&single)], "holds no shard files");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bad sweep files: exit 2, one line naming what to fix, nothing written.
#[test]
fn bad_sweep_files_are_refused_with_a_message_and_exit_2() {
    let dir = scratch("bad");
    let head = "metrics = [\"energy_j\"]\n[base]\nduration = 0.1\n[design]\nkind = \"grid\"\n";
    let cases = [
        (
            format!("{head}[[axis]]\nkey = \"params.jrr\"\nvalues = [1.0]\n"),
            "unknown field `jrr`",
        ),
        (
            format!("{head}[[axis]]\nkey = \"params.jr\"\nvalues = []\n"),
            "empty list of values",
        ),
        (
            format!("{head}[[axis]]\nkey = \"params.jr\"\nvalues = [0.001, -1.0]\n"),
            "sweep point 1 (params.jr = -1.0)",
        ),
        (
            format!("{head}[[axis]]\nkey = \"dt\"\nvalues = [0.0]\n"),
            "sweep point 0",
        ),
        ("metrics = [\"energy_j\"\n".to_string(), "line 1"),
        (
            head.replace("energy_j", "max_roll"),
            "unknown sweep metric `max_roll`",
        ),
        (head.replace("\"grid\"", "\"random\""), "needs `seed`"),
        (
            format!("{head}[[axis]]\nkey = \"speed\"\nmin = 1.0\nmax = 2.0\n"),
            "a grid axis lists its `values`",
        ),
        (format!("{head}sped = 3\n"), "sped"),
        (String::new(), "empty"),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let file = write(&dir, &format!("bad{i}.toml"), text);
        let out = dir.join(format!("out{i}"));
        let o = run(&["sweep", "--config", s(&file), "--out", s(&out)]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "case {i}: {err}");
        assert!(err.contains(needle), "case {i}: {err}");
        assert!(!err.contains("panicked"), "case {i}: {err}");
        assert!(!out.exists(), "case {i}");
    }
    let file = write(&dir, "ok.toml", head);
    for shard in ["2/1", "1/2", "0/1", "x"] {
        let o = run(&["sweep", "--config", s(&file), "--shard", shard]);
        assert_eq!(o.status.code(), Some(2), "{shard}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
