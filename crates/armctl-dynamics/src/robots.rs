//! Built-in robots, each with its source: the PUMA 560 and the Stanford arm
//! of Corke's Robotics Toolbox (RTB), the Li–Han 3-DOF arm derived from the
//! PUMA, a planar 2R arm with a textbook closed form, and the UR5 and Panda
//! of `example-robot-data` (URDFs embedded in the library, see `urdf/README.md`).
//!
//! Every number here is in SI units; the few published in inches or degrees
//! are converted at this edge by [`inches`] and [`degrees`]. Where a published
//! table is physically inconsistent (an inertia violating the triangle
//! inequality, a centre of mass ten times outside the link) the value used and
//! the reason are given next to it and in `docs/robots.md`.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::units::{degrees, inches};
use crate::{DhConvention, DhLink, Inertia, JointLimits, JointType, Model, ModelBuilder, ModelError};

/// Drive-train data of one joint, kept separate from the rigid body
/// (Corke's Robotics Toolbox `Jm`, `G`, `B`, `Tc`).
///
/// The rigid-body models returned by this module never include these terms;
/// a plant that wants the armature adds `Jm·G²` to the diagonal of M(q) and
/// the friction `G·(B·G·q̇ + Tc)` on the joint side itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveData {
    /// Motor rotor inertia (kg m², motor side).
    pub rotor_inertia: f64,
    /// Gear ratio (motor turns per joint turn; sign as in RTB).
    pub gear_ratio: f64,
    /// Viscous friction (N m s/rad, motor side).
    pub viscous: f64,
    /// Coulomb friction (N m, motor side) for positive, negative motion.
    pub coulomb: (f64, f64),
}

impl DriveData {
    /// Rotor inertia reflected to the joint side, `Jm·G²` (kg m²): the
    /// armature RTB adds to the diagonal of the joint-space inertia.
    pub fn reflected_inertia(&self) -> f64 {
        self.rotor_inertia * self.gear_ratio * self.gear_ratio
    }
}

/// Names of all built-ins, as [`by_name`] accepts them.
pub const BUILT_IN: &[&str] = &["puma560", "stanford", "li_han_3dof", "planar_2r", "ur5", "panda"];

/// The UR5 URDF shipped with this crate (`urdf/ur5.urdf`, from
/// `example-robot-data` 6.0.0, BSD licence), embedded in the library.
pub const UR5_URDF: &str = include_str!("../urdf/ur5.urdf");

/// The Franka Emika Panda URDF shipped with this crate (`urdf/panda.urdf`,
/// from `example-robot-data` 6.0.0, Apache-2.0), embedded in the library.
pub const PANDA_URDF: &str = include_str!("../urdf/panda.urdf");

/// Universal Robots UR5 from the embedded [`UR5_URDF`]: 6 revolute joints,
/// gravity (0, 0, −9.81) m/s², tip `tool0` (the flange). The same model as
/// `Model::from_urdf_file("urdf/ur5.urdf")`, without reading a file.
pub fn ur5() -> Model {
    Model::from_urdf_str(UR5_URDF)
        .and_then(|m| m.with_tip("tool0"))
        .expect("the embedded UR5 URDF is valid (tested in tests/robots.rs)")
}

/// Franka Emika Panda from the embedded [`PANDA_URDF`]: a tree of 7 arm
/// joints and two independent prismatic finger joints (the URDF `mimic` tag
/// is ignored, as Pinocchio does), gravity (0, 0, −9.81) m/s², tip
/// `panda_hand` (the file's default tip would be a finger).
pub fn panda() -> Model {
    Model::from_urdf_str(PANDA_URDF)
        .and_then(|m| m.with_tip("panda_hand"))
        .expect("the embedded Panda URDF is valid (tested in tests/robots.rs)")
}

/// A built-in robot by name (every entry of [`BUILT_IN`]; `planar_2r` with
/// [`PLANAR_2R_DEFAULT`]). An unknown name is a [`ModelError::Invalid`]
/// listing the built-ins.
pub fn by_name(name: &str) -> Result<Model, ModelError> {
    match name {
        "puma560" => Model::from_dh("puma560", &puma560_dh(), DhConvention::Standard),
        "stanford" => Model::from_dh("stanford", &stanford_dh(), DhConvention::Standard),
        "li_han_3dof" => Model::from_dh("li_han_3dof", &li_han_3dof_dh(), DhConvention::Standard),
        "planar_2r" => {
            let (l1, l2, m1, m2) = PLANAR_2R_DEFAULT;
            try_planar_2r(l1, l2, m1, m2)
        }
        "ur5" => Model::from_urdf_str(UR5_URDF)?.with_tip("tool0"),
        "panda" => Model::from_urdf_str(PANDA_URDF)?.with_tip("panda_hand"),
        _ => Err(ModelError::Invalid {
            what: format!(
                "unknown model `{name}`: not a built-in robot (built-ins: {})",
                BUILT_IN.join(", ")
            ),
        }),
    }
}

