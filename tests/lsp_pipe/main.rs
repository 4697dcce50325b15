//! The real `skel-lsp` binary over a real pipe, driven with what real clients send: bad
//! messages, versions that skip, line endings of every kind, clients that die (issue 14).
//! Each test failed before the fix it guards.

mod client;
mod documents;
mod files;
mod formatting;
mod hints;
mod lifecycle;
mod line_endings;
mod messages;
mod preview;
mod scripts;
