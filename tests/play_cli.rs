//! End-to-end tests of `skelsim play`: the page it writes (the frames embedded, nothing
//! fetched from anywhere), exit codes for bad inputs, and `--serve` answering on a free
//! port. The page's behaviour in a browser is tested in headless Chromium by tests/player
//! (scripts/test-player.sh).

mod common;
use common::{kneebend, skelsim, stderr_of};
use std::io::{BufRead, BufReader, Read, Write};
use std::process::Stdio;
use std::time::{Duration, Instant};

#[test]
fn play_writes_a_self_contained_page_with_the_frames_in_it() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let page_path = dir.path().join("kneebend.html");
    let assert = skelsim()
        .arg("play")
        .arg(&frames)
        .arg("-o")
        .arg(&page_path)
        .args(["--open-browser", "no"])
        .assert()
        .success();
    let stderr = stderr_of(assert.get_output());
    assert!(
        stderr.contains("wrote") && stderr.contains("joints"),
        "{stderr}"
    );
    let page = std::fs::read_to_string(&page_path).unwrap();
    let json = std::fs::read_to_string(&frames).unwrap();
    assert!(page.starts_with("<!doctype html>"));
    assert!(page.contains("<title>kneebend</title>"));
    // The frames, whole (the kneebend has no `<` to escape).
    assert!(
        page.contains(json.trim_end()),
        "the frames JSON is embedded"
    );
    assert!(page.contains(r#"<script type="application/json" id="frames">{"format":"skel-frames""#));
    // Nothing comes from the network or another file.
    assert!(!page.contains("http://"), "no http URL");
    assert!(!page.contains("https://"), "no https URL");
    assert!(
        !page.contains("src="),
        "no src attribute (scripts, images, frames)"
    );
    assert!(!page.contains("<link"), "no linked style sheets or fonts");
    assert!(!page.contains("@import") && !page.contains("url("));
    for id in [
        "play",
        "reverse",
        "pause",
        "step-back",
        "step-forward",
        "trace",
        "loop",
        "speed",
        "scrub",
        "view",
        "frame",
    ] {
        assert!(
            page.contains(&format!("id=\"{id}\"")),
            "#{id} is on the page"
        );
    }
}

#[test]
fn play_reads_stdin_and_writes_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let assert = skelsim()
        .args(["play", "-", "-o", "-"])
        .write_stdin(std::fs::read(&frames).unwrap())
        .assert()
        .success();
    let page = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    assert!(page.contains("<title>frames</title>"));
    assert!(page.contains(r#""format":"skel-frames""#));
}

#[test]
fn a_joint_name_cannot_break_out_of_the_page() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("evil.json");
    std::fs::write(
        &frames,
        r#"{"format":"skel-frames","version":1,"fps":30,
 "joints":[{"name":"body","parent":null,"axes":["x","y","z"]},
           {"name":"</script><script>alert(1)</script><!--","parent":0,"axes":["x"]}],
 "frames":[{"positions":[[0,0,0],[0,1,0]],"orientations":[[0,0,0,1],[0,0,0,1]],"angles":[[0,0,0],[5]]}]}"#,
    )
    .unwrap();
    let page_path = dir.path().join("evil.html");
    skelsim()
        .arg("play")
        .arg(&frames)
        .arg("-o")
        .arg(&page_path)
        .assert()
        .success();
    let page = std::fs::read_to_string(&page_path).unwrap();
    assert!(!page.contains("<script>alert"));
    assert!(!page.contains("<!--"));
    assert!(page.contains(r"\u003c/script>\u003cscript>alert(1)\u003c/script>\u003c!--"));
}

