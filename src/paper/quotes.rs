//! Every passage of the paper the crate cites, verbatim (the extraction's LaTeX kept),
//! each with its section and line, each defined once; [`all`] lists them for the check
//! against the paper's text ([`crate::paper::check_quote`]) and for the test that no
//! passage is defined twice.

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
const TRANSLATION_FORCES: &str = "2.4 External forces, torques, and aerodynamic effects";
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

/// Table 1: m.
pub const TABLE1_MASS: Quote = q("m 0.841 Kg", FRAME_PARAMETERS, 328);

/// Table 1: L.
pub const TABLE1_L: Quote = q("L 30 Cm", FRAME_PARAMETERS, 329);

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

/// Table 1: K_dz.
pub const TABLE1_KDZ: Quote = q("kdz 0.4044 kg/m", FRAME_PARAMETERS, 337);

/// Table 3: the roll gains.
pub const TABLE3_ROLL: Quote = q("Roll 0.2082 0.01214 0.7931", FRAME_PARAMETERS, 350);

/// Table 3: the pitch gains.
pub const TABLE3_PITCH: Quote = q("Pitch 0.2082 0.01214 0.7931", FRAME_PARAMETERS, 351);

/// Table 3: the yaw gains.
pub const TABLE3_YAW: Quote = q("Yaw 0.0507 0.00296 0.1933", FRAME_PARAMETERS, 352);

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

/// The convention-fixing equations and sentences (read by the convention search).
pub mod conventions {
    use super::*;

    /// Eq 10, the residual speed.
    pub const EQ10: Quote = q(
        r"$$\Omega_r = -\Omega_1 + \Omega_2 - \Omega_3 + \Omega_4 \tag{10}$$",
        ROTATIONAL,
        105,
    );

    /// Section 2.1: which blades spin which way.
    pub const SPIN_SENTENCE: Quote = q(
        r"Blades 2 and 4 rotate with angular velocities of $\Omega_2$ and $\Omega_4$ in the counter-clockwise direction, while blades 1 and 3 rotate with angular velocities of $\Omega_1$ and $\Omega_3$ in the clockwise direction",
        KINEMATIC,
        40,
    );

    /// Eq 18, the cross roll moment.
    pub const EQ18: Quote = q(
        r"$$M_{\phi} = (F_4 + F_3 - F_1 - F_2)L / \sqrt{2} = = (\Omega_4^2 + \Omega_3^2 - \Omega_1^2 - \Omega_2^2)LK_f / \sqrt{2}$$",
        CROSS,
        160,
    );

    /// Eq 19, the cross pitch moment (printed as Eq 18).
    pub const EQ19: Quote = q(
        r"$$M_{\theta} = (F_4 + F_3 - F_1 - F_2)L / \sqrt{2} = = (\Omega_4^2 + \Omega_3^2 - \Omega_1^2 - \Omega_2^2)LK_f / \sqrt{2}$$",
        CROSS,
        170,
    );

    /// Eq 20, the cross yaw moment.
    pub const EQ20: Quote = q(
        r"$$M_{\varphi} = M_1 - M_2 + M_3 - M_4 =$$ = $K_H \left( \Omega_1^2 - \Omega_2^2 + \Omega_3^2 - \Omega_4^2 \right)$ (20)",
        CROSS,
        175,
    );

    /// Eq 21, the cross M_B (its three rows).
    pub const EQ21: Quote = q(
        r"\left(\Omega_{4}^{2} + \Omega_{3}^{2} - \Omega_{1}^{2} - \Omega_{2}^{2}\right) LK_{f} / \sqrt{2} \\ \left(\Omega_{3}^{2} + \Omega_{2}^{2} - \Omega_{1}^{2} - \Omega_{4}^{2}\right) LK_{f} / \sqrt{2} \\ \left(\Omega_{1}^{2} - \Omega_{2}^{2} + \Omega_{3}^{2} - \Omega_{4}^{2}\right) K_{H}",
        CROSS,
        181,
    );

