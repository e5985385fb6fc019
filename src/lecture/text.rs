//! A step's Markdown as plain text (the handout caption) and its quotes of the lecture.

/// `text` with the lecture's inline markup taken out, so a quote written in a step's Markdown
/// and the slide it comes from read the same: `$`, `*` and backticks dropped, `\approx` as ≈,
/// `\rightarrow` and → as `->` (the caption font has no arrow), braces as parentheses
/// (`^{2.2}` as `^(2.2)`), whitespace runs as one space.
pub fn normalize(text: &str) -> String {
    let replaced = text
        .replace("\\approx", "≈")
        .replace("\\rightarrow", "->")
        .replace('→', "->")
        .replace('{', "(")
        .replace('}', ")")
        .replace(['$', '*', '`'], "");
    replaced.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The lines of `markdown` quoted from the lecture (those starting with "> "), normalized.
pub fn quotes(markdown: &str) -> Vec<String> {
    markdown.lines().filter_map(|l| l.trim_start().strip_prefix('>')).map(normalize).filter(|q| !q.is_empty()).collect()
}

/// What a line of [`plain`] text is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A paragraph, bullet item or quote: wrapped freely.
    Prose,
    /// A line of a code block, spaces kept.
    Code,
    /// A table row, its cells separated by tabs.
    Row,
}

/// `markdown` as plain lines: one per paragraph, bullet item, quote, table row or code line.
/// Emphasis and code marks are dropped, bullets become "• ", quotes get quotation marks, a
/// table's separator row is left out; code lines keep their spaces.
pub fn plain(markdown: &str) -> Vec<(String, Kind)> {
    let (mut out, mut para, mut in_code) = (Vec::new(), Vec::<String>::new(), false);
    let flush = |para: &mut Vec<String>, out: &mut Vec<(String, Kind)>| {
        if !para.is_empty() {
            out.push((normalize(&para.join(" ")), Kind::Prose));
            para.clear();
        }
    };
    for line in markdown.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            flush(&mut para, &mut out);
            in_code = !in_code;
            continue;
        }
        if in_code {
            out.push((line.trim_end().to_owned(), Kind::Code));
            continue;
        }
        if t.is_empty() {
            flush(&mut para, &mut out);
        } else if let Some(cells) = t.strip_prefix('|') {
            flush(&mut para, &mut out);
            let cells: Vec<&str> = cells.trim_end_matches('|').split('|').map(str::trim).collect();
            if !cells.iter().all(|c| c.chars().all(|ch| ch == '-' || ch == ':')) {
                out.push((cells.iter().map(|c| normalize(c)).collect::<Vec<_>>().join("\t"), Kind::Row));
            }
        } else if let Some(item) = t.strip_prefix("- ").or_else(|| t.strip_prefix("* ")) {
            flush(&mut para, &mut out);
            para.push(format!("• {item}"));
        } else if let Some(q) = t.strip_prefix('>') {
            flush(&mut para, &mut out);
            para.push(format!("“{}”", q.trim()));
            flush(&mut para, &mut out);
        } else {
            para.push(t.trim_start_matches('#').trim().to_owned());
        }
    }
    flush(&mut para, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_matches_slides_and_steps() {
        assert_eq!(
            normalize("becomes $(0.5, 0.0, 0.0)^{1/2.2} \\approx (0.73, 0.0, 0.0)$"),
            normalize("becomes (0.5, 0.0, 0.0)^(1/2.2) ≈ (0.73, 0.0, 0.0)")
        );
        assert_eq!(normalize("The higher *num*  the\n more"), "The higher num the more");
    }

    #[test]
    fn plain_text_of_markdown() {
        let md = "Intro **bold** and `code`\nstill intro.\n\n- item one\n> a quote\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n```\n  x = 1;\n```";
        let text: Vec<String> = plain(md).into_iter().map(|(t, _)| t).collect();
        assert_eq!(text, ["Intro bold and code still intro.", "• item one", "“a quote”", "a\tb", "1\t2", "  x = 1;"]);
        let kinds: Vec<Kind> = plain(md).into_iter().map(|(_, k)| k).collect();
        assert_eq!(kinds, [Kind::Prose, Kind::Prose, Kind::Prose, Kind::Row, Kind::Row, Kind::Code]);
        assert_eq!(quotes(md), ["a quote"]);
    }
}
