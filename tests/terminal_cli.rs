//! The commands as a user at a terminal meets them: stderr on a pseudo-terminal, where
//! progress bars are drawn.

mod common;
use common::{kneebend, on_a_terminal, skelsim_path};
use std::ffi::OsStr;
use std::time::Duration;

/// Long enough for a render of 86 small frames on a loaded debug build; a hang is for ever.
const DEADLINE: Duration = Duration::from_secs(120);

/// Every parallel render of 50 frames or more draws its progress bar on the terminal and
/// finishes. It used to hang: a worker's bar update waited for the stderr lock that the
/// command held while it waited for the workers.
#[test]
fn parallel_renders_with_a_progress_bar_finish() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let each = dir.path().join("each");
    let outputs: [(&str, &[&str]); 4] = [
        ("k.gif", &["--animate"]),
        ("k.apng", &["--animate"]),
        ("each", &["--each"]),
        ("sheet.png", &["--sheet", "--every", "1"]),
    ];
    for (output, flags) in outputs {
        let out = dir.path().join(output);
        let mut args: Vec<&OsStr> = vec![OsStr::new("render"), frames.as_os_str()];
        args.extend([OsStr::new("-o"), out.as_os_str()]);
        args.extend(flags.iter().map(OsStr::new));
        args.extend([OsStr::new("--size"), OsStr::new("64x64")]);
        let run = on_a_terminal(&skelsim_path(), &args, DEADLINE);
        assert_eq!(
            run.code,
            Some(0),
            "render {flags:?} did not finish (None: killed after {DEADLINE:?}):\n{}",
            run.transcript
        );
        assert!(
            run.transcript.contains("rendering ["),
            "the progress bar was drawn: {}",
            run.transcript
        );
        assert!(out.exists(), "{output} written");
    }
    let written = std::fs::read_dir(&each).unwrap().count();
    assert_eq!(written, 86, "--each wrote every frame");
}