    /// Eq 22, the cross inputs u1..u4.
    pub const EQ22: Quote = q(
        r"$$u_{1} = \left(\Omega_{1}^{2} + \Omega_{2}^{2} + \Omega_{3}^{2} + \Omega_{4}^{2}\right)K_{f} \text{ throttle control}$$ $$u_{2} = \left(\Omega_{3}^{2} + \Omega_{2}^{2} - \Omega_{1}^{2} - \Omega_{4}^{2}\right)LK_{f} / \sqrt{2} \text{ roll control}$$ $$u_{3} = \left(\Omega_{4}^{2} + \Omega_{3}^{2} - \Omega_{1}^{2} - \Omega_{2}^{2}\right)LK_{f} / \sqrt{2} \text{ pitch control}$$ $$u_{4} = \left(\Omega_{1}^{2} - \Omega_{2}^{2} + \Omega_{3}^{2} - \Omega_{4}^{2}\right)K_{H} \text{ yaw control}$$",
        CROSS,
        186,
    );

    /// Eq 23, the cross motor mix (five rows, the first with three entries).
    pub const EQ23: Quote = q(
        r"= \frac{1}{4} \begin{bmatrix} \frac{1}{K_{f}} & -\frac{\sqrt{2}}{LK_{f}} & \frac{1}{K_{H}} \\ \frac{1}{K_{f}} & -\frac{\sqrt{2}}{LK_{f}} & \frac{\sqrt{2}}{LK_{f}} & -\frac{1}{K_{H}} \\ \frac{1}{K_{f}} & \frac{\sqrt{2}}{LK_{f}} & \frac{\sqrt{2}}{LK_{f}} & \frac{1}{K_{H}} \\ \frac{1}{K_{f}} & \frac{\sqrt{2}}{LK_{f}} & -\frac{\sqrt{2}}{LK_{f}} & \frac{1}{K_{H}} \\ \frac{1}{K_{f}} & \frac{\sqrt{2}}{LK_{f}} & -\frac{\sqrt{2}}{LK_{f}} & -\frac{1}{K_{H}} \end{bmatrix}",
        CROSS,
        199,
    );

    /// Results: the cross roll recipe.
    pub const CROSS_ROLL_RECIPE: Quote = q(
        r"if we want the quadcopter to roll to the right, we will raise the speeds of motors#3 and #4 while decreasing the speeds of motors#1 and #2 and vice versa.",
        RESULTS,
        382,
    );

    /// Results: the cross pitch recipe ("the same idea").
    pub const CROSS_PITCH_RECIPE: Quote = q(
        "The same idea applies to forward and backward movement (pitching).",
        RESULTS,
        382,
    );

    /// Results: the cross yaw recipe ("the same as in the plus").
    pub const CROSS_YAW_RECIPE: Quote = q(
        "The (yawing) is the same as in the plus quadcopter.",
        RESULTS,
        382,
    );

    /// Eq 24, the plus roll moment.
    pub const EQ24: Quote = q(
        r"$$M_{\phi} = (F_4 - F_2)L = (\Omega_4^2 - \Omega_2^2)LK_f$$",
        PLUS,
        208,
    );

    /// Eq 25, the plus pitch moment.
    pub const EQ25: Quote = q(
        r"$$M_{\theta} = \left(F_3 - F_1\right)L = \left(\Omega_3^2 - \Omega_1^2\right)LK_f \tag{25}$$",
        PLUS,
        218,
    );

    /// Eq 26, the plus yaw moment.
    pub const EQ26: Quote = q(
        r"$$M_{\varphi} = M_1 - M_2 + M_3 - M_4 = K_H \left(\Omega_1^2 - \Omega_2^2 + \Omega_3^2 - \Omega_4^2\right)$$",
        PLUS,
        222,
    );

