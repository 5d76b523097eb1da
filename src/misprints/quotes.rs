//! The paper's words the checks rest on, verbatim (the extraction's LaTeX kept), each
//! with its section and line; [`quotes`] lists them all for the check against the
//! paper's text ([`crate::paper::check_quote`]).

use crate::paper::Quote;

const fn q(text: &'static str, section: &'static str, line: u32) -> Quote {
    Quote {
        text,
        section,
        line,
    }
}

const ABSTRACT: &str = "Abstract";
const KINEMATIC: &str = "2.1 Kinematic model";
const ROTATIONAL: &str = "2.3 Rotational motions";
const CROSS: &str = "3. Cross-quadcopter configuration";
const PLUS: &str = "Plus-quadcopter configuration";
const TRANSLATION: &str = "Translational motions";
const FRAME_PARAMETERS: &str = "Frame parameters";
const POWER: &str = "Power consumption";
const RESULTS: &str = "4. Results";
const CONCLUSION: &str = "5. Conclusion";

/// The body axes (section 2.1).
pub const BODY_AXES: Quote = q(
    "The X-axis points out the nose of the fuselage in every quadcopter location, the Y-axis points out the left side, and the Z-axis points to the top.",
    KINEMATIC,
    55,
);

/// Eq 4.
pub const EQ4: Quote = q(
    r"$$JW + W \times JW + M_G = M_B - M_d \tag{4}$$",
    ROTATIONAL,
    82,
);

/// Eq 4's legend: Ẇ is the angular acceleration.
pub const EQ4_LEGEND_W_DOT: Quote = q(
    r"where J is the quadcopter's inertia matrix in (kg·m<sup>2</sup>), $\dot{W}$ is the angular acceleration matrix",
    ROTATIONAL,
    84,
);

/// Eq 4's legend: the drag moment.
pub const EQ4_LEGEND_DRAG_MOMENT: Quote = q(
    "and MD is the drag moment caused by air friction.",
    ROTATIONAL,
    84,
);

/// The cross frame's roll axis.
pub const CROSS_ROLL_AXIS: Quote = q(
    r"There is a rolling moment $(M_0)$ about X-axis, as shown in Figure 5.",
    CROSS,
    158,
);

/// The cross frame's pitch axis, above Eq 19.
pub const CROSS_PITCH_AXIS: Quote = q(
    r"Similarly, the pitching moment $M_{\theta}$ about the X-axis can be obtained as follow:",
    CROSS,
    168,
);

/// The cross frame's yaw axis.
pub const CROSS_YAW_AXIS: Quote = q(
    r"generate the yawing torque $M_{\varphi}$ in the body frame around the Z-axis.",
    CROSS,
    173,
);

/// The plus frame's roll axis.
pub const PLUS_ROLL_AXIS: Quote = q(
    r"there was the rolling moment $M_c$ about X-axis",
    PLUS,
    204,
);

/// The plus frame's pitch axis.
pub const PLUS_PITCH_AXIS: Quote = q(
    "Following the same way as in the cross-quadcopter, the pitching moment about Y-axis can be obtained as follows:",
    PLUS,
    216,
);

/// The plus frame's yaw axis.
pub const PLUS_YAW_AXIS: Quote = q(
    r"generate the yawing torque $(M_{\varphi})$ in the body frame around the Z-axis.",
    PLUS,
    220,
);

/// Eq 37.
pub const EQ37: Quote = q(
    r"$$K_d = \frac{1}{2}\rho C_D A \tag{37}$$",
    TRANSLATION,
    268,
);

/// Eq 38's introduction ("substituting each term").
pub const EQ38_INTRO: Quote = q(
    "Going back to Equation 2 and substituting each term with its corresponding will get:",
    TRANSLATION,
    279,
);

/// Eq 38's four-row angular acceleration.
pub const EQ38_ACCELERATION: Quote = q(
    r"\begin{bmatrix} \ddot{\varphi}\\ \ddot{\theta}\\ \ddot{\psi}\\ \ddot{\psi} \end{bmatrix}",
    TRANSLATION,
    281,
);

