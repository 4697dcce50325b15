//! `skelsim play`: a frames file as one self-contained HTML page that plays it in a browser
//! (`skel_render::player`), written to a file and/or served on 127.0.0.1 by a minimal
//! HTTP/1.1 responder (std only: GET and HEAD of the page, nothing else).

use crate::exit;
use crate::files::{outputs_are_safe, read, write_atomically, Role};
use skel_frames::read_frames;
use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Whether to open the page in a browser when it is ready.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OpenBrowser {
    /// Only on an interactive terminal with a desktop to open it on.
    Auto,
    Yes,
    No,
}

#[derive(Clone, Debug)]
pub struct PlayCommand {
    /// A `skel-frames` JSON file; `-` reads standard input.
    pub input: PathBuf,
    /// Where to write the page; `-` is standard output. Required unless serving.
    pub output: Option<PathBuf>,
    /// Serve the page on 127.0.0.1 until killed.
    pub serve: bool,
    /// The port to serve on; 0 lets the system choose a free one.
    pub port: u16,
    pub open_browser: OpenBrowser,
}

/// Runs `skelsim play`. Returns the exit code: 1 for a file that is not a frames file, 2 for
/// usage and I/O problems. With `serve`, returns only if serving cannot start.
pub fn run(command: &PlayCommand, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    if command.output.is_none() && !command.serve {
        let _ = writeln!(
            err,
            "error: say where to write the page (-o FILE) or --serve it"
        );
        return exit::USAGE_OR_IO;
    }
    if let Some(output) = &command.output {
        let inputs = [Role::new("the frames", &command.input)];
        if !outputs_are_safe(&inputs, &[Role::new("-o", output)], err) {
            return exit::USAGE_OR_IO;
        }
    }
    let bytes = match read(&command.input) {
        Ok(b) => b,
        Err(e) => {
            let _ = writeln!(err, "error: cannot read `{}`: {e}", command.input.display());
            return exit::USAGE_OR_IO;
        }
    };
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(_) => {
            let _ = writeln!(
                err,
                "error: `{}` is not a frames file: it is not UTF-8 text (skelsim play reads \
                 the JSON that `skelsim run -o FILE.json` writes)",
                command.input.display()
            );
            return exit::PROBLEMS;
        }
    };
    let frames = match read_frames(&text) {
        Ok(f) => f,
        Err(message) => {
            let _ = writeln!(
                err,
                "error: `{}` is not a valid frames file: {message}",
                command.input.display()
            );
            if command.input.extension().is_some_and(|e| e == "csv") {
                let _ = writeln!(
                    err,
                    "help: skelsim play reads the JSON frames: run with --format json"
                );
            }
            return exit::PROBLEMS;
        }
    };
    let title = title_of(&command.input);
    let page = skel_render::player::player_html(&text, &title);
    let summary = format!(
        "{} of {} at {} fps",
        skel_diagnostics::count(frames.frames.len(), "frame"),
        skel_diagnostics::count(frames.joints.len(), "joint"),
        frames.fps
    );
    drop(frames);

    let mut to_open: Option<String> = None;
    if let Some(output) = &command.output {
        if output.as_os_str() == "-" {
            if out
                .write_all(page.as_bytes())
                .and_then(|_| out.flush())
                .is_err()
            {
                let _ = writeln!(err, "error: cannot write the page to standard output");
                return exit::USAGE_OR_IO;
            }
        } else {
            if let Err(e) = write_atomically(output, page.as_bytes()) {
                let _ = writeln!(err, "error: cannot write `{}`: {e}", output.display());
                return exit::USAGE_OR_IO;
            }
            let _ = writeln!(err, "wrote {} ({summary})", output.display());
            to_open = Some(file_url(output));
        }
    }
    if !command.serve {
        if let Some(url) = to_open {
            open_in_browser(command.open_browser, &url, err);
        }
        return exit::OK;
    }

    let listener = match TcpListener::bind(("127.0.0.1", command.port)) {
        Ok(l) => l,
        Err(e) => {
            let _ = writeln!(
                err,
                "error: cannot listen on 127.0.0.1:{}: {e}",
                command.port
            );
            return exit::USAGE_OR_IO;
        }
    };
    let url = match listener.local_addr() {
        Ok(addr) => format!("http://{addr}/"),
        Err(e) => {
            let _ = writeln!(err, "error: cannot serve: {e}");
            return exit::USAGE_OR_IO;
        }
    };
    // The URL alone on a line of standard output, for scripts; the rest to stderr.
    let _ = writeln!(out, "{url}");
    let _ = out.flush();
    let _ = writeln!(
        err,
        "serving {title} ({summary}) at {url} until stopped (Ctrl-C)"
    );
    let _ = err.flush();
    open_in_browser(command.open_browser, &url, err);
    serve(listener, Arc::new(page.into_bytes()));
    exit::OK
}