    /// Eq 27, the plus M_B (its three rows).
    pub const EQ27: Quote = q(
        r"\left(\Omega_{4}^{2} - \Omega_{2}^{2}\right) L K_{f} \\ \left(\Omega_{3}^{2} - \Omega_{1}^{2}\right) L K_{f} \\ K_{H} \left(\Omega_{1}^{2} - \Omega_{2}^{2} + \Omega_{3}^{2} - \Omega_{4}^{2}\right)",
        PLUS,
        227,
    );

    /// Eqs 28–29, the plus inputs u1..u4 (the u-lines).
    pub const EQ29: Quote = q(
        r"u_{1} &= K_{f} \left( \Omega_{1}^{2} + \Omega_{2}^{2} + \Omega_{3}^{2} + \Omega_{4}^{2} \right) altitude \\ u_{2} &= LK_{f} \left( \Omega_{4}^{2} - \Omega_{2}^{2} \right) roll attitude \\ u_{3} &= LK_{f} \left( \Omega_{1}^{2} - \Omega_{3}^{2} \right) pitch attitude \\ u_{4} &= K_{H} \left( \Omega_{1}^{2} - \Omega_{2}^{2} + \Omega_{3}^{2} - \Omega_{4}^{2} \right) yaw attitude",
        PLUS,
        232,
    );

    /// Eq 30, the plus mixer (three rotors on the left side).
    pub const EQ30: Quote = q(
        r"\begin{bmatrix} \Omega_{1}^{2} \\ \Omega_{2}^{2} \\ \Omega_{4}^{2} \end{bmatrix} = \frac{1}{4} \begin{bmatrix} \frac{1}{k_{f}} & 0 & \frac{1}{Lk_{f}} & \frac{1}{k_{H}} \\ 0 & -\frac{1}{Lk_{f}} & 0 & -\frac{1}{k_{H}} \\ \frac{1}{k_{f}} & 0 & -\frac{1}{Lk_{f}} & \frac{1}{k_{H}} \\ \frac{1}{k_{f}} & \frac{1}{Lk_{f}} & 0 & -k_{H} \end{bmatrix}",
        PLUS,
        232,
    );

    /// Results: the plus roll recipe.
    pub const PLUS_ROLL_RECIPE: Quote = q(
        "to turn the plus-quadcopter to the right (rolling), the speed of motor #3 is increased while the speed of motor #1 is decreased (Figure 2A), and vice versa if it is turned to the left.",
        RESULTS,
        382,
    );

    /// Results: the plus pitch recipe ("the same concept").
    pub const PLUS_PITCH_RECIPE: Quote = q(
        "The same concept can be applied to forward and backward move-ment (pitching).",
        RESULTS,
        382,
    );

    /// Results: the plus yaw recipe.
    pub const PLUS_YAW_RECIPE: Quote = q(
        "Rotating the quadcopter around itself (yawing) is produced by increasing the speeds of motors #4 and #2 and reducing the speeds of motors #1 and #3 or vice versa.",
        RESULTS,
        382,
    );

    /// Section 2.1: the rotor-order sentence.
    pub const ORDER_SENTENCE: Quote = q(
        "Notice that the linear movement of the quadcopter as the actuators from 1 to 4 are forward, backward, left and right, and level.",
        KINEMATIC,
        40,
    );
}

/// The claims the audit tests, and the descriptions of results read off them.
pub mod claims {
    use super::*;

    const PID: &str = "PID Control system";
    const INTRODUCTION: &str = "1. Introduction";