/// Eq 38's stray term and right side.
pub const EQ38_TAIL: Quote = q(
    r"+ \begin{bmatrix} p\\ q\\ r \end{bmatrix} + \begin{bmatrix} 0\\ 0\\ J_r \Omega \end{bmatrix} = \begin{bmatrix} lu_2\\ lu_3\\ u_1 \end{bmatrix}$$",
    TRANSLATION,
    281,
);

/// Table 1: K_H.
pub const TABLE1_KH: Quote = q(
    "K <sub>H</sub> 1.3858*10 <sup>-6</sup> N.m.s <sup>2</sup>",
    FRAME_PARAMETERS,
    330,
);

/// Table 1: K_f.
pub const TABLE1_KF: Quote = q(
    r"K <sub>f</sub> $1.3328*10^{-5}$ N.s <sup>2</sup>",
    FRAME_PARAMETERS,
    331,
);

/// Table 1: J_r.
pub const TABLE1_JR: Quote = q(r"Jr $0.0045 \text{ kg.m}^2$", FRAME_PARAMETERS, 332);

/// Table 1: the cross frame's horizontal drag constant.
pub const TABLE1_KD_CROSS: Quote = q("Cross quad 0.1040 kg/m", FRAME_PARAMETERS, 333);

/// Table 1: the plus frame's horizontal drag constant.
pub const TABLE1_KD_PLUS: Quote = q("plus quad 0.1465 kg/m", FRAME_PARAMETERS, 335);

/// Table 2: the cross frame's inertias.
pub const TABLE2_CROSS: Quote = q("Cross 0.01121 0.01114 0.02179", FRAME_PARAMETERS, 342);

/// Table 2: the plus frame's inertias.
pub const TABLE2_PLUS: Quote = q("Plus 0.01105 0.01111 0.02179", FRAME_PARAMETERS, 344);

/// Eq 47.
pub const EQ47: Quote = q(r"$$P = M_i \times \Omega_i \tag{47}$$", POWER, 367);

/// The Results text's effective areas.
pub const EFFECTIVE_AREAS: Quote = q(
    r"the effective area of air repelling when traveling in the X or Y direction of the cross quadcopter was $0.0091 \text{ m}^2$ , which is less in comparison to the plus quadcopter ( $0.01356 \text{ m}^2$ )",
    RESULTS,
    380,
);

/// The 180 W of the Results text.
pub const HOVER_180_W: Quote = q(
    "Also, Figure 17 shows that when quads over are stable, the power of the collective speed is equal to 180 Watts for the two types.",
    RESULTS,
    386,
);

/// The abstract: Ω_r "small" in the cross frame.
pub const ABSTRACT_OMEGA_R_SMALL: Quote = q(
    "due to the self-generated residual rotation of the four rotors, which is small in the cross quadcopter",
    ABSTRACT,
    3,
);

/// The Results text: Ω_r "bigger" in the plus frame.
pub const RESULTS_OMEGA_R_BIGGER: Quote = q(
    "which is bigger in the plus quadcopter than in the cross one",
    RESULTS,
    384,
);

/// The conclusion: Ω_r "absent" in the cross frame.
pub const CONCLUSION_OMEGA_R_ABSENT: Quote = q(
    "the cross quadcopter has been proven to be more stable in maneuvering due to the absence of residual rotational velocity.",
    CONCLUSION,
    431,
);

/// The conclusion: the same frame in two forms.
pub const CONCLUSION_SAME_FRAME: Quote = q(
    "If we take the same frame and make it once in the form cross and once in the form of a plus",
    CONCLUSION,
    431,
);

/// The conclusion: the axes turned by 45°.
pub const CONCLUSION_45_DEGREES: Quote = q(
    "1- In the plus quadcopter, the body frame axes (X and Y) are parallel to the arms, while in the configuration cross, they are at a 45-degree angle.",
    CONCLUSION,
    427,
);

/// Figure captions, by figure.
pub mod captions {
    use super::*;