/// Diagonal inertia `[Ixx, Iyy, Izz]` about the centre of mass, RTB's `I`
/// (all PUMA and Stanford products of inertia are zero).
fn diag(ixx: f64, iyy: f64, izz: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(ixx, iyy, izz))
}

fn limits(lower: f64, upper: f64) -> JointLimits {
    JointLimits {
        lower,
        upper,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    }
}

#[allow(clippy::too_many_arguments)]
fn revolute(
    name: &str,
    d: f64,
    a: f64,
    alpha: f64,
    limits: JointLimits,
    mass: f64,
    com: [f64; 3],
    inertia_com: Matrix3<f64>,
) -> DhLink {
    DhLink {
        name: name.to_string(),
        prismatic: false,
        a,
        alpha,
        d,
        theta_offset: 0.0,
        limits,
        inertia: Inertia {
            mass,
            com: Vector3::from(com),
            inertia_com,
        },
    }
}

/// Sum of two inertias expressed in the same body frame (parallel-axis theorem).
fn combine(a: &Inertia, b: &Inertia) -> Inertia {
    let mass = a.mass + b.mass;
    if mass <= 0.0 {
        return Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia_com: a.inertia_com + b.inertia_com,
        };
    }
    let com = (a.com * a.mass + b.com * b.mass) / mass;
    let shift = |p: &Inertia| {
        let d = p.com - com;
        p.inertia_com + p.mass * (Matrix3::identity() * d.dot(&d) - d * d.transpose())
    };
    Inertia {
        mass,
        com,
        inertia_com: shift(a) + shift(b),
    }
}

/// PUMA 560 standard-DH table with rigid-body data: Corke's Robotics Toolbox
/// for Python 1.5.0, `rtb.models.DH.Puma560()` (parameters from Corke &
/// Armstrong-Hélouvry, "A search for consensus among model parameters
/// reported for the PUMA 560 robot", ICRA 1994; joint limits from Wang &
/// Chen 1991).
///
/// | i | d (m) | a (m) | α | mass (kg) | r (m) | I about COM (kg m²) |
/// |---|---|---|---|---|---|---|
/// | 1 | 0.6718 (26.45 in pedestal) | 0 | +π/2 | 0 | 0 | diag(0.175, 0.35, 0.175) ¹ |
/// | 2 | 0 | 0.4318 | 0 | 17.4 | (−0.3638, 0.006, 0.2275) | diag(0.13, 0.524, 0.539) |
/// | 3 | 0.15005 | 0.0203 | −π/2 | 4.8 | (−0.0203, −0.0141, 0.070) | diag(0.066, 0.086, 0.020) ² |
/// | 4 | 0.4318 | 0 | +π/2 | 0.82 | (0, 0.019, 0) | diag(1.8e-3, 1.3e-3, 1.8e-3) |
/// | 5 | 0 | 0 | −π/2 | 0.34 | 0 | diag(0.3e-3, 0.4e-3, 0.3e-3) |
/// | 6 | 0 | 0 | 0 | 0.09 | (0, 0, 0.032) | diag(0.15e-3, 0.15e-3, 0.04e-3) |
///
/// ¹ RTB gives `I = diag(0, 0.35, 0)` for the massless link 1, which violates
/// the triangle inequality. Link 1 only ever rotates about joint 1's axis,
/// which is its y axis, so only `Iyy` reaches any joint torque; splitting
/// 0.35 as `Ixx = Izz = 0.175` makes it physical and changes no output.
///
/// ² RTB gives `Izz = 0.0125`, which violates the triangle inequality
/// (`Iyy = 0.086 > Ixx + Izz = 0.0785`). armctl raises it to the smallest
/// physical value, `Iyy − Ixx = 0.020`. This does change M(q) (by at most
/// 0.0075 kg m² per entry); the RTB fixture was generated with the same value.
///
/// Limits (deg): ±160, [−45, 225], [−225, 45], [−110, 170], ±100, ±266.
/// No velocity or effort limits. Motor data: [`puma560_drives`].
pub fn puma560_dh() -> Vec<DhLink> {
    vec![
        revolute(
            "link1",
            inches(26.45),
            0.0,
            FRAC_PI_2,
            limits(degrees(-160.0), degrees(160.0)),
            0.0,
            [0.0, 0.0, 0.0],
            diag(0.175, 0.35, 0.175),
        ),
        revolute(
            "link2",
            0.0,
            0.4318,
            0.0,
            limits(degrees(-45.0), degrees(225.0)),
            17.4,
            [-0.3638, 0.006, 0.2275],
            diag(0.13, 0.524, 0.539),
        ),
        revolute(
            "link3",
            0.15005,
            0.0203,
            -FRAC_PI_2,
            limits(degrees(-225.0), degrees(45.0)),
            4.8,
            [-0.0203, -0.0141, 0.070],
            diag(0.066, 0.086, 0.086 - 0.066),
        ),
        revolute(
            "link4",
            0.4318,
            0.0,
            FRAC_PI_2,
            limits(degrees(-110.0), degrees(170.0)),
            0.82,
            [0.0, 0.019, 0.0],
            diag(1.8e-3, 1.3e-3, 1.8e-3),
        ),
        revolute(
            "link5",
            0.0,
            0.0,
            -FRAC_PI_2,
            limits(degrees(-100.0), degrees(100.0)),
            0.34,
            [0.0, 0.0, 0.0],
            diag(0.3e-3, 0.4e-3, 0.3e-3),
        ),
        revolute(
            "link6",
            0.0,
            0.0,
            0.0,
            limits(degrees(-266.0), degrees(266.0)),
            0.09,
            [0.0, 0.0, 0.032],
            diag(0.15e-3, 0.15e-3, 0.04e-3),
        ),
    ]
}