    /// C1: yaw coupling in the plus frame.
    pub const YAW_COUPLING: Quote = q(
        "The plus-configuration creates a yaw moment when a pitch or roll control input is supplied using multi-rotor controls; however, the cross-configuration decouples pitch and roll control from yaw.",
        ABSTRACT,
        3,
    );
    /// C2: the plus frame's instability, Ω_r small in the cross frame.
    pub const PLUS_INSTABILITY: Quote = q(
        "However, the plus-quad showed considerable instability while rotating with a pitch and rolling due to the self-generated residual rotation of the four rotors, which is small in the cross quadcopter, making it more maneuverability stable.",
        ABSTRACT,
        3,
    );
    /// C2: the unstable signal of the plus frame's figures.
    pub const MINOR_UNSTABLE_SIGNAL: Quote = q(
        "As shown in the above mentioned figures, a minor unstable signal is formed.",
        RESULTS,
        384,
    );
    /// C2: the cross-axis transient.
    pub const CROSS_AXIS_TRANSIENT: Quote = q(
        "The pitch transient signal is created when moving with the roll and vice versa.",
        RESULTS,
        384,
    );
    /// C3: the same energy (abstract).
    pub const SAME_ENERGY: Quote = q(
        "The obtained results showed that both quadcopters consume the same energy amount.",
        ABSTRACT,
        3,
    );
    /// C3: the same energy in every movement (conclusion).
    pub const SAME_ENERGY_EVERY_MOVEMENT: Quote = q(
        "In terms of energy consumption, as a theoretical ideal, both quadcopters consume the same amount of energy during all types of movement.",
        CONCLUSION,
        431,
    );
    /// C5: vertical drag equal, horizontal drag larger for the plus frame.
    pub const DRAG_EQUAL_AND_GREATER: Quote = q(
        "The aerodynamic analysis of the two frames showed that the drag force when rising up and down for both frames is equal. But it in both directions (pure X or Y) for the plus shape is greater than the cross frame",
        CONCLUSION,
        431,
    );
    /// C5, C11: the plus frame's larger drag costs it energy.
    pub const DRAG_COSTS_ENERGY: Quote = q(
        "However, the plus quadcopter is exposed to a greater drag force than the cross quadcopter, which requires more energy to overcome it.",
        CONCLUSION,
        431,
    );
    /// C6: the same PID for both frames (the sentence runs over a page break).
    pub const SAME_PID: Quote = q(
        "In the Simulink software, the same continuous-time PID controller was used for each quadcopter configuration, the reason is that there is no difference in the dynamic models and equations of motion, but only the difference between them lies in the mix of speeds logarithms (23",
        PID,
        314,
    );
    /// C6: the sentence's end, after the page break.
    pub const SAME_PID_END: Quote = q(
        "and 30), which can be found from the PID outputs so that PID will be the same in both configurations.",
        PID,
        318,
    );
    /// C7: the cross frame more stable (results).
    pub const MORE_STABLE: Quote = q(
        "As a result, it can be stated that the cross quadcopter is more stable in terms of motions and maneuvering than the plus quadcopter.",
        RESULTS,
        384,
    );
    /// C8: outputs identical to the inputs.
    pub const TRACKING: Quote = q(
        "A series of simulations was carried out until the best feasible combination of parameters was discovered to produce output signals that were identical to the input signals.",
        PID,
        314,
    );
    /// C9: the larger area's instability (results).
    pub const DRAG_INSTABILITY: Quote = q(
        "and the larger effective area caused confusion and instability as a result of the air impedance of the larger area.",
        RESULTS,
        380,
    );
    /// C9: "aerobic swing" (conclusion).
    pub const AEROBIC_SWING: Quote = q(
        "for the plus shape is greater than the cross frame, which causes aerobic swing.",
        CONCLUSION,
        431,
    );
    /// C10: a stable quadcopter needs a zero or very small Ω_r.
    pub const ZERO_RESIDUAL: Quote = q(
        "$\\Omega_r$  is the problem in the plus quadcopters when they pitch or roll because it is known that the most stable quadcopter has to have zero or very small residual speed.",
        ROTATIONAL,
        109,
    );
    /// C11: drag and energy as the reason for the cross frame's popularity.
    pub const POPULARITY_REASON: Quote = q(
        "This is the reason behind the cross quadcopter's supremacy and popularity over the plus one and the latter's demise from interest.",
        CONCLUSION,
        431,
    );
    /// C11: the question of the introduction.
    pub const POPULARITY_QUESTION: Quote = q(
        "why the cross-type quadcopter has become the most popular and widely produced.",
        INTRODUCTION,
        26,
    );
}