    /// Figure 2.
    pub const FIG2: Quote = q(
        "Figure 2. A- Plus quadcopter, B- Cross quadcopter, and Cillustration coordinate frames",
        KINEMATIC,
        53,
    );
    /// Figure 7.
    pub const FIG7: Quote = q(
        "Figure 7. plus and cross quadcopter flow trajectories",
        TRANSLATION,
        277,
    );
    /// Figure 10.
    pub const FIG10: Quote = q(
        "Figure 10. The designedSimulink calculates and compares the energy consumed for each quadcopter",
        POWER,
        374,
    );
    /// Figure 11.
    pub const FIG11: Quote = q("Figure 11. Plus quadcopter pitching response", RESULTS, 391);
    /// Figure 12.
    pub const FIG12: Quote = q("Figure 12.Plus-quadcopter rolling response", RESULTS, 396);
    /// Figure 13.
    pub const FIG13: Quote = q("Figure 13. Plus-quadcopter yawing response", RESULTS, 401);
    /// Figure 14.
    pub const FIG14: Quote = q(
        "Figure 14. Cross-quadcopter pitching response",
        RESULTS,
        406,
    );
    /// Figure 15.
    pub const FIG15: Quote = q("Figure 15. Cross-quadcopter rolling response", RESULTS, 411);
    /// Figure 16.
    pub const FIG16: Quote = q("Figure 16. Cross-quadcopter yawing response", RESULTS, 416);
    /// Figure 17.
    pub const FIG17: Quote = q(
        "Figure 17.The predicted power consumption for the cross and quadcopters",
        RESULTS,
        421,
    );
}

/// The Results text's sentences that cite figures.
pub mod citations {
    use super::*;

    /// Figure 7, the flow.
    pub const FLOW: Quote = q(
        "But the difference is between each of the two frames due to the difference in the area and angle of air repelling (see Figure 7).",
        RESULTS,
        378,
    );
    /// Figure 2A, the plus roll recipe.
    pub const PLUS_LAYOUT: Quote = q(
        "the speed of motor #1 is decreased (Figure 2A)",
        RESULTS,
        382,
    );
    /// Figure 2B, the cross frame.
    pub const CROSS_LAYOUT: Quote = q("Figure 2B shows the cross quadcopter", RESULTS, 382);
    /// Figures 10 and 11, plus pitching.
    pub const PLUS_PITCHING: Quote = q(
        "For example, Figures 10 and 11 of the plus quadcopter show this when it is pitching.",
        RESULTS,
        384,
    );
    /// Figures 12 and 13, Ω_r bigger in the plus frame than in the cross.
    pub const OMEGA_R_COMPARISON: Quote = q(
        r"This signal is caused by the formation of $\Omega_r$ , which is bigger in the plus quadcopter than in the cross one, as shown in Figures 12 and 13, for the same frame, constants, and control system.",
        RESULTS,
        384,
    );
    /// Figures 14–16, the power.
    pub const POWER_SAME: Quote = q(
        "Regardless of the pitch, roll, and yaw trim settings, the necessary power at all speeds is the same, as illustrated in Figures 14-16.",
        RESULTS,
        386,
    );
}

/// Every quote of the misprint checks.
pub fn quotes() -> Vec<Quote> {
    use captions::*;
    use citations::*;
    vec![
        BODY_AXES,
        EQ4,
        EQ4_LEGEND_W_DOT,
        EQ4_LEGEND_DRAG_MOMENT,
        CROSS_ROLL_AXIS,
        CROSS_PITCH_AXIS,
        CROSS_YAW_AXIS,
        PLUS_ROLL_AXIS,
        PLUS_PITCH_AXIS,
        PLUS_YAW_AXIS,
        EQ37,
        EQ38_INTRO,
        EQ38_ACCELERATION,
        EQ38_TAIL,
        TABLE1_KH,
        TABLE1_KF,
        TABLE1_JR,
        TABLE1_KD_CROSS,
        TABLE1_KD_PLUS,
        TABLE2_CROSS,
        TABLE2_PLUS,
        EQ47,
        EFFECTIVE_AREAS,
        HOVER_180_W,
        ABSTRACT_OMEGA_R_SMALL,
        RESULTS_OMEGA_R_BIGGER,
        CONCLUSION_OMEGA_R_ABSENT,
        CONCLUSION_SAME_FRAME,
        CONCLUSION_45_DEGREES,
        FIG2,
        FIG7,
        FIG10,
        FIG11,
        FIG12,
        FIG13,
        FIG14,
        FIG15,
        FIG16,
        FIG17,
        FLOW,
        PLUS_LAYOUT,
        CROSS_LAYOUT,
        PLUS_PITCHING,
        OMEGA_R_COMPARISON,
        POWER_SAME,
    ]
}