#[test]
fn exit_codes_for_bad_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.html");

    // A file that does not exist: I/O, 2.
    let missing = skelsim()
        .arg("play")
        .arg(dir.path().join("nope.json"))
        .arg("-o")
        .arg(&out)
        .assert()
        .code(2);
    assert!(stderr_of(missing.get_output()).contains("cannot read"));

    // Garbled JSON: 1, and no page.
    let garbled = dir.path().join("garbled.json");
    std::fs::write(
        &garbled,
        "{\"format\": \"skel-frames\", \"version\": 1, \"fps\":",
    )
    .unwrap();
    let bad = skelsim()
        .arg("play")
        .arg(&garbled)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(1);
    assert!(
        stderr_of(bad.get_output()).contains("is not a valid frames file"),
        "{}",
        stderr_of(bad.get_output())
    );
    assert!(!out.exists(), "nothing written for a bad input");

    // Valid JSON that is not frames: 1.
    let other = dir.path().join("other.json");
    std::fs::write(&other, r#"{"hello": "world"}"#).unwrap();
    skelsim()
        .arg("play")
        .arg(&other)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(1);

    // Not UTF-8: 1.
    let binary = dir.path().join("binary.json");
    std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x81]).unwrap();
    skelsim()
        .arg("play")
        .arg(&binary)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(1);

    // CSV frames: 1, with a hint.
    let csv = dir.path().join("frames.csv");
    std::fs::write(&csv, "frame,joint,x,y,z\n").unwrap();
    let csv_run = skelsim()
        .arg("play")
        .arg(&csv)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(1);
    assert!(stderr_of(csv_run.get_output()).contains("--format json"));

    // Usage: no -o and no --serve; an unknown flag.
    let frames = kneebend(dir.path());
    skelsim().arg("play").arg(&frames).assert().code(2);
    skelsim()
        .arg("play")
        .arg(&frames)
        .args(["-o", "x.html", "--bogus"])
        .assert()
        .code(2);
    // An output folder that does not exist: I/O, 2.
    skelsim()
        .arg("play")
        .arg(&frames)
        .arg("-o")
        .arg(dir.path().join("no/such/dir/p.html"))
        .assert()
        .code(2);
}

/// Kills the child when the test ends, however it ends.
struct Child(std::process::Child);

impl Drop for Child {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn get(host_port: &str, path: &str, method: &str) -> (String, Vec<u8>) {
    let mut stream = std::net::TcpStream::connect(host_port).expect("connect to the server");
    stream
        .set_read_timeout(Some(Duration::from_secs(20)))
        .unwrap();
    write!(
        stream,
        "{method} {path} HTTP/1.1\r\nHost: {host_port}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut response = Vec::new();
    stream.read_to_end(&mut response).unwrap();
    let split = response
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a response head");
    let head = String::from_utf8_lossy(&response[..split]).into_owned();
    (head, response[split + 4..].to_vec())
}

#[test]
fn serve_answers_a_get_on_a_free_port() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let bin = assert_cmd::cargo::cargo_bin("skelsim");
    let mut child = Child(
        std::process::Command::new(bin)
            .arg("play")
            .arg(&frames)
            .args(["--serve", "--port", "0", "--open-browser", "no"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start skelsim play --serve"),
    );
    // The URL is the first line of standard output.
    let stdout = child.0.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = BufReader::new(stdout).read_line(&mut line);
        let _ = tx.send(line);
    });
    let line = rx
        .recv_timeout(Duration::from_secs(60))
        .expect("skelsim printed its URL");
    let url = line.trim();
    let host_port = url
        .strip_prefix("http://")
        .and_then(|r| r.strip_suffix('/'))
        .unwrap_or_else(|| panic!("a URL like http://127.0.0.1:PORT/, not {url:?}"));
    assert!(host_port.starts_with("127.0.0.1:"), "{host_port}");
    assert_ne!(host_port, "127.0.0.1:0");

    let started = Instant::now();
    let (head, body) = get(host_port, "/", "GET");
    assert!(head.starts_with("HTTP/1.1 200 OK"), "{head}");
    assert!(
        head.contains("Content-Type: text/html; charset=utf-8"),
        "{head}"
    );
    let length: usize = head
        .lines()
        .find_map(|l| l.strip_prefix("Content-Length: "))
        .expect("a Content-Length")
        .parse()
        .unwrap();
    assert_eq!(length, body.len());
    let page = String::from_utf8(body).unwrap();
    assert!(page.contains(r#""format":"skel-frames""#));
    assert!(page.contains("<title>kneebend</title>"));

    // HEAD: the same head, no body; anything else: 404; not GET: 405.
    let (head, body) = get(host_port, "/", "HEAD");
    assert!(
        head.starts_with("HTTP/1.1 200 OK") && body.is_empty(),
        "{head}"
    );
    let (head, _) = get(host_port, "/../../etc/passwd", "GET");
    assert!(head.starts_with("HTTP/1.1 404"), "{head}");
    let (head, _) = get(host_port, "/", "POST");
    assert!(head.starts_with("HTTP/1.1 405"), "{head}");
    assert!(started.elapsed() < Duration::from_secs(30));

    // Still serving after all that.
    let (head, _) = get(host_port, "/player.html", "GET");
    assert!(head.starts_with("HTTP/1.1 200 OK"), "{head}");
    assert!(
        child.0.try_wait().unwrap().is_none(),
        "serving until killed"
    );
}

#[test]
fn serve_on_a_port_in_use_is_an_io_error() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let assert = skelsim()
        .arg("play")
        .arg(&frames)
        .args(["--serve", "--port", &port])
        .timeout(Duration::from_secs(60))
        .assert()
        .code(2);
    assert!(stderr_of(assert.get_output()).contains("cannot listen"));
}
