//! Test support shared by the robustness tests of skel-syntax, skel-model and the programs:
//! running a check on a small stack with a deadline, and mutating files byte-wise. A
//! dev-dependency only; the programs never link it.

use proptest::sample::Index;
use std::sync::mpsc;
use std::time::Duration;

/// Runs `f` in a thread with a `stack`-byte stack; fails if it panics, overflows or exceeds
/// `deadline` (a hung thread is left behind, and the test fails instead of hanging).
pub fn bounded<T: Send + 'static>(
    what: &str,
    stack: usize,
    deadline: Duration,
    f: impl FnOnce() -> T + Send + 'static,
) -> T {
    let (send, receive) = mpsc::channel();
    let handle = std::thread::Builder::new()
        .name(what.to_string())
        .stack_size(stack)
        .spawn(move || {
            let _ = send.send(f());
        })
        .expect("spawn a test thread");
    match receive.recv_timeout(deadline) {
        Ok(value) => {
            let _ = handle.join();
            value
        }
        Err(mpsc::RecvTimeoutError::Disconnected) => match handle.join() {
            Err(panic) => std::panic::resume_unwind(panic),
            Ok(()) => unreachable!("the thread ended without a result"),
        },
        Err(mpsc::RecvTimeoutError::Timeout) => {
            panic!("{what}: no result after {deadline:?} (a hang?)")
        }
    }
}

/// One byte-wise change to a file.
#[derive(Clone, Debug)]
pub enum Mutation {
    Delete { at: Index, len: usize },
    Insert { at: Index, bytes: Vec<u8> },
    Duplicate { at: Index, len: usize },
    Swap { a: Index, b: Index, len: usize },
    Replace { at: Index, byte: u8 },
    Truncate { at: Index },
}

/// Applies a mutation; positions are taken modulo the current length, so any mutation
/// applies to any file.
pub fn apply(bytes: &mut Vec<u8>, mutation: &Mutation) {
    let n = bytes.len();
    let pos = |i: &Index| if n == 0 { 0 } else { i.index(n + 1) };
    match mutation {
        Mutation::Delete { at, len } => {
            let at = pos(at);
            bytes.drain(at..(at + len).min(n));
        }
        Mutation::Insert { at, bytes: new } => {
            let at = pos(at);
            bytes.splice(at..at, new.iter().copied());
        }
        Mutation::Duplicate { at, len } => {
            let at = pos(at);
            let copy = bytes[at..(at + len).min(n)].to_vec();
            bytes.splice(at..at, copy);
        }
        Mutation::Swap { a, b, len } => {
            let (a, b) = (pos(a), pos(b));
            let (a, b) = (a.min(b), a.max(b));
            let len = (*len).min(b - a).min(n - b);
            let first = bytes[a..a + len].to_vec();
            let second = bytes[b..b + len].to_vec();
            bytes[a..a + len].copy_from_slice(&second);
            bytes[b..b + len].copy_from_slice(&first);
        }
        Mutation::Replace { at, byte } => {
            if n > 0 {
                bytes[at.index(n)] = *byte;
            }
        }
        Mutation::Truncate { at } => bytes.truncate(pos(at)),
    }
}