/// PUMA 560 rigid body (Corke RTB `Puma560`, standard DH, see
/// [`puma560_dh`]); gravity (0, 0, −9.81) m/s², base frame on the mounting
/// surface (z up, the shoulder axis 0.6718 m above it), tip = the link-6 DH
/// frame (no tool). Motor inertia and friction are not included: see
/// [`puma560_drives`].
pub fn puma560() -> Model {
    Model::from_dh("puma560", &puma560_dh(), DhConvention::Standard)
        .expect("the built-in PUMA 560 table is valid (tested in tests/robots.rs)")
}

/// PUMA 560 drive data in joint order, from RTB `Puma560` (`Jm`, `G`, `B`,
/// `Tc = [Tc+, Tc−]`, all on the motor side).
///
/// | joint | Jm (kg m²) | G | B (N m s/rad) | Tc+ , Tc− (N m) |
/// |---|---|---|---|---|
/// | 1 | 200e-6 | −62.6111 | 1.48e-3 | 0.395, −0.435 |
/// | 2 | 200e-6 | 107.815 | 0.817e-3 | 0.126, −0.071 |
/// | 3 | 200e-6 | −53.7063 | 1.38e-3 | 0.132, −0.105 |
/// | 4 | 33e-6 | 76.0364 | 71.2e-6 | 11.2e-3, −16.9e-3 |
/// | 5 | 33e-6 | 71.923 | 82.6e-6 | 9.26e-3, −14.5e-3 |
/// | 6 | 33e-6 | 76.686 | 36.7e-6 | 3.96e-3, −10.5e-3 |
pub fn puma560_drives() -> [DriveData; 6] {
    let d = |jm: f64, g: f64, b: f64, tc: (f64, f64)| DriveData {
        rotor_inertia: jm,
        gear_ratio: g,
        viscous: b,
        coulomb: tc,
    };
    [
        d(200e-6, -62.6111, 1.48e-3, (0.395, -0.435)),
        d(200e-6, 107.815, 0.817e-3, (0.126, -0.071)),
        d(200e-6, -53.7063, 1.38e-3, (0.132, -0.105)),
        d(33e-6, 76.0364, 71.2e-6, (11.2e-3, -16.9e-3)),
        d(33e-6, 71.923, 82.6e-6, (9.26e-3, -14.5e-3)),
        d(33e-6, 76.686, 36.7e-6, (3.96e-3, -10.5e-3)),
    ]
}

