//! A bound on how deeply a study's YAML nests, found by a linear scan before the parser sees
//! the text. The YAML parser's time grows with the square of the depth: a title nested 100 000
//! flow mappings deep (500 kB) took 112 s before its error. The paper's study nests 5 deep.
//!
//! The scan counts what opens a level: a flow `{` or `[` (outside quoted scalars and comments),
//! a block sequence's `- ` at the start of a line's content (`- - - x` nests three), and each
//! deeper indentation of a block line. It over-counts only the indentation of a block scalar's
//! lines (`|`, `>`), which is harmless at this bound.

/// Deepest nesting a study may have.
pub const MAX_NESTING: usize = 64;

/// The line and column (from 1) where `text` nests deeper than [`MAX_NESTING`], if it does.
pub fn too_deep(text: &str) -> Option<(usize, usize)> {
    let mut flow = 0usize;
    let mut quote: Option<char> = None;
    let mut indents: Vec<usize> = Vec::new();
    for (l, line) in text.lines().enumerate() {
        let mut dashes = 0usize;
        let mut at_content_start = quote.is_none() && flow == 0;
        if at_content_start {
            let content = line.trim_start_matches(' ');
            if !content.is_empty() && !content.starts_with('#') {
                let indent = line.len() - content.len();
                while indents.last().is_some_and(|&i| i >= indent) {
                    indents.pop();
                }
                indents.push(indent);
            }
        }
        let mut previous = ' ';
        for (c, ch) in line.chars().enumerate() {
            match quote {
                Some('"') if ch == '\\' && previous == '\\' => {
                    previous = ' ';
                    continue;
                }
                Some(q) if ch == q && !(q == '"' && previous == '\\') => quote = None,
                Some(_) => {}
                None => {
                    let token_start = matches!(previous, ' ' | '\t' | '[' | '{' | ',' | ':');
                    match ch {
                        '#' if token_start => break,
                        '\'' | '"' if token_start => quote = Some(ch),
                        '{' | '[' => flow += 1,
                        '}' | ']' => flow = flow.saturating_sub(1),
                        '-' if at_content_start => dashes += 1,
                        ' ' => {}
                        _ => at_content_start = false,
                    }
                    if ch != '-' && ch != ' ' {
                        at_content_start = false;
                    }
                    if indents.len() + dashes + flow > MAX_NESTING {
                        return Some((l + 1, c + 1));
                    }
                }
            }
            previous = ch;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flow_block_and_sequence_nesting_count_quotes_and_comments_do_not() {
        assert_eq!(too_deep("a: {b: [1, 2]}\nc:\n  d: 1\n"), None);
        let deep = format!("title: {}x{}\n", "{a: ".repeat(100), "}".repeat(100));
        // The title line is one level; its 64th `{` (column 8 + 4 · 63) is one too many.
        assert_eq!(too_deep(&deep), Some((1, 8 + 4 * (MAX_NESTING - 1))));
        let quoted = format!("title: '{}'\n# {}\n", "{".repeat(100), "[".repeat(100));
        assert_eq!(too_deep(&quoted), None);
        assert!(too_deep(&format!("a: {}x\n", "- ".repeat(100))).is_none());
        assert!(too_deep(&format!("{}x\n", "- ".repeat(100))).is_some());
        let block: String = (0..100)
            .map(|i| format!("{}k{i}:\n", " ".repeat(i)))
            .collect();
        assert!(too_deep(&block).is_some());
        let study =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper.yaml"))
                .unwrap();
        assert_eq!(too_deep(&study), None);
    }
}
