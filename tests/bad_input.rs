//! Bad input, end to end: every case runs the real `quadspec simulate` binary, which
//! must exit with status 2, print nothing on stdout and exactly one line on stderr,
//! naming the field, the value and the rule. The line is snapshotted inline, so a
//! change to any message shows up in review.
//!
//! File cases write the TOML (or raw bytes) to `bad.toml` in a scratch directory and
//! run the binary there with `--config bad.toml`, so that the path in the message is
//! stable.

use std::path::PathBuf;
use std::process::Command;

/// Latin-1 text: `é` is the single byte 0xe9, not UTF-8.
const NON_UTF8: &[u8] = b"dt = 0.001\n# caf\xe9 in Latin-1\n";

/// A scratch directory of its own for case `name`.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("bad_input")
        .join(name);
    std::fs::create_dir_all(&dir).expect("create the scratch directory");
    dir
}

/// Runs `quadspec simulate ARGS` in `dir`; checks exit status 2, an empty stdout and
/// a single stderr line, and returns that line.
fn run(dir: &std::path::Path, args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .current_dir(dir)
        .arg("simulate")
        .args(args)
        .output()
        .expect("run quadspec");
    let stderr = String::from_utf8(out.stderr).expect("stderr is UTF-8");
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?}: stdout not empty");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {stderr}");
    lines[0].to_string()
}

/// The message for command-line flags `args`.
fn flags(name: &str, args: &[&str]) -> String {
    run(&scratch(name), args)
}

/// The message for a config file holding `bytes`, plus flags `extra`.
fn file(name: &str, bytes: &[u8], extra: &[&str]) -> String {
    let dir = scratch(name);
    std::fs::write(dir.join("bad.toml"), bytes).expect("write bad.toml");
    let mut args = vec!["--config", "bad.toml"];
    args.extend_from_slice(extra);
    run(&dir, &args)
}

/// Zero mass.
#[test]
fn zero_mass() {
    insta::assert_snapshot!(file("zero_mass", b"[params]\nmass = 0.0\n", &[]), @"error: invalid `mass` = 0: must be greater than 0");
}

/// Negative mass.
#[test]
fn negative_mass() {
    insta::assert_snapshot!(file("negative_mass", b"[params]\nmass = -0.841\n", &[]), @"error: invalid `mass` = -0.841: must be greater than 0");
}

/// A negative principal inertia.
#[test]
fn negative_inertia() {
    insta::assert_snapshot!(file("negative_inertia", b"[params]\ninertia = [-0.01105, 0.01111, 0.02179]\n", &[]), @"error: invalid `inertia[0] (Ix)` = -0.01105: must be greater than 0");
}

/// A zero principal inertia.
#[test]
fn zero_inertia_z() {
    insta::assert_snapshot!(file("zero_inertia_z", b"[params]\ninertia = [0.01105, 0.01111, 0.0]\n", &[]), @"error: invalid `inertia[2] (Iz)` = 0: must be greater than 0");
}

/// Ix + Iy < Iz: not a physical body.
#[test]
fn inertia_triangle_z() {
    insta::assert_snapshot!(file("inertia_triangle_z", b"[params]\ninertia = [0.01, 0.01, 0.03]\n", &[]), @"error: invalid `inertia` = [0.01, 0.01, 0.03]: must obey the triangle inequality of a physical body (each principal inertia at most the sum of the other two), but Ix + Iy = 0.02 < Iz = 0.03");
}

/// Iy + Iz < Ix.
#[test]
fn inertia_triangle_x() {
    insta::assert_snapshot!(file("inertia_triangle_x", b"[params]\ninertia = [0.03, 0.01, 0.01]\n", &[]), @"error: invalid `inertia` = [0.03, 0.01, 0.01]: must obey the triangle inequality of a physical body (each principal inertia at most the sum of the other two), but Iy + Iz = 0.02 < Ix = 0.03");
}

/// Iz + Ix < Iy.
#[test]
fn inertia_triangle_y() {
    insta::assert_snapshot!(file("inertia_triangle_y", b"[params]\ninertia = [0.01, 0.03, 0.01]\n", &[]), @"error: invalid `inertia` = [0.01, 0.03, 0.01]: must obey the triangle inequality of a physical body (each principal inertia at most the sum of the other two), but Iz + Ix = 0.02 < Iy = 0.03");
}

