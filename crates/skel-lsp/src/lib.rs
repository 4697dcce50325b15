//! `skel-lsp`, the skel language server, on tower-lsp-server and tokio, over stdio.
//!
//! Why tower-lsp-server: the design card names tower-lsp, whose upstream has been quiet since
//! early 2024; `tower-lsp-server` is its maintained continuation (same API, current LSP 3.17
//! types in `ls-types`, no `async-trait`), so it gets protocol fixes we would otherwise carry
//! ourselves. See docs/lsp.md.
//!
//! Layers: this crate only speaks LSP. Features are computed by `skel-ide` on byte offsets;
//! diagnostics are `skel-model`'s, the same codes and messages as `skelsim check`;
//! formatting is `skel-fmt`'s.

pub mod convert;
pub mod framing;
pub mod line_index;
pub mod scheduler;
pub mod server;
pub mod state;
pub mod transport;

pub use server::Backend;
pub use transport::{serve, Ended};

/// Serves the protocol on standard input and output until `exit` or the end of the input, and
/// returns the process's exit status ([`Ended::code`]).
pub fn run_stdio() -> i32 {
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
    {
        Ok(rt) => rt,
        Err(e) => {
            eprintln!("skel-lsp: cannot start the runtime: {e}");
            std::process::exit(2);
        }
    };
    runtime
        .block_on(serve(tokio::io::stdin(), tokio::io::stdout()))
        .code()
}
