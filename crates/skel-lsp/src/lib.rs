//! `skel-lsp`, the skel language server, on tower-lsp-server and tokio, over stdio.
//!
//! Why tower-lsp-server and not tower-lsp, the usual choice: tower-lsp's upstream has been
//! quiet since early 2024; `tower-lsp-server` is its maintained continuation (same API, current LSP 3.17
//! types in `ls-types`, no `async-trait`), so it gets protocol fixes we would otherwise carry
//! ourselves. See docs/lsp.md.
//!
//! Layers: this crate only speaks LSP. Features are computed by `skel-ide` on byte offsets;
//! diagnostics are `skel-model`'s, the same codes and messages as `skelsim check`;
//! formatting is `skel-fmt`'s.

pub mod convert;
pub mod framing;
pub mod line_index;
pub mod preview;
pub mod scheduler;
pub mod server;
pub mod state;
pub mod transport;

/// Writes a line to the server's log. Standard error is that log: standard output carries the
/// protocol, and editors show a server's standard error in its output channel.
#[allow(clippy::print_stderr)]
pub(crate) fn log_line(message: &str) {
    eprintln!("skel-lsp: {message}");
}

pub use server::Backend;
pub use transport::{serve, Ended};

/// Serves the protocol on standard input and output until `exit` or the end of the input, and
/// returns the process's exit status ([`Ended::code`]). Fails only if the async runtime cannot
/// start (the program reports it and exits with status 2).
pub fn run_stdio() -> std::io::Result<i32> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    Ok(runtime
        .block_on(serve(tokio::io::stdin(), tokio::io::stdout()))
        .code())
}