/// Stanford arm standard-DH table with rigid-body data: RTB
/// `rtb.models.DH.Stanford()` (kinematics: Stanford AIM-177 fig. 2.3;
/// dynamics: Paul 1981, tables 6.5–6.6), with two corrections.
///
/// | i | joint | θ | d (m) | a (m) | α | mass (kg) | r (m) used | I about COM (kg m²) |
/// |---|---|---|---|---|---|---|---|---|
/// | 1 | R | q₁ | 0.412 | 0 | −π/2 | 9.29 | (0, 0.0175, −0.1105) | diag(0.276, 0.255, 0.071) |
/// | 2 | R | q₂ | 0.154 | 0 | +π/2 | 5.01 | (0, −0.1054, 0) ¹ | diag(0.108, 0.018, 0.100) |
/// | 3 | P | −π/2 | q₃ | 0.0203 | 0 | 4.25 | (0, 0, −0.6447) ¹ | diag(2.51, 2.51, 0.006) |
/// | 4 | R | q₄ | 0 | 0 | −π/2 | 1.08 | (0, 0.092, −0.054) | diag(0.002, 0.001, 0.001) |
/// | 5 | R | q₅ | 0 | 0 | +π/2 | 0.63 | (0, 0.0566, 0.0003) ¹ | diag(0.003, 0.0004, 0.0026) ² |
/// | 6 | R | q₆ | 0 | 0 | 0 | 0.51 | (0, 0, 0.1554) ¹ | diag(0.013, 0.013, 0.0003) |
///
/// ¹ RTB's centres of mass for links 2, 3, 5, 6 are (0, −1.054, 0),
/// (0, 0, −6.447), (0, 0.566, 0.003), (0, 0, 1.554) m: ten times too large.
/// The link-3 COM would sit 6.4 m behind the end of a boom that extends at
/// most 1.27 m, the hand's 1.55 m from the wrist centre; the parallel-axis
/// term m‖r‖² would be 176 kg m² for link 3 against a listed 2.51, while the
/// divided values give m‖r‖² of the same order as the listed inertias
/// (link 3: 1.77 vs 2.51, link 6: 0.0123 vs 0.013) — consistent with Paul's
/// table being in centimetres and a missed unit step. armctl divides those
/// four vectors by ten; links 1 and 4 are used as RTB gives them.
///
/// ² RTB gives `Izz = 0` for link 5, which violates the triangle inequality
/// (`Ixx = 0.003 > Iyy + Izz = 0.0004`); armctl uses the smallest physical
/// value `Ixx − Iyy = 0.0026`.
///
/// Limits: revolute ±170° except joint 5 ±90°; prismatic joint 3 from 12 in
/// (0.3048 m) to 50 in (1.27 m) as in RTB's `qlim`. No velocity or effort
/// limits; drive data is chosen by the plant (RTB gives only `Jm`, G = 1).
pub fn stanford_dh() -> Vec<DhLink> {
    let r170 = limits(degrees(-170.0), degrees(170.0));
    vec![
        revolute(
            "link1",
            0.412,
            0.0,
            -FRAC_PI_2,
            r170,
            9.29,
            [0.0, 0.0175, -0.1105],
            diag(0.276, 0.255, 0.071),
        ),
        revolute(
            "link2",
            0.154,
            0.0,
            FRAC_PI_2,
            r170,
            5.01,
            [0.0, -1.054 / 10.0, 0.0],
            diag(0.108, 0.018, 0.100),
        ),
        DhLink {
            name: "link3".to_string(),
            prismatic: true,
            a: 0.0203,
            alpha: 0.0,
            d: 0.0,
            theta_offset: -FRAC_PI_2,
            limits: limits(inches(12.0), inches(12.0 + 38.0)),
            inertia: Inertia {
                mass: 4.25,
                com: Vector3::new(0.0, 0.0, -6.447 / 10.0),
                inertia_com: diag(2.51, 2.51, 0.006),
            },
        },
        revolute(
            "link4",
            0.0,
            0.0,
            -FRAC_PI_2,
            r170,
            1.08,
            [0.0, 0.092, -0.054],
            diag(0.002, 0.001, 0.001),
        ),
        revolute(
            "link5",
            0.0,
            0.0,
            FRAC_PI_2,
            limits(degrees(-90.0), degrees(90.0)),
            0.630,
            [0.0, 0.566 / 10.0, 0.003 / 10.0],
            diag(0.003, 0.0004, 0.003 - 0.0004),
        ),
        revolute(
            "link6",
            0.0,
            0.0,
            0.0,
            r170,
            0.51,
            [0.0, 0.0, 1.554 / 10.0],
            diag(0.013, 0.013, 0.0003),
        ),
    ]
}

