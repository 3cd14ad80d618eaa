//! Messages name what the user writes: settings, not internal words.

use pmo_runtime::compile::{CompileOptions, compile};

#[test]
fn a_joint_range_error_names_the_settings_of_the_configuration_that_fits() {
    let src = "card pcl832 {
    axis 1 { joint 1; gear 62.6; encoder 1000; gain 8; }
    axis 2 { joint 2; gear 107.36; encoder 800; gain 8; }
    axis 3 { joint 3; gear 53.69; encoder 1000; gain 8; }
}
robot puma560 { elbow down; arm right; joint 2 { min -131 deg; max -130 deg; } }
goto (-149.09 mm, 150 mm, 350 mm);";
    let d = compile(src, &CompileOptions::default())
        .unwrap_err()
        .diagnostics;
    assert_eq!(d[0].code, "E0602");
    let help = d[0].help.clone().unwrap_or_default();
    assert!(
        help.contains("`elbow up;`") && help.contains("`arm left;`"),
        "{help}"
    );
    assert!(
        !help.contains("ARM =") && !help.contains("ELBOW ="),
        "{help}"
    );
}
