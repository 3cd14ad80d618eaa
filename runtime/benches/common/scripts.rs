//! Scripts the engine and scaling benches both run.

pub const HEADER: &str = "robot puma560 {
    joint 2 { vmax 0.5 rad/s; }
    joint 3 { vmax 0.5 rad/s; }
}
";

/// A path of `n` line segments computed by a loop; resolution 1 mm so that
/// the planner's samples are the script's points (about 1 mm apart).
pub fn scripted_path(n: usize, profile: &str) -> String {
    format!(
        "{HEADER}robot puma560 {{ resolution 1 mm; }}
path p {{
    from (300 mm, 300 mm);
    for i in 1..={n} {{
        let a = i * 6.283185307 / {n};
        line to (450 mm + 150 mm * cos(a + 3.14159265), 300 mm + 100 mm * sin(a) * 0.999);
    }}
}}
goto p.start;
move p {profile};
"
    )
}