/// The text about the equations: angle names, the Earth frame, the cross-references,
/// the heading of Eq 31.
pub mod text {
    use super::*;

    const NOMENCLATURE: &str = "Nomenclature";
    const POWER_SECTION: &str = POWER;
    const METHODOLOGY: &str = "Methodology";

    /// Eq 3's legend: which angle each symbol names.
    pub const EQ3_LEGEND: Quote = q(
        r"where $\Phi$ , $\Theta$ , $\Psi$ the pitch, roll, and yaw angles, respecttively.",
        KINEMATIC,
        72,
    );
    /// The Nomenclature: Ø.
    pub const NOMENCLATURE_ROLL: Quote = q("- Ø roll angle", NOMENCLATURE, 435);
    /// The Nomenclature: Θ.
    pub const NOMENCLATURE_PITCH: Quote = q(r"- $\Theta$ pitch angle", NOMENCLATURE, 436);
    /// The Nomenclature: Ψ.
    pub const NOMENCLATURE_YAW: Quote = q(r"- $\Psi$ yaw angle", NOMENCLATURE, 437);
    /// The Earth frame's axes.
    pub const EARTH_AXES: Quote = q(
        r"the $E_{\text{frame}}$ vectors *i* (X-axis), *j* (Y-axis), and k (Z-axis) are directed north, east, and upward from the center of the earth.",
        KINEMATIC,
        55,
    );
    /// The vehicle frame aligned with the Earth frame, the body frame with the vehicle's.
    pub const FRAMES_ALIGNED: Quote = q(
        r"The axes of $V_{\mbox{\scriptsize frame}}$ are aligned with the axes of Eframe. The Fixed Body Frame (Bframe) location is also on the quadcopter's center of mass, as the $V_{\text{frame}}$ . Initially, it matches with V<sub>frame</sub>,",
        KINEMATIC,
        55,
    );
    /// Eq 16 applied to find K_f.
    pub const REF_EQ16: Quote = q("then applying Equation 16 to find", TRANSLATION_FORCES, 137);
    /// Eq 17 applied to find K_h.
    pub const REF_EQ17: Quote = q("then applying Equation 17 to find", TRANSLATION_FORCES, 148);
    /// Eqs 18–20 substituted in Eq 8.
    pub const REF_CROSS_EQ8: Quote = q(
        "By substituting Equations 18, 19, 20 in Equation 8",
        CROSS,
        179,
    );
    /// Eq 23 called the motor mix algorithm.
    pub const REF_EQ23_MIX: Quote = q(
        "Equation 23 below is called the motor mix algorithm",
        CROSS,
        197,
    );
    /// Eqs 24–26 substituted in Eq 8.
    pub const REF_PLUS_EQ8: Quote = q(
        "By substituting Equations 24,25,26 in Equation 8",
        PLUS,
        225,
    );
    /// "Equation 7" for the thrust law above Eq 34.
    pub const REF_EQ7: Quote = q(
        "Substituting Equation 7 in the above equation gives:",
        TRANSLATION,
        250,
    );
    /// "Equation 13" for the translational balance above Eq 35.
    pub const REF_EQ13: Quote = q("Equation 13 will be [14,15]:", TRANSLATION, 255);
    /// "Equation 23" for Eq 35's force vector.
    pub const REF_EQ23_FORCE: Quote = q(
        "As shown in Equation 23, the zero values in the force vector imply that there is no force in the X and Y directions",
        TRANSLATION,
        262,
    );
    /// "equation of translation motion (23)" above Eq 42.
    pub const REF_EQ23_TRANSLATION: Quote = q(
        "Applied and represent the equation of translation motion (23)",
        TRANSLATION,
        292,
    );
    /// Eqs 10, 23 and 30 as the motor mix algorithm equations.
    pub const REF_MIX_EQUATIONS: Quote = q(
        "the difference between the cross and plus quadcopter as motor mix algorithm equations (10, 23, and 30).",
        METHODOLOGY,
        356,
    );
    /// Eq 17 for the hub torque in the power section.
    pub const REF_EQ17_POWER: Quote = q(
        "the Hub torque of the rotor part with the propeller (Equation 17)",
        POWER_SECTION,
        365,
    );
    /// Eq 10 applied in the Results text.
    pub const REF_EQ10: Quote = q(
        "when Equation 10 is applied to each quadcopter",
        RESULTS,
        384,
    );
    /// Eq 31's heading: Newton's second law.
    pub const NEWTON: Quote = q(
        "Newton's second law [11] can be used to define the translational motion of a body:",
        TRANSLATION,
        237,
    );
    /// Eq 31.
    pub const EQ31: Quote = q(r"$$F_d = K_d \dot{r}^2 \tag{31}$$", TRANSLATION, 239);
    /// Eq 31's legend: F and r̈.
    pub const EQ31_LEGEND: Quote = q(
        r"*F* is the difference value between thrust force and gravity, where $\ddot{r}$ is the acceleration of the quadcopter from the earth frame",
        TRANSLATION,
        241,
    );
    /// Eq 36.
    pub const EQ36: Quote = q(r"$$F_d = K_d \dot{r}^2 \tag{36}$$", TRANSLATION, 264);
}

