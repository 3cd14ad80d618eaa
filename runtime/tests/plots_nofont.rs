//! The plots carry their own font: on a machine where fontconfig finds no
//! font at all they are drawn exactly as elsewhere. (Its own test binary:
//! the environment is set before anything reads it.)

use pmo_runtime::plots::{PlotOptions, RunTrace, write_plots};
use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::profile::Profile;
use pmo_stdlib::reference::{fig3_path, paper_card, paper_robot};

#[test]
fn plots_need_no_system_font() {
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

    let path = fig3_path().unwrap();
    let mut c = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    c.goto_point(&path.start()).unwrap();
    c.move_path(&path, Profile::Cruise).unwrap();
    let program = c.finish();
    let opts = PlotOptions {
        dir: dir.clone(),
        png: true,
        title: "nofont.pmo".into(),
    };
    let files = write_plots(&program, &RunTrace::default(), &opts).unwrap();
    assert!(
        files
            .iter()
            .any(|f| f.extension().is_some_and(|e| e == "png"))
    );
    let svg = std::fs::read_to_string(dir.join("joints.svg")).unwrap();
    assert!(svg.contains("θ2"), "the axis labels are set");
}
