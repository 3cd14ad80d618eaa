//! "Did you mean …?" for settings, profiles and words.

use pmo_stdlib::suggest::edit_distance;

/// The candidate nearest to `word` by edit distance, if it is close enough
/// to be a likely typo (1 edit for short words, up to a third of the length
/// for longer ones), or a case-insensitive match.
pub fn did_you_mean<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    if let Some(c) = candidates.iter().find(|c| c.eq_ignore_ascii_case(word)) {
        return Some(c);
    }
    let len = word.chars().count();
    if len > 64 {
        return None;
    }
    let limit = (len / 3).max(1);
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .filter(|&(d, c)| d <= limit && d < c.chars().count())
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
        .or_else(|| {
            // a prefix of a long word: `time` → `time_optimal`
            (len >= 3)
                .then(|| candidates.iter().find(|c| c.starts_with(word)).copied())
                .flatten()
        })
}

/// "did you mean `x`?" or a list of what is allowed.
pub fn help_for(word: &str, candidates: &[&str], what: &str) -> String {
    match did_you_mean(word, candidates) {
        Some(s) => format!("did you mean `{s}`?"),
        None => format!("{what}: {}", quoted_list(candidates)),
    }
}

/// `` `a`, `b`, `c` ``
pub fn quoted_list(words: &[&str]) -> String {
    words
        .iter()
        .map(|w| format!("`{w}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        let p = ["cruise", "time_optimal", "constant_energy", "speed"];
        assert_eq!(did_you_mean("cruse", &p), Some("cruise"));
        assert_eq!(did_you_mean("timeoptimal", &p), Some("time_optimal"));
        assert_eq!(did_you_mean("time", &p), Some("time_optimal"));
        assert_eq!(did_you_mean("spead", &p), Some("speed"));
        assert_eq!(did_you_mean("zzz", &p), None);
        assert_eq!(did_you_mean("vmx", &["vmax", "amax"]), Some("vmax"));
    }
}
