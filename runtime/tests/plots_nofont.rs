//! On a machine without fonts the plots fail with an error that says what to
//! install, rather than a panic or an unreadable picture. (Its own test binary:
//! fontconfig reads its configuration once per process.)

use pmo_runtime::plots::{PlotError, PlotOptions, RunTrace, write_plots};
use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::reference::{paper_card, paper_robot};

#[test]
fn no_font_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("pmo-plots-{}-nofont", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let conf = dir.join("fonts.conf");
    std::fs::write(
        &conf,
        "<?xml version=\"1.0\"?>\n<fontconfig></fontconfig>\n",
    )
    .unwrap();
    // SAFETY: the only test of this binary, set before any thread reads it.
    unsafe { std::env::set_var("FONTCONFIG_FILE", &conf) };

    let program = MotionCompiler::new(paper_robot(), paper_card())
        .unwrap()
        .finish();
    let opts = PlotOptions {
        dir: dir.clone(),
        png: false,
        title: "nofont.pmo".into(),
    };
    let err = write_plots(
        &program,
        &paper_robot().kinematics,
        &RunTrace::default(),
        &opts,
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::NoFont { .. }), "{err:?}");
    assert!(err.to_string().contains("fonts-dejavu-core"), "{err}");
}
