//! The player: one self-contained HTML page that plays a frames file in real time in a web
//! browser (Canvas 2D, no network, no build step). The page is `player.html` with the frames
//! JSON and a title put in; everything it does is in that file's script (docs/rendering.md,
//! "The player").

/// The page, with `{{TITLE}}` (twice: the document title and the heading) and
/// `{{FRAMES_JSON}}` (once, inside `<script type="application/json" id="frames">`) to fill.
pub const TEMPLATE: &str = include_str!("player.html");

/// The player page for a `skel-frames` JSON text, titled `title`.
///
/// The JSON is embedded as it is, except that every `<` becomes `\u003c` (the same string to
/// a JSON reader, and `<` can only stand inside strings in JSON), so nothing in it — a joint
/// named `</script>`, say — can end the script element or start an HTML comment. The title
/// is HTML-escaped. The placeholders are filled in one pass over the template, so neither
/// the title nor the JSON is searched for placeholders.
pub fn player_html(frames_json: &str, title: &str) -> String {
    let json = escape_json_for_script(frames_json);
    let title = escape_html(title);
    let mut out = String::with_capacity(TEMPLATE.len() + json.len() + 2 * title.len());
    let mut rest = TEMPLATE;
    while let Some(at) = rest.find("{{") {
        out.push_str(&rest[..at]);
        let tail = &rest[at..];
        if let Some(after) = tail.strip_prefix("{{TITLE}}") {
            out.push_str(&title);
            rest = after;
        } else if let Some(after) = tail.strip_prefix("{{FRAMES_JSON}}") {
            out.push_str(&json);
            rest = after;
        } else {
            out.push_str("{{");
            rest = &tail[2..];
        }
    }
    out.push_str(rest);
    out
}

/// JSON made safe inside a `<script>` element: `<` → `\u003c`.
pub fn escape_json_for_script(json: &str) -> String {
    json.replace('<', "\\u003c")
}

/// Text made safe in HTML content and attribute values.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const FRAMES: &str = r#"{"format":"skel-frames","version":1,"fps":30.0,
 "joints":[{"name":"body","parent":null,"axes":["x","y","z"]},
           {"name":"a</script><script>alert(1)</script><!--","parent":0,"axes":[]}],
 "frames":[{"positions":[[0,0,0],[0,1,0]],"orientations":[[0,0,0,1],[0,0,0,1]],"angles":[[0,0,0],[]]}]}"#;

    fn embedded(page: &str) -> &str {
        let open = r#"<script type="application/json" id="frames">"#;
        let start = page.find(open).expect("the frames script") + open.len();
        let len = page[start..].find("</script>").expect("its end");
        &page[start..start + len]
    }

    #[test]
    fn the_template_has_its_placeholders() {
        assert_eq!(TEMPLATE.matches("{{FRAMES_JSON}}").count(), 1);
        assert_eq!(TEMPLATE.matches("{{TITLE}}").count(), 2);
    }

    #[test]
    fn frames_are_embedded_whole_and_cannot_break_out() {
        let page = player_html(FRAMES, "kneebend");
        let inside = embedded(&page);
        // Nothing in the JSON ended the element early: the whole text is there, escaped.
        assert_eq!(inside, FRAMES.replace('<', "\\u003c"));
        assert!(!inside.contains('<'));
        assert!(!page.contains("{{"), "every placeholder filled");
        // The escaped text is still the same JSON.
        let unescaped = inside.replace("\\u003c", "<");
        assert_eq!(unescaped, FRAMES);
    }

    #[test]
    fn titles_are_escaped_and_not_searched_for_placeholders() {
        let page = player_html("{}", "<b>&\"{{FRAMES_JSON}}'");
        assert!(page.contains("<title>&lt;b&gt;&amp;&quot;{{FRAMES_JSON}}&#39;</title>"));
        assert_eq!(embedded(&page), "{}");
    }

    #[test]
    fn the_page_is_self_contained() {
        let page = player_html(FRAMES, "t");
        assert!(!page.contains("http://") && !page.contains("https://"));
        assert!(!page.contains(" src="), "no external scripts or images");
        assert!(!page.contains("<link"), "no external style sheets or fonts");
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
            assert!(page.contains(&format!("id=\"{id}\"")), "#{id}");
        }
    }
}
