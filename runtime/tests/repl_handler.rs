//! Nothing typed at the REPL crashes it or leaves the card moving: random
//! entries, gathered into whole entries as the piped protocol does, go
//! through the line handler on the simulator; after every answer the DDA
//! is stopped.

use proptest::prelude::*;

use pmo_runtime::live::{Live, LiveOptions};
use pmo_runtime::repl::{Entries, Handler};

/// Pieces a session is made of: motions, settings between them, commands,
/// and broken text.
fn piece() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("goto (400 mm, 300 mm);".to_string()),
        Just("goto (420 mm, 320 mm);".to_string()),
        Just("line to (450 mm, 300 mm) speed 20 mm/s;".to_string()),
        Just("path p {\n from (400 mm, 300 mm);\n line to (430 mm, 300 mm);\n}".to_string()),
        Just("move p cruise;".to_string()),
        Just("card pcl832 { axis 2 { gain 0; } }".to_string()),
        Just("card pcl832 { axis 2 { gain 16; } }".to_string()),
        Just("card pcl832 { dda 30 ms; }".to_string()),
        Just("wait 100 ms;".to_string()),
        Just("let a = 2 mm * 3;".to_string()),
        Just("fn f(x) { f(x) }\nf(1)".to_string()),
        Just(":status".to_string()),
        Just(":card".to_string()),
        Just(":program".to_string()),
        Just(":reset".to_string()),
        Just(":nope".to_string()),
        Just("goto (400 mm,".to_string()),
        Just("/* open".to_string()),
        // No `:` in random text: a random `:program FILE` would write files.
        "[^:]{0,40}",
        "[a-z(){}\\[\\];0-9 \n\"]{0,30}",
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_entries_never_panic_nor_leave_the_dda_running(
        pieces in proptest::collection::vec(piece(), 1..8)
    ) {
        let mut handler = Handler::new(Live::new(LiveOptions::default()), false);
        let mut entries = Entries::default();
        let text = pieces.join("\n");
        let all = text
            .lines()
            .filter_map(|l| entries.push(l))
            .collect::<Vec<_>>()
            .into_iter()
            .chain(entries.finish());
        for entry in all {
            let Some(answer) = handler.handle(&entry) else { continue };
            // one headline, then only indented (or blank) lines
            let text = answer.text();
            prop_assert!(text.lines().next().is_some_and(|h| !h.is_empty() && !h.starts_with(' ')));
            prop_assert!(text.lines().skip(1).all(|l| l.is_empty() || l.starts_with("  ")), "{text}");
            if let Some(card) = handler.live_mut().status().card {
                prop_assert!(
                    card.axes.iter().all(|(_, s)| !s.dda_running),
                    "DDA running after {entry:?}: {}", answer.headline
                );
            }
        }
    }
}
