//! `armctl inspect` run as a process: joints, limits, masses, total mass,
//! tip, gravity and loader warnings, checked against the URDF text itself
//! and the built-in tables; bad models fail with one line, never a panic.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn armctl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_armctl"))
        .args(args)
        .output()
        .expect("run armctl")
}

fn urdf(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../armctl-dynamics/urdf")
        .join(name)
}

fn inspect_ok(model: &str) -> String {
    let out = armctl(&["inspect", "--model", model]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// The number after `prefix` on the line that starts with it.
fn number_after(report: &str, prefix: &str) -> f64 {
    let line = report
        .lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line `{prefix}` in\n{report}"));
    line[prefix.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

/// Sum of every `<mass value="..."/>` in a URDF: an independent total.
fn urdf_mass_sum(text: &str) -> f64 {
    text.split("<mass")
        .skip(1)
        .map(|rest| {
            let v = rest.split("value=\"").nth(1).unwrap();
            v[..v.find('"').unwrap()].parse::<f64>().unwrap()
        })
        .sum()
}

#[test]
fn ur5_report() {
    let path = urdf("ur5.urdf");
    let report = inspect_ok(path.to_str().unwrap());
    for joint in [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ] {
        assert!(report.contains(joint), "{joint} missing:\n{report}");
    }
    assert!(report.contains("joints: 6"), "{report}");
    let text = std::fs::read_to_string(&path).unwrap();
    let total = number_after(&report, "total mass:");
    assert!((total - urdf_mass_sum(&text)).abs() < 1e-3, "{total} vs URDF sum");
    assert!(report.contains("tip: tool0"), "{report}");
    assert!(report.contains("gravity: (0, 0, -9.81)"), "{report}");
    // The UR5 `world` link has no <inertial>: the loader's note is shown.
    assert!(
        report.contains("world") && report.contains("<inertial>"),
        "{report}"
    );
    // Limits from the URDF: the elbow is ±π, effort 150 N m.
    let elbow = report.lines().find(|l| l.contains("elbow_joint")).unwrap();
    assert!(
        elbow.contains("-3.1416") && elbow.contains("3.1416") && elbow.contains("150.0000"),
        "{elbow}"
    );
}

#[test]
fn panda_report_lists_the_finger_joints() {
    let path = urdf("panda.urdf");
    let report = inspect_ok(path.to_str().unwrap());
    assert!(report.contains("joints: 9"), "{report}");
    let finger = report
        .lines()
        .find(|l| l.contains("panda_finger_joint1"))
        .unwrap();
    assert!(finger.contains("prismatic"), "{finger}");
    let text = std::fs::read_to_string(&path).unwrap();
    let total = number_after(&report, "total mass:");
    assert!((total - urdf_mass_sum(&text)).abs() < 1e-3, "{total} vs URDF sum");
}

#[test]
fn built_in_reports() {
    let puma = inspect_ok("puma560");
    assert!((number_after(&puma, "total mass:") - 23.45).abs() < 1e-9);
    assert!(puma.contains("tip: link6"), "{puma}");
    let stanford = inspect_ok("stanford");
    let j3 = stanford
        .lines()
        .find(|l| l.trim_start().starts_with("2 "))
        .unwrap();
    assert!(
        j3.contains("prismatic") && j3.contains("0.3048") && j3.contains("1.2700"),
        "{j3}"
    );
    let li_han = inspect_ok("li_han_3dof");
    assert!(li_han.contains("joints: 3"));
    assert!((number_after(&li_han, "total mass:") - 23.45).abs() < 1e-9);
    let planar = inspect_ok("planar_2r");
    assert!(planar.contains("gravity: (0, -9.81, 0)"), "{planar}");
    assert!(planar.contains("continuous"), "{planar}");
}

#[test]
fn massless_link_warning_and_tip_option() {
    let text = r#"<robot name="two">
  <link name="base"/>
  <link name="arm">
    <inertial><mass value="2"/><origin xyz="0.5 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="flange"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="fixed_flange" type="fixed">
    <parent link="arm"/><child link="flange"/><origin xyz="1 0 0"/>
  </joint>
</robot>"#;
    let path = std::env::temp_dir().join(format!("armctl-cli-inspect-{}.urdf", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let report = inspect_ok(path.to_str().unwrap());
    assert!(
        report.contains("flange") && report.contains("<inertial>"),
        "{report}"
    );
    assert!((number_after(&report, "total mass:") - 2.0).abs() < 1e-12);
    let out = armctl(&["inspect", "--model", path.to_str().unwrap(), "--tip", "arm"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("tip: arm"));
    let out = armctl(&["inspect", "--model", path.to_str().unwrap(), "--tip", "nowhere"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "invalid input");
    assert!(
        err.contains("nowhere") && err.trim_end().lines().count() == 1,
        "{err}"
    );
    std::fs::remove_file(path).ok();
}

#[test]
fn bad_models_fail_with_one_line() {
    let dir = std::env::temp_dir();
    let broken = dir.join(format!("armctl-cli-inspect-broken-{}.urdf", std::process::id()));
    std::fs::write(&broken, "<robot name=\"x\"><link name=\"a\"></robot>").unwrap();
    let negative = dir.join(format!("armctl-cli-inspect-negative-{}.urdf", std::process::id()));
    std::fs::write(
        &negative,
        r#"<robot name="neg"><link name="a"/><link name="b"><inertial><mass value="-1"/>
<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    )
    .unwrap();
    // exit 3: invalid input, 5: a file that cannot be read
    for (model, needle, code) in [
        ("puma650", "built-in", 3),
        ("/no/such/arm.urdf", "/no/such/arm.urdf", 5),
        (broken.to_str().unwrap(), "armctl-cli-inspect-broken", 3),
        (negative.to_str().unwrap(), "mass", 3),
    ] {
        let out = armctl(&["inspect", "--model", model]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{model}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{model}: {err}");
    }
    let out = armctl(&["inspect"]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_file(broken).ok();
    std::fs::remove_file(negative).ok();
}