/// NaN in TOML.
#[test]
fn nan_mass_in_toml() {
    insta::assert_snapshot!(file("nan_mass_in_toml", b"[params]\nmass = nan\n", &[]), @"error: invalid `mass` = NaN: must be a finite number");
}

/// Infinity in TOML.
#[test]
fn infinite_kf_in_toml() {
    insta::assert_snapshot!(file("infinite_kf_in_toml", b"[params]\nkf = inf\n", &[]), @"error: invalid `kf` = inf: must be a finite number");
}

/// Minus infinity in TOML.
#[test]
fn minus_infinite_gravity_in_toml() {
    insta::assert_snapshot!(file("minus_infinite_gravity_in_toml", b"[params]\ngravity = -inf\n", &[]), @"error: invalid `gravity` = -inf: must be a finite number");
}

/// NaN step in TOML.
#[test]
fn nan_dt_in_toml() {
    insta::assert_snapshot!(file("nan_dt_in_toml", b"dt = nan\n", &[]), @"error: invalid `dt` = NaN: must be a finite number");
}

/// Finite mass and gravity whose product overflows.
#[test]
fn overflowing_weight() {
    insta::assert_snapshot!(file("overflowing_weight", b"[params]\nmass = 1e308\ngravity = 10.0\n", &[]), @"error: invalid `mass * gravity` = inf: the weight must be a finite number of newtons (mass = 1e308, gravity = 10)");
}

/// Negative drag coefficient.
#[test]
fn negative_drag() {
    insta::assert_snapshot!(file("negative_drag", b"[params]\ndrag = [0.1, -0.1, 0.4]\n", &[]), @"error: invalid `drag[1] (Kdy)` = -0.1: must be 0 or greater");
}

/// Negative PID gain.
#[test]
fn negative_gain() {
    insta::assert_snapshot!(file("negative_gain", b"[params.gains.pitch]\nkd = -0.5\n", &[]), @"error: invalid `gains.pitch.kd` = -0.5: must be 0 or greater");
}

/// Cannot lift its own weight.
#[test]
fn thrust_to_weight_below_one() {
    insta::assert_snapshot!(file("thrust_to_weight_below_one", b"[params]\nthrust_to_weight = 0.9\n", &[]), @"error: invalid `thrust_to_weight` = 0.9: must be greater than 1 (or `none`), else the vehicle cannot hover");
}