/// The page's title: the input's file name without `.json`.
fn title_of(input: &Path) -> String {
    if input.as_os_str() == "-" {
        return "frames".to_string();
    }
    input
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| input.display().to_string())
}

fn file_url(path: &Path) -> String {
    let absolute = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let mut url = String::from("file://");
    for byte in absolute.to_string_lossy().bytes() {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                url.push(byte as char)
            }
            b'\\' => url.push('/'),
            _ => url.push_str(&format!("%{byte:02X}")),
        }
    }
    url
}

/// Opens a URL with the desktop's opener (`xdg-open`, `open`, `start`), without waiting.
fn open_in_browser(when: OpenBrowser, url: &str, err: &mut dyn Write) {
    use std::io::IsTerminal;
    let wanted = match when {
        OpenBrowser::No => false,
        OpenBrowser::Yes => true,
        OpenBrowser::Auto => {
            std::io::stdout().is_terminal()
                && (cfg!(target_os = "macos")
                    || cfg!(windows)
                    || std::env::var_os("DISPLAY").is_some()
                    || std::env::var_os("WAYLAND_DISPLAY").is_some())
        }
    };
    if !wanted {
        return;
    }
    let mut opener = if cfg!(target_os = "macos") {
        std::process::Command::new("open")
    } else if cfg!(windows) {
        let mut c = std::process::Command::new("cmd");
        c.args(["/C", "start", ""]);
        c
    } else {
        std::process::Command::new("xdg-open")
    };
    let spawned = opener
        .arg(url)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn();
    if let Err(e) = spawned {
        let _ = writeln!(err, "warning: cannot open a browser ({e}); open {url}");
    }
}

/// The most connections answered at once; more are closed unanswered.
const MAX_CONNECTIONS: usize = 32;
/// The longest request head read.
const MAX_HEAD: usize = 16 * 1024;

/// Answers requests for the page until the process is stopped: each connection on its own
/// thread, one request per connection (`Connection: close`).
pub fn serve(listener: TcpListener, page: Arc<Vec<u8>>) {
    let active = Arc::new(AtomicUsize::new(0));
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        if active.fetch_add(1, Ordering::SeqCst) >= MAX_CONNECTIONS {
            active.fetch_sub(1, Ordering::SeqCst);
            continue;
        }
        let page = Arc::clone(&page);
        let done = Arc::clone(&active);
        let spawned = std::thread::Builder::new()
            .name("skelsim-play-http".into())
            .spawn(move || {
                let _ = respond(stream, &page);
                done.fetch_sub(1, Ordering::SeqCst);
            });
        if spawned.is_err() {
            active.fetch_sub(1, Ordering::SeqCst);
        }
    }
}

/// The response to one request head: its status, its body, and whether to send the body
/// (not to a HEAD request) and an `Allow` header (with a 405).
#[derive(Debug, PartialEq, Eq)]
pub struct Response {
    pub status: &'static str,
    pub content_type: &'static str,
    pub body: Body,
    pub send_body: bool,
    pub allow: bool,
}

#[derive(Debug, PartialEq, Eq)]
pub enum Body {
    /// The player page.
    Page,
    Text(String),
}

