// A program of its own: it reports on stdout and stderr; the print lints are for libraries.
#![allow(clippy::print_stdout, clippy::print_stderr)]
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let kind = skel_fmt::FileKind::from_path(std::path::Path::new(&path));
    match skel_fmt::format(&text, kind, &skel_fmt::FormatOptions::default()) {
        Ok(out) => {
            print!("{out}");
            let again = skel_fmt::format(&out, kind, &skel_fmt::FormatOptions::default()).unwrap();
            if again != out {
                eprintln!("NOT IDEMPOTENT");
                std::fs::write("/tmp/again.txt", again).unwrap();
            }
        }
        Err(e) => eprintln!("{e:?}"),
    }
}