/// Stanford arm rigid body (RTB `Stanford` / Paul 1981, standard DH, joint 3
/// prismatic; see [`stanford_dh`] for the table and the two corrections).
/// Gravity (0, 0, −9.81) m/s², base frame at the floor under joint 1, tip =
/// the link-6 DH frame, which is the wrist centre (d₆ = 0, no tool).
pub fn stanford() -> Model {
    Model::from_dh("stanford", &stanford_dh(), DhConvention::Standard)
        .expect("the built-in Stanford table is valid (tested in tests/robots.rs)")
}

/// Mass of the PUMA 560 wrist and hand (links 4–6), lumped at the forearm end
/// of [`li_han_3dof`]: 0.82 + 0.34 + 0.09 = 1.25 kg.
pub const LI_HAN_WRIST_MASS: f64 = 0.82 + 0.34 + 0.09;

/// Upper-arm and forearm length of [`li_han_3dof`]: the PUMA's a₂ = d₄ (m).
pub const LI_HAN_LINK_LENGTH: f64 = 0.4318;

/// Li–Han 3-DOF arm DH table (docs/papers.md, "The simulations", *use*): PUMA 560
/// joints 1–3 with the offsets a₃ and d₃ removed, so the upper arm and the
/// forearm both measure a₂ = d₄ = 0.4318 m; base frame at the shoulder (no
/// pedestal, d₁ = 0); the hand is the forearm end (the PUMA wrist centre).
///
/// | i | d | a (m) | α | θ offset |
/// |---|---|---|---|---|
/// | 1 | 0 | 0 | +π/2 | 0 |
/// | 2 | 0 | 0.4318 | 0 | 0 |
/// | 3 | 0 | 0.4318 | 0 | +π/2 |
///
/// Row 3 is the PUMA's row 3 (a₃ = d₃ = 0, α = −π/2) followed by its
/// translation d₄ along z₃, written as one standard-DH row so that the
/// link-3 frame origin is the hand: with θ₃ = q₃ + π/2 the hand is at
/// 0.4318·(−sin q₃, cos q₃, 0) in frame 2, exactly where the PUMA puts its
/// wrist centre. Joint angles therefore mean what they mean on the PUMA
/// (q = 0: upper arm horizontal along x, forearm vertical, hand at
/// (0.4318, 0, 0.4318)). At q₃ = π/2 the forearm folds back onto the upper
/// arm and the hand is at the base origin, the singularity the paper needs.
///
/// Rigid body: links 1 and 2 are the PUMA's (see [`puma560_dh`], same frames).
/// Link 3 is the PUMA forearm (4.8 kg, centre of mass 0.070 m from the elbow
/// along the forearm and 0.0141 m along the elbow axis, principal inertias
/// 0.066 / 0.086 / 0.020 kg m² as in [`puma560_dh`]) plus a point mass of
/// [`LI_HAN_WRIST_MASS`] = 1.25 kg at the hand, combined by the
/// parallel-axis theorem.
///
/// Limits: joints 1 and 2 as the PUMA (±160°, [−45°, 225°]); joint 3 is
/// given ±180° instead of the PUMA's [−225°, 45°], which excludes the folded
/// configuration q₃ = 90° that the paper's singular-origin experiments need.
pub fn li_han_3dof_dh() -> Vec<DhLink> {
    let puma = puma560_dh();
    let l = LI_HAN_LINK_LENGTH;
    // PUMA link-3 axes (x₃, y₃, z₃) → this link-3 frame: x' = z₃ (along the
    // forearm, towards the hand), y' = −x₃, z' = −y₃ (the elbow axis z₂).
    let forearm = Inertia {
        mass: 4.8,
        // elbow→COM in PUMA axes (0, −0.0141, 0.070), origin moved to the hand.
        com: Vector3::new(0.070 - l, 0.0, 0.0141),
        inertia_com: diag(0.086 - 0.066, 0.066, 0.086),
    };
    let wrist = Inertia::point_mass(LI_HAN_WRIST_MASS, Vector3::zeros());
    let mut link1 = puma[0].clone();
    link1.d = 0.0;
    let link2 = puma[1].clone();
    let link3 = DhLink {
        name: "link3".to_string(),
        prismatic: false,
        a: l,
        alpha: 0.0,
        d: 0.0,
        theta_offset: FRAC_PI_2,
        limits: limits(-PI, PI),
        inertia: combine(&forearm, &wrist),
    };
    vec![link1, link2, link3]
}