/// What to answer to a request head (its first line is what matters).
pub fn route(head: &[u8]) -> Response {
    let text = String::from_utf8_lossy(head);
    let line = text.lines().next().unwrap_or("");
    let mut parts = line.split(' ');
    let (method, target, version) = (parts.next(), parts.next(), parts.next());
    let plain = |status: &'static str, message: &str, send_body: bool, allow: bool| Response {
        status,
        content_type: "text/plain; charset=utf-8",
        body: Body::Text(format!("{message}\n")),
        send_body,
        allow,
    };
    let (Some(method), Some(target), Some(version)) = (method, target, version) else {
        return plain("400 Bad Request", "bad request", true, false);
    };
    if !version.starts_with("HTTP/1.") || parts.next().is_some() {
        return plain("400 Bad Request", "bad request", true, false);
    }
    let head_only = method == "HEAD";
    if method != "GET" && !head_only {
        return plain("405 Method Not Allowed", "only GET and HEAD", true, true);
    }
    let path = target.split(['?', '#']).next().unwrap_or("");
    match path {
        "/" | "/index.html" | "/player.html" => Response {
            status: "200 OK",
            content_type: "text/html; charset=utf-8",
            body: Body::Page,
            send_body: !head_only,
            allow: false,
        },
        _ => plain(
            "404 Not Found",
            "not found: the page is at /",
            !head_only,
            false,
        ),
    }
}

fn respond(mut stream: TcpStream, page: &[u8]) -> std::io::Result<()> {
    stream.set_read_timeout(Some(Duration::from_secs(10)))?;
    stream.set_write_timeout(Some(Duration::from_secs(30)))?;
    let mut head = Vec::with_capacity(1024);
    let mut buf = [0u8; 2048];
    loop {
        let n = stream.read(&mut buf)?;
        if n == 0 {
            break;
        }
        head.extend_from_slice(&buf[..n]);
        if head.windows(4).any(|w| w == b"\r\n\r\n") || head.windows(2).any(|w| w == b"\n\n") {
            break;
        }
        if head.len() > MAX_HEAD {
            break;
        }
    }
    if head.is_empty() {
        return Ok(());
    }
    let response = route(&head);
    let body = match &response.body {
        Body::Page => page,
        Body::Text(text) => text.as_bytes(),
    };
    let mut header = format!(
        "HTTP/1.1 {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nCache-Control: no-store\r\n\
         X-Content-Type-Options: nosniff\r\nContent-Security-Policy: default-src 'none'; \
         script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data: blob:\r\n\
         Connection: close\r\n",
        response.status,
        response.content_type,
        body.len()
    );
    if response.allow {
        header.push_str("Allow: GET, HEAD\r\n");
    }
    header.push_str("\r\n");
    stream.write_all(header.as_bytes())?;
    if response.send_body {
        stream.write_all(body)?;
    }
    stream.flush()?;
    let _ = stream.shutdown(std::net::Shutdown::Write);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn routes() {
        let ok = route(b"GET / HTTP/1.1\r\nHost: x\r\n\r\n");
        assert_eq!(ok.status, "200 OK");
        assert!(ok.send_body);
        assert_eq!(ok.body, Body::Page);
        assert_eq!(
            route(b"GET /player.html?x=1 HTTP/1.0\r\n\r\n").status,
            "200 OK"
        );
        let head = route(b"HEAD / HTTP/1.1\r\n\r\n");
        assert_eq!((head.status, head.send_body), ("200 OK", false));
        assert_eq!(
            route(b"GET /etc/passwd HTTP/1.1\r\n\r\n").status,
            "404 Not Found"
        );
        let post = route(b"POST / HTTP/1.1\r\n\r\n");
        assert_eq!(post.status, "405 Method Not Allowed");
        assert!(post.allow);
        assert_eq!(route(b"garbage\r\n\r\n").status, "400 Bad Request");
        assert_eq!(route(b"GET / FTP/1\r\n\r\n").status, "400 Bad Request");
    }

    #[test]
    fn titles_and_file_urls() {
        assert_eq!(title_of(Path::new("out/kneebend.json")), "kneebend");
        assert_eq!(title_of(Path::new("-")), "frames");
        let url = file_url(Path::new("/no/such dir/a#b.html"));
        assert_eq!(url, "file:///no/such%20dir/a%23b.html");
    }
}
