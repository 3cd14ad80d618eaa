//! Figure titles that fit their figure. A title names the figure, the script
//! and the moves' profiles ("Joint angles — weld.pmo (goto + time_optimal +
//! goto)"); a long script name or a program of many moves would run past the
//! figure's edges, where the backends clip it. The title is measured with the
//! font it is set in and broken after the script name, then the list of moves
//! is shortened ("… 14 moves"), and as a last resort a line is cut with an
//! ellipsis.

/// The title's lines, each at most `max_px` wide as `width` measures it:
/// one line when it fits; else the head ("<what> — <script>") and then the
/// moves; else `what`, the script and the moves on three.
///
/// `moves` are the moves' profile names in program order; consecutive equal
/// ones are counted ("time_optimal ×3").
pub fn fit(
    what: &str,
    script: &str,
    moves: &[&str],
    max_px: u32,
    width: impl Fn(&str) -> u32,
) -> Vec<String> {
    let fits = |s: &str| width(s) <= max_px;
    let runs = runs(moves);
    let listed = |k: usize| detail(&runs, k, moves.len());
    let full = listed(runs.len());
    // The fullest list of moves that fits on a line of its own.
    let shortest = || {
        (0..=runs.len())
            .rev()
            .map(listed)
            .find(|d| fits(d))
            .unwrap_or_else(|| cut(&listed(0), max_px, &width))
    };
    if script.is_empty() {
        let one_line = format!("{what} {full}");
        return if fits(&one_line) {
            vec![one_line]
        } else {
            vec![cut(what, max_px, &width), shortest()]
        };
    }
    let head = format!("{what} — {script}");
    let one_line = format!("{head} {full}");
    if fits(&one_line) {
        vec![one_line]
    } else if fits(&head) {
        vec![head, shortest()]
    } else {
        let what = cut(what, max_px, &width);
        let script_and_moves = format!("{script} {full}");
        if fits(&script_and_moves) {
            vec![what, script_and_moves]
        } else {
            vec![what, cut(script, max_px, &width), shortest()]
        }
    }
}

/// Consecutive equal profile names, counted.
fn runs<'a>(moves: &[&'a str]) -> Vec<(&'a str, usize)> {
    let mut runs: Vec<(&str, usize)> = Vec::new();
    for &m in moves {
        match runs.last_mut() {
            Some((name, n)) if *name == m => *n += 1,
            _ => runs.push((m, 1)),
        }
    }
    runs
}

/// "(goto + time_optimal ×3 + goto)" with the first `k` runs, and "… N
/// moves" when some are left out.
fn detail(runs: &[(&str, usize)], k: usize, moves: usize) -> String {
    if runs.is_empty() {
        return "(no moves)".into();
    }
    let mut items: Vec<String> = runs
        .iter()
        .take(k)
        .map(|&(name, n)| {
            if n > 1 {
                format!("{name} ×{n}")
            } else {
                name.to_string()
            }
        })
        .collect();
    if k < runs.len() {
        items.push(format!("… {moves} moves"));
    }
    format!("({})", items.join(" + "))
}

/// `text`, or as much of it as fits followed by "…" (also for panel
/// captions, which have one line).
pub fn cut(text: &str, max_px: u32, width: &impl Fn(&str) -> u32) -> String {
    if width(text) <= max_px {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    (0..chars.len())
        .rev()
        .map(|n| format!("{}…", chars[..n].iter().collect::<String>().trim_end()))
        .find(|s| width(s) <= max_px)
        .unwrap_or_else(|| "…".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every character 10 px wide.
    fn width(s: &str) -> u32 {
        10 * s.chars().count() as u32
    }

    #[test]
    fn a_short_title_is_one_line() {
        let lines = fit("Joint angles", "fig3.pmo", &["goto", "cruise"], 1000, width);
        assert_eq!(lines, ["Joint angles — fig3.pmo (goto + cruise)"]);
    }

    #[test]
    fn a_long_title_breaks_after_the_script_name() {
        let moves = ["goto", "time_optimal", "goto"];
        let lines = fit(
            "Joint velocity",
            "a_long_script_name.pmo",
            &moves,
            400,
            width,
        );
        assert_eq!(
            lines,
            [
                "Joint velocity — a_long_script_name.pmo",
                "(goto + time_optimal + goto)"
            ]
        );
        assert!(lines.iter().all(|l| width(l) <= 400));
    }

    #[test]
    fn many_moves_are_counted_then_cut_short() {
        let mut moves = Vec::new();
        for _ in 0..20 {
            moves.extend(["goto", "time_optimal", "time_optimal", "wait"]);
        }
        let lines = fit("Pulses", "zig.pmo", &moves, 500, width);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0], "Pulses — zig.pmo");
        assert!(lines.iter().all(|l| width(l) <= 500), "{lines:?}");
        assert!(
            lines[1].starts_with("(goto + time_optimal ×2 + wait"),
            "{lines:?}"
        );
        assert!(lines[1].ends_with("… 80 moves)"), "{lines:?}");
    }

    #[test]
    fn an_overlong_script_name_is_cut_with_an_ellipsis() {
        let name = "x".repeat(200);
        let lines = fit("Path", &name, &["goto"], 300, width);
        assert!(lines.iter().all(|l| width(l) <= 300), "{lines:?}");
        assert_eq!(lines[0], "Path");
        assert!(lines[1].ends_with('…'));
        assert_eq!(lines[2], "(goto)");
    }

    #[test]
    fn a_long_head_breaks_before_the_script_name() {
        let lines = fit(
            "Wrist-centre path",
            "weld_cell_7.pmo",
            &["goto", "cruise"],
            320,
            width,
        );
        assert_eq!(
            lines,
            ["Wrist-centre path", "weld_cell_7.pmo (goto + cruise)"]
        );
    }

    #[test]
    fn no_moves_says_so() {
        assert_eq!(fit("Path", "", &[], 300, width), ["Path (no moves)"]);
    }
}