/// Neither a number nor none.
#[test]
fn thrust_to_weight_word() {
    insta::assert_snapshot!(file("thrust_to_weight_word", b"[params]\nthrust_to_weight = \"lots\"\n", &[]), @r#"error: config `bad.toml`: `params.thrust_to_weight`: must be a number greater than 1 or "none", got "lots" (line 2, column 20)"#);
}

/// The lower motor limit is above hover speed.
#[test]
fn omega_min_above_hover() {
    insta::assert_snapshot!(file("omega_min_above_hover", b"[params]\nomega_min = 1000.0\n", &[]), @"error: frame `plus`: cannot hover inside the motor limits: rotor 1 needs Ω² = 1.547533e5 outside [1.000000e6, 3.095067e5] rad²/s² (lower `omega_min`)");
}

/// A rotor at the centre of a user-defined frame.
#[test]
fn rotor_at_the_centre() {
    insta::assert_snapshot!(file("rotor_at_the_centre", b"[[rotors]]\nx = 0.0\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = -0.3\nspin = \"ccw\"\n[[rotors]]\nx = -0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = 0.3\nspin = \"ccw\"\n", &[]), @"error: frame `custom`: rotor 1 sits at the centre (0, 0): it gives no roll or pitch moment");
}

/// Two rotors at one place.
#[test]
fn coincident_rotors() {
    insta::assert_snapshot!(file("coincident_rotors", b"[[rotors]]\nx = 0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = -0.3\nspin = \"ccw\"\n[[rotors]]\nx = -0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = -0.3\nspin = \"ccw\"\n", &[]), @"error: frame `custom`: rotors 2 and 4 coincide at (0, -0.3)");
}

/// All rotors one way: yaw uncontrollable (rank error).
#[test]
fn all_rotors_clockwise() {
    insta::assert_snapshot!(file("all_rotors_clockwise", b"[[rotors]]\nx = 0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = -0.3\nspin = \"cw\"\n[[rotors]]\nx = -0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = 0.3\nspin = \"cw\"\n", &[]), @"error: frame `custom`: all 4 rotors spin clockwise: the yaw moment is tied to the thrust (rank-deficient effectiveness matrix, yaw uncontrollable); make half of them spin the other way");
}

/// The same, counter-clockwise.
#[test]
fn all_rotors_counter_clockwise() {
    insta::assert_snapshot!(file("all_rotors_counter_clockwise", b"[[rotors]]\nx = 0.3\ny = 0.0\nspin = \"ccw\"\n[[rotors]]\nx = 0.0\ny = -0.3\nspin = \"ccw\"\n[[rotors]]\nx = -0.3\ny = 0.0\nspin = \"ccw\"\n[[rotors]]\nx = 0.0\ny = 0.3\nspin = \"ccw\"\n", &[]), @"error: frame `custom`: all 4 rotors spin counter-clockwise: the yaw moment is tied to the thrust (rank-deficient effectiveness matrix, yaw uncontrollable); make half of them spin the other way");
}

/// All rotors on the x axis: no roll moment.
#[test]
fn rotors_on_one_line() {
    insta::assert_snapshot!(file("rotors_on_one_line", b"[[rotors]]\nx = 0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.1\ny = 0.0\nspin = \"ccw\"\n[[rotors]]\nx = -0.1\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = -0.3\ny = 0.0\nspin = \"ccw\"\n", &[]), @"error: frame `custom`: no rotor produces a roll moment: rank below 4");
}

/// The centre of mass outside the rotors: hover needs negative thrust.
#[test]
fn rotors_all_in_front() {
    insta::assert_snapshot!(file("rotors_all_in_front", b"[[rotors]]\nx = 0.3\ny = 0.1\nspin = \"cw\"\n[[rotors]]\nx = 0.3\ny = -0.1\nspin = \"ccw\"\n[[rotors]]\nx = 0.2\ny = -0.1\nspin = \"cw\"\n[[rotors]]\nx = 0.2\ny = 0.1\nspin = \"ccw\"\n", &[]), @"error: frame `custom`: cannot hover inside the motor limits: rotor 1 needs Ω² = -6.190134e5 outside [0.000000e0, 3.095067e5] rad²/s² (it would need negative thrust: the centre of mass must lie inside the rotors)");
}

/// A user-defined frame of a size the simulator has not.
#[test]
fn three_rotors() {
    insta::assert_snapshot!(file("three_rotors", b"[[rotors]]\nx = 0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = -0.3\nspin = \"ccw\"\n[[rotors]]\nx = -0.3\ny = 0.0\nspin = \"cw\"\n", &[]), @"error: invalid `rotors` = [3 entries]: a user-defined frame needs 4, 6 or 8 [[rotors]] entries");
}

/// A rotor position that is not a number.
#[test]
fn nan_rotor_position() {
    insta::assert_snapshot!(file("nan_rotor_position", b"[[rotors]]\nx = nan\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = -0.3\nspin = \"ccw\"\n[[rotors]]\nx = -0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = 0.3\nspin = \"ccw\"\n", &[]), @"error: frame `custom`: rotor 1 position (NaN, 0) must be finite");
}

/// A spin that is neither cw nor ccw.
#[test]
fn unknown_spin() {
    insta::assert_snapshot!(file("unknown_spin", b"[[rotors]]\nx = 0.3\ny = 0.0\nspin = \"cx\"\n[[rotors]]\nx = 0.0\ny = -0.3\nspin = \"ccw\"\n[[rotors]]\nx = -0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = 0.3\nspin = \"ccw\"\n", &[]), @"error: config `bad.toml`: `rotors.spin`: unknown variant `cx`, expected `cw` or `ccw` (line 4, column 8)");
}

/// A preset frame and a layout at once.
#[test]
fn frame_and_rotors() {
    insta::assert_snapshot!(file("frame_and_rotors", b"frame = \"cross\"\n[[rotors]]\nx = 0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = -0.3\nspin = \"ccw\"\n[[rotors]]\nx = -0.3\ny = 0.0\nspin = \"cw\"\n[[rotors]]\nx = 0.0\ny = 0.3\nspin = \"ccw\"\n", &[]), @"error: invalid `frame` = cross: give either a preset `frame` or a `[[rotors]]` layout, not both");
}

/// A misspelt key.
#[test]
fn unknown_top_level_key() {
    insta::assert_snapshot!(file("unknown_top_level_key", b"frame = \"plus\"\ndurration = 3.0\n", &[]), @"error: config `bad.toml`: unknown field `durration`, expected one of `frame`, `model`, `scenario`, `duration`, `dt`, `integrator`, `speed`, `step_deg`, `options`, `controller`, `params`, `rotors`, `input`, `initial` (line 2, column 1)");
}

/// A misspelt parameter.
#[test]
fn unknown_params_key() {
    insta::assert_snapshot!(file("unknown_params_key", b"[params]\nmas = 1.0\n", &[]), @"error: config `bad.toml`: `params.mas`: unknown field `mas`, expected one of `mass`, `gravity`, `arm_length`, `kf`, `kh`, `jr`, `inertia`, `drag`, `tau_m`, `omega_min`, `thrust_to_weight`, `gains` (line 2, column 1)");
}

/// A misspelt gain.
#[test]
fn unknown_gain_key() {
    insta::assert_snapshot!(file("unknown_gain_key", b"[params.gains.roll]\nkk = 1.0\n", &[]), @"error: config `bad.toml`: `params.gains.roll.kk`: unknown field `kk`, expected one of `kp`, `ki`, `kd` (line 2, column 1)");
}

/// A misspelt table.
#[test]
fn unknown_table() {
    insta::assert_snapshot!(file("unknown_table", b"[paramz]\nmass = 1.0\n", &[]), @"error: config `bad.toml`: unknown field `paramz`, expected one of `frame`, `model`, `scenario`, `duration`, `dt`, `integrator`, `speed`, `step_deg`, `options`, `controller`, `params`, `rotors`, `input`, `initial` (line 1, column 2)");
}

/// A string where a number is expected.
#[test]
fn wrong_type_dt() {
    insta::assert_snapshot!(file("wrong_type_dt", b"dt = \"fast\"\n", &[]), @r#"error: config `bad.toml`: `dt`: invalid type: string "fast", expected f64 (line 1, column 6)"#);
}

/// A string where a parameter is expected.
#[test]
fn wrong_type_mass() {
    insta::assert_snapshot!(file("wrong_type_mass", b"[params]\nmass = \"heavy\"\n", &[]), @r#"error: config `bad.toml`: `params.mass`: invalid type: string "heavy", expected f64 (line 2, column 8)"#);
}

/// A string where a boolean is expected.
#[test]
fn wrong_type_switch() {
    insta::assert_snapshot!(file("wrong_type_switch", b"[options]\nlimits = \"yes\"\n", &[]), @r#"error: config `bad.toml`: `options.limits`: invalid type: string "yes", expected a boolean (line 2, column 10)"#);
}

/// Two inertias instead of three.
#[test]
fn wrong_length_inertia() {
    insta::assert_snapshot!(file("wrong_length_inertia", b"[params]\ninertia = [0.01, 0.02]\n", &[]), @"error: config `bad.toml`: `params.inertia`: invalid length 2, expected an array of length 3 (line 2, column 11)");
}

/// Not TOML.
#[test]
fn toml_syntax_error() {
    insta::assert_snapshot!(file("toml_syntax_error", b"dt = = 0.001\n", &[]), @"error: config `bad.toml`: `dt`: extra `=`, expected nothing (line 1, column 6)");
}

/// An unknown preset.
#[test]
fn unknown_frame_in_toml() {
    insta::assert_snapshot!(file("unknown_frame_in_toml", b"frame = \"quad\"\n", &[]), @"error: unknown frame `quad`: expected one of plus, cross, hexa-plus, hexa-x, octa-plus, octa-x");
}

/// An unknown drag law.
#[test]
fn unknown_drag_law_in_toml() {
    insta::assert_snapshot!(file("unknown_drag_law_in_toml", b"[options]\ndrag = \"cubic\"\n", &[]), @"error: unknown drag law `cubic`: expected one of none, linear, quadratic, quadratic-per-axis");
}

/// An empty file.
#[test]
fn empty_file() {
    insta::assert_snapshot!(file("empty_file", b"", &[]), @"error: config `bad.toml`: the file is empty");
}

/// A file of blanks only.
#[test]
fn blank_file() {
    insta::assert_snapshot!(file("blank_file", b"  \n\n", &[]), @"error: config `bad.toml`: the file is empty");
}

/// A file that is not UTF-8 text.
#[test]
fn non_utf8_file() {
    insta::assert_snapshot!(file("non_utf8_file", NON_UTF8, &[]), @"error: config `bad.toml`: not UTF-8 text: byte 0xe9 at line 2, column 6 (save the file as UTF-8)");
}

/// A file that does not exist.
#[test]
fn missing_file() {
    insta::assert_snapshot!(flags("missing_file", &["--config", "no-such-file.toml"]), @"error: config `no-such-file.toml`: cannot read it: No such file or directory (os error 2)");
}

/// dt = 0.
#[test]
fn zero_dt() {
    insta::assert_snapshot!(flags("zero_dt", &["--dt", "0"]), @"error: invalid `dt` = 0: must be greater than 0");
}

/// dt < 0.
#[test]
fn negative_dt() {
    insta::assert_snapshot!(flags("negative_dt", &["--dt", "-0.001"]), @"error: invalid `dt` = -0.001: must be greater than 0");
}

/// NaN as a flag.
#[test]
fn nan_dt_flag() {
    insta::assert_snapshot!(flags("nan_dt_flag", &["--dt", "NaN"]), @"error: invalid `dt` = NaN: must be a finite number");
}

/// Infinity as a flag.
#[test]
fn infinite_duration_flag() {
    insta::assert_snapshot!(flags("infinite_duration_flag", &["--duration", "inf"]), @"error: invalid `duration` = inf: must be a finite number");
}

/// dt larger than the duration.
#[test]
fn dt_longer_than_duration() {
    insta::assert_snapshot!(flags("dt_longer_than_duration", &["--dt", "2", "--duration", "1"]), @"error: invalid `dt` = 2: must not exceed the duration (1 s)");
}

/// 10^9 steps of 1 ms: beyond the step budget.
#[test]
fn duration_beyond_step_budget() {
    insta::assert_snapshot!(flags("duration_beyond_step_budget", &["--duration", "1e6"]), @"error: invalid `duration` = 1000000: needs 1e9 steps of dt = 0.001 s, more than the budget of 20000000 steps (shorten the run or raise dt)");
}

/// A step so small that the count is beyond the budget.
#[test]
fn tiny_dt_beyond_step_budget() {
    insta::assert_snapshot!(flags("tiny_dt_beyond_step_budget", &["--dt", "1e-300"]), @"error: invalid `duration` = 10: needs 9.999999999999999e300 steps of dt = 1e-300 s, more than the budget of 20000000 steps (shorten the run or raise dt)");
}

/// A word where a number is expected (clap).
#[test]
fn dt_not_a_number() {
    insta::assert_snapshot!(flags("dt_not_a_number", &["--dt", "fast"]), @"error: invalid value 'fast' for '--dt <S>': invalid float literal");
}

/// Negative forward speed.
#[test]
fn negative_speed() {
    insta::assert_snapshot!(flags("negative_speed", &["--scenario", "forward", "--speed", "-5"]), @"error: invalid `speed` = -5: must be 0 or greater");
}

/// Negative rotor inertia.
#[test]
fn negative_jr_flag() {
    insta::assert_snapshot!(flags("negative_jr_flag", &["--jr", "-0.0045"]), @"error: invalid `jr` = -0.0045: must be 0 or greater");
}

/// NaN motor time constant.
#[test]
fn nan_tau_m_flag() {
    insta::assert_snapshot!(flags("nan_tau_m_flag", &["--tau-m", "nan"]), @"error: invalid `tau_m` = NaN: must be a finite number");
}

/// Thrust-to-weight of exactly 1.
#[test]
fn thrust_to_weight_one_flag() {
    insta::assert_snapshot!(flags("thrust_to_weight_one_flag", &["--thrust-to-weight", "1"]), @"error: invalid `thrust_to_weight` = 1: must be greater than 1 (or `none`), else the vehicle cannot hover");
}

/// Neither a number nor none (flag).
#[test]
fn thrust_to_weight_word_flag() {
    insta::assert_snapshot!(flags("thrust_to_weight_word_flag", &["--thrust-to-weight", "lots"]), @"error: invalid value 'lots' for '--thrust-to-weight <RATIO|none>': invalid `thrust_to_weight` = lots: must be a number greater than 1 or `none`");
}

/// Derivative filter N = 0.
#[test]
fn zero_filter_n() {
    insta::assert_snapshot!(flags("zero_filter_n", &["--derivative", "error", "--filter-n", "0"]), @"error: invalid `filter_n` = 0: must be greater than 0");
}

/// Sample rate 0 Hz.
#[test]
fn zero_sample_rate() {
    insta::assert_snapshot!(flags("zero_sample_rate", &["--timing", "0"]), @"error: invalid `sample_rate_hz` = 0: must be greater than 0");
}

/// A sample period that is not a whole number of steps.
#[test]
fn sample_period_not_multiple_of_dt() {
    insta::assert_snapshot!(flags("sample_period_not_multiple_of_dt", &["--timing", "333"]), @"error: invalid `sample_rate_hz` = 333: the sample period must be a whole multiple of dt = 0.001 s");
}

/// Unknown frame.
#[test]
fn unknown_frame_flag() {
    insta::assert_snapshot!(flags("unknown_frame_flag", &["--frame", "quad"]), @"error: unknown frame `quad`: expected one of plus, cross, hexa-plus, hexa-x, octa-plus, octa-x");
}

/// Unknown scenario.
#[test]
fn unknown_scenario_flag() {
    insta::assert_snapshot!(flags("unknown_scenario_flag", &["--scenario", "loop"]), @"error: unknown scenario `loop`: expected one of hover, roll45, pitch45, yaw45, diag45, forward, forward-diag");
}

/// Unknown integrator.
#[test]
fn unknown_integrator_flag() {
    insta::assert_snapshot!(flags("unknown_integrator_flag", &["--integrator", "rk5"]), @"error: unknown integrator `rk5`: expected one of euler, semi-implicit, rk4, dopri5");
}

/// Unknown model.
#[test]
fn unknown_model_flag() {
    insta::assert_snapshot!(flags("unknown_model_flag", &["--model", "exact"]), @"error: unknown model `exact`: expected one of paper, reference");
}

/// Unknown derivative mode.
#[test]
fn unknown_derivative_flag() {
    insta::assert_snapshot!(flags("unknown_derivative_flag", &["--derivative", "both"]), @"error: unknown derivative mode `both`: expected one of measurement, error");
}

/// Unknown collective law.
#[test]
fn unknown_collective_flag() {
    insta::assert_snapshot!(flags("unknown_collective_flag", &["--collective", "hover"]), @"error: unknown collective `hover`: expected one of constant, altitude-hold");
}

/// A switch that is neither on nor off.
#[test]
fn bad_switch_flag() {
    insta::assert_snapshot!(flags("bad_switch_flag", &["--c9", "maybe"]), @"error: invalid value 'maybe' for '--c9 <on|off>': expected on or off, got `maybe`");
}

/// A flag that does not exist.
#[test]
fn unknown_flag() {
    insta::assert_snapshot!(flags("unknown_flag", &["--mass", "1.0"]), @"error: unexpected argument '--mass' found");
}

/// A replay setting given to simulate.
#[test]
fn replay_key_in_a_simulate_config() {
    insta::assert_snapshot!(file("replay_key_in_a_simulate_config", b"[initial]\nposition = [0, 0, 10]\n", &[]), @"error: `initial` does not apply to `simulate`");
}
