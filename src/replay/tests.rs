use super::*;

fn table(text: &str) -> Result<InputTable> {
    parse_csv(text, "in.csv", InputKind::RotorSpeeds, 4)
}

#[test]
fn parses_columns_by_name_and_holds() {
    let t = table(
        "omega_2_rad_s, t_s,omega_1_rad_s,omega_3_rad_s,omega_4_rad_s,note\n2,0,1,3,4,x\n20,1,10,30,40,y\n",
    )
    .unwrap();
    assert_eq!(t.times, vec![0.0, 1.0]);
    assert_eq!(t.row(1), &[10.0, 20.0, 30.0, 40.0]);
    let mut out = [0.0; 4];
    t.eval(0.5, Hold::Linear, false, &mut out);
    assert_eq!(out, [5.5, 11.0, 16.5, 22.0]);
    t.eval(0.999, Hold::Zoh, false, &mut out);
    assert_eq!(out, [1.0, 2.0, 3.0, 4.0]);
    t.eval(1.0, Hold::Zoh, false, &mut out);
    assert_eq!(out[0], 10.0);
    t.eval(1.0, Hold::Zoh, true, &mut out);
    assert_eq!(out[0], 1.0);
    t.eval(7.0, Hold::Linear, false, &mut out);
    assert_eq!(out[0], 10.0);
}

#[test]
fn errors_name_line_and_column() {
    let cases = [
        ("", "line 1, column 1"),
        ("t_s,omega_1_rad_s\n0,1\n", "line 1, column 3"),
        (
            "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,3,4\n0.1,1,2,x,4\n",
            "line 3, column 4",
        ),
        (
            "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,3,4\n0.2,1,2,3,4\n0.1,1,2,3,4\n",
            "line 4, column 1",
        ),
        (
            "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,3\n",
            "line 2, column 5",
        ),
        (
            "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n",
            "line 2, column 1",
        ),
        (
            "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,3,4\n\n1,1,2,3,4\n",
            "line 3, column 1",
        ),
        (
            "t_s,omega_1_rad_s,omega_2_rad_s,omega_3_rad_s,omega_4_rad_s\n0,1,2,NaN,4\n",
            "line 2, column 4",
        ),
    ];
    for (text, want) in cases {
        let msg = table(text).unwrap_err().to_string();
        assert!(msg.contains(want), "{text:?}: {msg}");
    }
}
