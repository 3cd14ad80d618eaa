//! Prints the Rhai translation of a .pmo file (or its diagnostics).
fn main() {
    let path = std::env::args().nth(1).expect("usage: pmo-translate FILE");
    let source = std::fs::read_to_string(&path).expect("read");
    match pmo_lang::translate(&source) {
        Ok(t) => {
            print!("{}", t.rhai);
            if std::env::var_os("SPANS").is_some() {
                for (i, s) in t.map.spans.iter().enumerate() {
                    eprintln!("{i}: {:?}", s.text(&source));
                }
            }
            eprint!(
                "{}",
                pmo_lang::render::render(&t.warnings, &path, &source, false)
            );
        }
        Err(d) => eprint!("{}", pmo_lang::render::render(&d, &path, &source, false)),
    }
}
