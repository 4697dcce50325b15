//! Garbage stays cheap (docs/diagnostics.md, "Limits that keep garbage cheap"): a file with
//! the same mistake on every token gets at most `PER_CODE` diagnostics of each code and one
//! summary, and the memory a check takes is proportional to the input, with a small
//! constant. Measured deterministically: diagnostics are counted, and bytes by a counting
//! allocator (the peak of live bytes), never by the clock. The 50 MB versions are the
//! `garbage` benchmark (crates/skel-model/benches/garbage.rs).

use skel_diagnostics::{Code, Diagnostic, FileId, PER_CODE};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::sync::Mutex;

mod common;

/// The system allocator, counting the bytes live now and the most live at once.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is passed on to the system allocator unchanged; only counts are added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Relaxed) + layout.size();
            PEAK.fetch_max(live, Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        LIVE.fetch_sub(layout.size(), Relaxed);
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, layout, new_size) };
        if !q.is_null() {
            // Counted as if both blocks were live for a moment, as they may be.
            let live = LIVE.fetch_add(new_size, Relaxed) + new_size;
            PEAK.fetch_max(live, Relaxed);
            LIVE.fetch_sub(layout.size(), Relaxed);
        }
        q
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// One measurement at a time: the counts are the whole process's.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// The most bytes a check may have live per byte of input, beyond the input itself: the
/// syntax tree's 28-byte node (and a top-level item) per one-byte token, with the room a
/// growing array doubles into. Measured: 49 for `;;;` and `%%%`, 26 for `a a a` and `4x`.
const BYTES_PER_INPUT_BYTE: usize = 56;

/// Runs `work` and returns its result with the most bytes it had live at once.
fn peak_of<T>(work: impl FnOnce() -> T) -> (T, usize) {
    let base = LIVE.load(Relaxed);
    PEAK.store(base, Relaxed);
    let out = work();
    (out, PEAK.load(Relaxed) - base)
}

/// `unit` repeated to `bytes` bytes.
fn repeated(unit: &str, bytes: usize) -> String {
    unit.repeat(bytes / unit.len())
}

fn per_code(diagnostics: &[Diagnostic], code: Code) -> usize {
    diagnostics.iter().filter(|d| d.code == code).count()
}

/// Checks `text` as a skeleton, with a coordinate file that is the same garbage, and asserts
/// the bounds; returns the peak.
fn check_garbage(text: &str, code: Code) -> usize {
    let (checked, peak) = peak_of(|| {
        let mut checked = skel_model::check_skeleton(text, FileId(0));
        skel_model::apply_coords_text(&mut checked, text, FileId(1));
        checked
    });
    let d = &checked.diagnostics;
    // Each file: the first PER_CODE and one summary, which says how many more there were.
    assert!(
        per_code(d, code) <= 2 * (PER_CODE + 1),
        "{}",
        per_code(d, code)
    );
    assert!(
        per_code(d, code) > PER_CODE,
        "{code:?}: {}",
        per_code(d, code)
    );
    let summary = d
        .iter()
        .find(|d| d.code == code && d.message.contains("more"))
        .expect("a summary");
    assert!(
        summary.message.contains("are not shown"),
        "{}",
        summary.message
    );
    assert!(d.len() < 6 * (PER_CODE + 1), "{} diagnostics", d.len());
    assert!(
        peak <= BYTES_PER_INPUT_BYTE * text.len(),
        "{code:?}: {peak} bytes live for {} bytes of input",
        text.len()
    );
    peak
}

const MB: usize = 1 << 20;

/// The four kinds of garbage of the issue: a name, a `;`, a bad character and a malformed
/// word on every token.
const GARBAGE: [(&str, Code); 4] = [
    ("a ", Code::JointOutsideCompound),
    (";", Code::StrayToken),
    ("%", Code::InvalidCharacter),
    ("4x ", Code::MalformedWord),
];

#[test]
fn garbage_gets_few_diagnostics_and_memory_in_proportion() {
    let _one = ONE_AT_A_TIME.lock().unwrap();
    for (unit, code) in GARBAGE {
        let small = check_garbage(&repeated(unit, MB / 2), code);
        let big = check_garbage(&repeated(unit, 2 * MB), code);
        // Four times the input, at most about four times the memory: nothing per token
        // grows faster than the tokens (a Vec may just have doubled, hence the slack).
        assert!(big <= 6 * small, "{unit:?}: {small} then {big} bytes");
    }
}

#[test]
fn a_script_of_unknown_statements_is_cheap() {
    let _one = ONE_AT_A_TIME.lock().unwrap();
    let figure = skel_model::check_skeleton(skel_model::bundled::FIGURES[0].1, FileId(0)).figure;
    let text = repeated("wiggle\n", 2 * MB);
    let ((_, diagnostics), peak) = peak_of(|| {
        skel_sim::check_moves(
            &text,
            FileId(1),
            &figure,
            skel_sim::ScriptOptions::default(),
        )
    });
    assert_eq!(per_code(&diagnostics, Code::UnknownProgram), PER_CODE + 1);
    assert!(peak <= BYTES_PER_INPUT_BYTE * text.len(), "{peak} bytes");
}

/// The command line shows the cap: a megabyte of `%` is a hundred and two lines of short
/// output, not a million.
#[test]
fn check_prints_a_summary_not_a_diagnostic_per_token() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("garbage.skel");
    std::fs::write(&path, repeated("%", MB)).unwrap();
    let output = common::skelsim()
        .args(["check", "--message-format", "short"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let text = String::from_utf8_lossy(&output.stdout).into_owned()
        + &String::from_utf8_lossy(&output.stderr);
    let lines: Vec<&str> = text.lines().filter(|l| l.contains("error[")).collect();
    assert_eq!(
        lines.len(),
        PER_CODE + 2,
        "{}",
        &text[..text.len().min(2000)]
    );
    let more = MB - PER_CODE;
    assert!(
        text.contains(&format!(
            "{more} more E0002 diagnostics in this file are not shown"
        )),
        "{text:.2000}"
    );
}
