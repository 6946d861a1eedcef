//! A look at the raw text before any XML parser sees it.
//!
//! roxmltree's tokenizer and urdf-rs' XML reader both recurse once per nested element, so a
//! document nested some ten thousand levels deep overflows the stack (an abort, not an error).
//! URDF nests about six levels (robot, link, visual, geometry, mesh), so the nesting is measured
//! here with a flat scan and refused past [`MAX_XML_DEPTH`]. A DOCTYPE is refused too: URDF has
//! no use for one, and its entities could smuggle nesting past the scan.

/// The deepest element nesting accepted.
pub const MAX_XML_DEPTH: usize = 64;

/// What the scan refuses, with the 1-based line and column of the offending `<`.
#[derive(Debug, PartialEq)]
pub(crate) struct Refusal {
    pub line: u32,
    pub column: u32,
    pub message: String,
}

/// Scans `text` for element nesting deeper than [`MAX_XML_DEPTH`] and for a DOCTYPE, skipping
/// comments, CDATA, processing instructions and quoted attribute values. It only bounds the
/// depth: malformed markup is left for the parser to report.
pub(crate) fn check_nesting(text: &str) -> Result<(), Refusal> {
    let b = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    while let Some(off) = b[i..].iter().position(|&c| c == b'<') {
        let at = i + off;
        let rest = &b[at..];
        let skip_to = |end: &[u8]| find(b, at, end).map_or(b.len(), |e| e + end.len());
        if rest.starts_with(b"<!--") {
            i = skip_to(b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(b"?>");
        } else if rest.starts_with(b"<!") {
            return Err(refusal(
                text,
                at,
                "a DOCTYPE or other <! declaration: URDF does not use them".into(),
            ));
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = at + 2;
        } else {
            let (end, self_closing) = tag_end(b, at + 1);
            if !self_closing {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    return Err(refusal(
                        text,
                        at,
                        format!("elements nested more than {MAX_XML_DEPTH} deep"),
                    ));
                }
            }
            i = end;
        }
        if i >= b.len() {
            break;
        }
    }
    Ok(())
}

/// First index `>= from` where `needle` starts.
fn find(b: &[u8], from: usize, needle: &[u8]) -> Option<usize> {
    b[from..]
        .windows(needle.len())
        .position(|w| w == needle)
        .map(|p| from + p)
}

/// From just after `<`: the index after the tag's `>` (quoted values skipped) and whether the
/// tag closes itself (`/>`).
fn tag_end(b: &[u8], mut i: usize) -> (usize, bool) {
    let mut quote = None;
    let mut last = 0u8;
    while i < b.len() {
        let c = b[i];
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == b'"' || c == b'\'' => quote = Some(c),
            None if c == b'>' => return (i + 1, last == b'/'),
            None if !c.is_ascii_whitespace() => last = c,
            None => {}
        }
        i += 1;
    }
    (b.len(), false)
}

fn refusal(text: &str, at: usize, message: String) -> Refusal {
    let before = &text[..at];
    let line = 1 + before.matches('\n').count();
    let column = 1 + before.rsplit('\n').next().map_or(0, |l| l.chars().count());
    Refusal {
        line: u32::try_from(line).unwrap_or(u32::MAX),
        column: u32::try_from(column).unwrap_or(u32::MAX),
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_markup_passes() {
        let text = r#"<?xml version="1.0"?><!-- <a><a><a> --><robot name="r>x">
            <link name="b"><visual><geometry><box size="1 1 1"/></geometry></visual></link>
            <x><![CDATA[<a><a>]]></x></robot>"#;
        assert_eq!(check_nesting(text), Ok(()));
    }

    #[test]
    fn deep_nesting_is_refused_at_its_line() {
        let text = format!(
            "<robot>\n{}{}</robot>",
            "<a>".repeat(100_000),
            "</a>".repeat(100_000)
        );
        let r = check_nesting(&text).unwrap_err();
        assert_eq!(r.line, 2);
        assert_eq!(r.column as usize, 1 + 3 * (MAX_XML_DEPTH - 1));
        assert!(r.message.contains("nested more than 64"), "{}", r.message);
    }

    #[test]
    fn siblings_and_self_closing_tags_do_not_add_up() {
        let text = format!("<robot>{}</robot>", "<a/><b></b>".repeat(10_000));
        assert_eq!(check_nesting(&text), Ok(()));
    }

    #[test]
    fn doctype_is_refused() {
        let r = check_nesting("<?xml version=\"1.0\"?>\n<!DOCTYPE r [<!ENTITY a \"x\">]><r/>")
            .unwrap_err();
        assert_eq!((r.line, r.column), (2, 1));
    }
}
