//! Test helpers for the renderers: an XML parse of SVG text (quick-xml) and
//! a tag-balance check of the HTML we emit.

use quick_xml::events::Event;
use quick_xml::Reader;

/// What an SVG document contains.
#[derive(Debug, Default)]
pub struct SvgInfo {
    /// Element names in document order (start and empty tags).
    pub elements: Vec<String>,
    /// Unescaped text of every `<text>` element, trimmed.
    pub texts: Vec<String>,
}

impl SvgInfo {
    pub fn count(&self, element: &str) -> usize {
        self.elements.iter().filter(|e| *e == element).count()
    }

    pub fn has_text(&self, s: &str) -> bool {
        self.texts.iter().any(|t| t.contains(s))
    }

    pub fn text_count(&self, s: &str) -> usize {
        self.texts.iter().filter(|t| *t == s).count()
    }
}

/// Parses `svg` as XML; panics (with the reason) unless it is well formed
/// with a single `<svg>` root and balanced elements.
pub fn parse_svg(svg: &str) -> SvgInfo {
    let mut r = Reader::from_str(svg);
    r.check_end_names(true);
    r.trim_text(true);
    let mut buf = Vec::new();
    let mut info = SvgInfo::default();
    let mut stack: Vec<String> = Vec::new();
    let mut roots = 0;
    loop {
        let ev = r
            .read_event(&mut buf)
            .unwrap_or_else(|e| panic!("SVG is not XML at {}: {e}", r.buffer_position()));
        match ev {
            Event::Start(e) => {
                let name = String::from_utf8(e.name().to_vec()).unwrap();
                if stack.is_empty() {
                    roots += 1;
                }
                info.elements.push(name.clone());
                stack.push(name);
            }
            Event::Empty(e) => {
                if stack.is_empty() {
                    roots += 1;
                }
                info.elements
                    .push(String::from_utf8(e.name().to_vec()).unwrap());
            }
            Event::End(e) => {
                let name = String::from_utf8(e.name().to_vec()).unwrap();
                assert_eq!(
                    stack.pop().as_deref(),
                    Some(name.as_str()),
                    "unbalanced </{name}>"
                );
            }
            Event::Text(t) => {
                let s = t
                    .unescape_and_decode(&r)
                    .unwrap_or_else(|e| panic!("bad text/entity: {e}"));
                if stack.last().map(String::as_str) == Some("text") {
                    info.texts.push(s.trim().to_string());
                } else {
                    assert!(s.trim().is_empty(), "stray text {s:?}");
                }
            }
            Event::Eof => break,
            _ => {}
        }
        buf.clear();
    }
    assert!(stack.is_empty(), "unclosed elements {stack:?}");
    assert_eq!(roots, 1, "one root element");
    assert_eq!(info.elements.first().map(String::as_str), Some("svg"));
    info
}

/// HTML void elements (no end tag).
const VOID: [&str; 8] = ["meta", "br", "img", "hr", "input", "link", "col", "wbr"];

/// Checks that every element of `html` is closed in order (void elements
/// and `/>` self-closing tags excepted), that text and attribute values
/// contain no raw `<`, and that every `&` starts an entity. Returns the
/// start tags' names in order.
pub fn check_html(html: &str) -> Vec<String> {
    let mut stack: Vec<String> = Vec::new();
    let mut names = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find('<') {
        check_text(&rest[..i]);
        let after = &rest[i + 1..];
        if after.starts_with("!--") {
            let end = after.find("-->").expect("unclosed comment");
            rest = &after[end + 3..];
            continue;
        }
        let end = after.find('>').expect("unclosed tag");
        let tag = &after[..end];
        assert!(!tag.contains('<'), "`<` inside tag <{tag}>");
        rest = &after[end + 1..];
        if tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let name = name.trim().to_ascii_lowercase();
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.as_str()),
                "unbalanced </{name}>"
            );
            continue;
        }
        let name: String = tag
            .split(|c: char| c.is_whitespace() || c == '/')
            .next()
            .unwrap()
            .to_ascii_lowercase();
        names.push(name.clone());
        if tag.ends_with('/') || VOID.contains(&name.as_str()) {
            continue;
        }
        if name == "style" || name == "script" {
            let close = format!("</{name}>");
            let end = rest.find(&close).expect("unclosed raw-text element");
            rest = &rest[end + close.len()..];
            continue;
        }
        stack.push(name);
    }
    check_text(rest);
    assert!(stack.is_empty(), "unclosed elements {stack:?}");
    names
}

fn check_text(t: &str) {
    let mut rest = t;
    while let Some(i) = rest.find('&') {
        let after = &rest[i + 1..];
        let end = after.find(';').unwrap_or(usize::MAX);
        let ent = if end < 12 { &after[..end] } else { "" };
        let ok = !ent.is_empty()
            && (ent.chars().all(|c| c.is_ascii_alphanumeric())
                || (ent.starts_with('#') && ent[1..].chars().all(|c| c.is_ascii_alphanumeric())));
        assert!(ok, "bare `&` in {:?}", &rest[i..(i + 20).min(rest.len())]);
        rest = after;
    }
}