/// Li–Han 3-DOF arm: PUMA 560 joints 1–3, a₂ = d₄ = 0.4318 m, a₃ = d₃ = 0,
/// base at the shoulder, wrist and hand lumped at the forearm end; tip = the
/// hand. See [`li_han_3dof_dh`] for the table, masses and limits.
pub fn li_han_3dof() -> Model {
    Model::from_dh("li_han_3dof", &li_han_3dof_dh(), DhConvention::Standard)
        .expect("the built-in Li-Han table is valid (tested in tests/robots.rs)")
}

/// Planar 2R arm in the x–y plane, revolute joints about z, gravity
/// (0, −9.81, 0) m/s² (along −y), point masses `m1`, `m2` (kg) at the ends
/// of links of length `l1`, `l2` (m); tip frame `tip` at the end of link 2.
/// q = 0 stretches the arm along +x. Its M, C and g are the textbook closed
/// form (Spong, Hutchinson & Vidyasagar, *Robot Modeling and Control*, §7.4
/// with the masses at the link ends).
///
/// # Panics
/// If a length is not positive and finite or a mass is negative or not
/// finite; [`try_planar_2r`] returns the error instead.
pub fn planar_2r(l1: f64, l2: f64, m1: f64, m2: f64) -> Model {
    match try_planar_2r(l1, l2, m1, m2) {
        Ok(model) => model,
        Err(e) => panic!("planar_2r: {e}"),
    }
}

/// [`planar_2r`] that reports invalid arguments as a [`ModelError`].
pub fn try_planar_2r(l1: f64, l2: f64, m1: f64, m2: f64) -> Result<Model, ModelError> {
    for (name, l) in [("l1", l1), ("l2", l2)] {
        if !(l.is_finite() && l > 0.0) {
            return Err(ModelError::Invalid {
                what: format!("planar_2r: link length {name} = {l} must be positive and finite"),
            });
        }
    }
    let mut b = ModelBuilder::new("planar_2r").gravity(Vector3::new(0.0, -9.81, 0.0));
    let j1 = b.add_joint(
        "joint1",
        None,
        JointType::Revolute {
            axis: Vector3::z_axis(),
        },
        Isometry3::identity(),
        limits(f64::NEG_INFINITY, f64::INFINITY),
        "link1",
        Inertia::point_mass(m1, Vector3::new(l1, 0.0, 0.0)),
    )?;
    let j2 = b.add_joint(
        "joint2",
        Some(j1),
        JointType::Revolute {
            axis: Vector3::z_axis(),
        },
        Isometry3::translation(l1, 0.0, 0.0),
        limits(f64::NEG_INFINITY, f64::INFINITY),
        "link2",
        Inertia::point_mass(m2, Vector3::new(l2, 0.0, 0.0)),
    )?;
    b.add_fixed_frame(
        "tip",
        Some(j2),
        Isometry3::translation(l2, 0.0, 0.0),
        Inertia::zero(),
    )?;
    b.build()
}

/// Parameters of the `planar_2r` built-in when asked for by name: l₁ = l₂ =
/// 1 m, m₁ = m₂ = 1 kg.
pub const PLANAR_2R_DEFAULT: (f64, f64, f64, f64) = (1.0, 1.0, 1.0, 1.0);

/// A built-in by name (see [`by_name`]), or a URDF path. A name that is
/// neither a built-in nor an existing file is a [`ModelError`] listing the
/// built-ins.
pub fn by_name_or_path(spec: &str) -> Result<Model, ModelError> {
    if BUILT_IN.contains(&spec) {
        return by_name(spec);
    }
    let path = std::path::Path::new(spec);
    let looks_like_path = spec.contains(std::path::MAIN_SEPARATOR)
        || spec.contains('/')
        || path.extension().is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
    if path.is_file() || looks_like_path {
        Model::from_urdf_file(path)
    } else {
        Err(ModelError::Invalid {
            what: format!(
                "unknown model `{spec}`: not a file and not a built-in robot (built-ins: {})",
                BUILT_IN.join(", ")
            ),
        })
    }
}