/// Every quote of this module.
pub fn all() -> Vec<Quote> {
    use captions::*;
    use citations::*;
    use claims::*;
    use conventions::*;
    use text::*;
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
        TABLE1_MASS,
        TABLE1_L,
        TABLE1_KH,
        TABLE1_KDZ,
        TABLE3_ROLL,
        TABLE3_PITCH,
        TABLE3_YAW,
        TABLE1_KF,
        TABLE1_JR,
        TABLE1_KD_CROSS,
        TABLE1_KD_PLUS,
        TABLE2_CROSS,
        TABLE2_PLUS,
        EQ47,
        EFFECTIVE_AREAS,
        HOVER_180_W,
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
        CROSS_LAYOUT,
        PLUS_PITCHING,
        OMEGA_R_COMPARISON,
        POWER_SAME,
        EQ10,
        SPIN_SENTENCE,
        EQ18,
        EQ19,
        EQ20,
        EQ21,
        EQ22,
        EQ23,
        CROSS_ROLL_RECIPE,
        CROSS_PITCH_RECIPE,
        CROSS_YAW_RECIPE,
        EQ24,
        EQ25,
        EQ26,
        EQ27,
        EQ29,
        EQ30,
        PLUS_ROLL_RECIPE,
        PLUS_PITCH_RECIPE,
        PLUS_YAW_RECIPE,
        ORDER_SENTENCE,
        YAW_COUPLING,
        PLUS_INSTABILITY,
        MINOR_UNSTABLE_SIGNAL,
        CROSS_AXIS_TRANSIENT,
        SAME_ENERGY,
        SAME_ENERGY_EVERY_MOVEMENT,
        DRAG_EQUAL_AND_GREATER,
        DRAG_COSTS_ENERGY,
        SAME_PID,
        SAME_PID_END,
        MORE_STABLE,
        TRACKING,
        DRAG_INSTABILITY,
        AEROBIC_SWING,
        ZERO_RESIDUAL,
        POPULARITY_REASON,
        POPULARITY_QUESTION,
        EQ3_LEGEND,
        NOMENCLATURE_ROLL,
        NOMENCLATURE_PITCH,
        NOMENCLATURE_YAW,
        EARTH_AXES,
        FRAMES_ALIGNED,
        REF_EQ16,
        REF_EQ17,
        REF_CROSS_EQ8,
        REF_EQ23_MIX,
        REF_PLUS_EQ8,
        REF_EQ7,
        REF_EQ13,
        REF_EQ23_FORCE,
        REF_EQ23_TRANSLATION,
        REF_MIX_EQUATIONS,
        REF_EQ17_POWER,
        REF_EQ10,
        NEWTON,
        EQ31,
        EQ31_LEGEND,
        EQ36,
    ]
}
