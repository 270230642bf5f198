//! Where each value of a RON text starts, by field path (`shapes[2].radius` → line 14, col 9).
//!
//! serde hands the builder values without positions, so a semantic error (a negative radius)
//! would have only its path. This scanner walks the text's structure once, token by token,
//! and records the position of every field and list element. It never fails: on text it does
//! not understand it simply records less (the text has already been parsed by `ron` when it
//! runs, so that does not happen for files that reach validation).

use std::collections::HashMap;

/// Value positions by path (1-based line and column).
#[derive(Clone, Debug, Default)]
pub struct Spans {
    map: HashMap<String, (usize, usize)>,
}

impl Spans {
    /// Scan `text`.
    #[must_use]
    pub fn scan(text: &str) -> Spans {
        let tokens = tokenize(text);
        let mut s = Spans::default();
        let mut i = 0;
        s.value(&tokens, &mut i, String::new(), 0);
        s
    }

    /// Line and column of the value at `path`, or of its nearest recorded ancestor.
    #[must_use]
    pub fn find(&self, path: &str) -> Option<(usize, usize)> {
        let mut p = path;
        loop {
            if let Some(&pos) = self.map.get(p) {
                return Some(pos);
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }

    fn value(&mut self, t: &[Token], i: &mut usize, path: String, depth: usize) {
        if depth > 256 {
            return;
        }
        let Some(tok) = t.get(*i) else { return };
        self.map.entry(path.clone()).or_insert(tok.pos);
        match tok.kind {
            Kind::Ident => {
                *i += 1;
                if matches!(
                    t.get(*i),
                    Some(Token {
                        kind: Kind::Open('('),
                        ..
                    })
                ) {
                    self.group(t, i, &path, depth);
                }
            }
            Kind::Open('(') => self.group(t, i, &path, depth),
            Kind::Open('[') => {
                *i += 1;
                self.seq(t, i, &path, ']', depth);
            }
            Kind::Open('{') => {
                *i += 1;
                self.seq(t, i, &path, '}', depth);
            }
            _ => *i += 1,
        }
    }

    /// `( ... )`: a struct when it starts with `name:`, else a tuple.
    fn group(&mut self, t: &[Token], i: &mut usize, path: &str, depth: usize) {
        *i += 1; // '('
        let is_struct = matches!(
            (t.get(*i), t.get(*i + 1)),
            (
                Some(Token {
                    kind: Kind::Ident,
                    ..
                }),
                Some(Token {
                    kind: Kind::Colon,
                    ..
                })
            )
        );
        if !is_struct {
            self.seq(t, i, path, ')', depth);
            return;
        }
        while let Some(tok) = t.get(*i) {
            match tok.kind {
                Kind::Close(')') => {
                    *i += 1;
                    return;
                }
                Kind::Comma => *i += 1,
                Kind::Ident if matches!(t.get(*i + 1).map(|x| x.kind), Some(Kind::Colon)) => {
                    let name = &tok.text;
                    let field = if path.is_empty() {
                        name.clone()
                    } else {
                        format!("{path}.{name}")
                    };
                    *i += 2;
                    self.value(t, i, field, depth + 1);
                }
                Kind::Close(_) => return,
                _ => *i += 1,
            }
        }
    }

    /// Elements up to `close` (the opening bracket already consumed), indexed `[n]`.
    fn seq(&mut self, t: &[Token], i: &mut usize, path: &str, close: char, depth: usize) {
        let mut n = 0;
        while let Some(tok) = t.get(*i) {
            match tok.kind {
                Kind::Close(c) if c == close => {
                    *i += 1;
                    return;
                }
                Kind::Close(_) => return,
                Kind::Comma => {
                    *i += 1;
                    n += 1;
                }
                _ => {
                    let before = *i;
                    self.value(t, i, format!("{path}[{n}]"), depth + 1);
                    // A map's `key: value`: skip the colon and record the value too.
                    if matches!(t.get(*i).map(|x| x.kind), Some(Kind::Colon)) {
                        *i += 1;
                        self.value(t, i, format!("{path}[{n}]"), depth + 1);
                    }
                    if *i == before {
                        *i += 1;
                    }
                }
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Ident,
    Scalar,
    Open(char),
    Close(char),
    Colon,
    Comma,
}

#[derive(Clone, Debug)]
struct Token {
    kind: Kind,
    text: String,
    pos: (usize, usize),
}

fn tokenize(text: &str) -> Vec<Token> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let (mut line, mut col) = (1usize, 1usize);
    let mut i = 0;
    let advance = |i: &mut usize, line: &mut usize, col: &mut usize, chars: &[char]| {
        let c = chars[*i];
        *i += 1;
        if c == '\n' {
            *line += 1;
            *col = 1;
        } else {
            *col += 1;
        }
    };
    while i < chars.len() {
        let c = chars[i];
        let pos = (line, col);
        if c.is_whitespace() {
            advance(&mut i, &mut line, &mut col, &chars);
        } else if c == '/' && chars.get(i + 1) == Some(&'/') {
            while i < chars.len() && chars[i] != '\n' {
                advance(&mut i, &mut line, &mut col, &chars);
            }
        } else if c == '/' && chars.get(i + 1) == Some(&'*') {
            advance(&mut i, &mut line, &mut col, &chars);
            advance(&mut i, &mut line, &mut col, &chars);
            while i < chars.len() && !(chars[i] == '*' && chars.get(i + 1) == Some(&'/')) {
                advance(&mut i, &mut line, &mut col, &chars);
            }
            if i < chars.len() {
                advance(&mut i, &mut line, &mut col, &chars);
                advance(&mut i, &mut line, &mut col, &chars);
            }
        } else if c == '"' || c == '\'' {
            advance(&mut i, &mut line, &mut col, &chars);
            while i < chars.len() && chars[i] != c {
                if chars[i] == '\\' && i + 1 < chars.len() {
                    advance(&mut i, &mut line, &mut col, &chars);
                }
                advance(&mut i, &mut line, &mut col, &chars);
            }
            if i < chars.len() {
                advance(&mut i, &mut line, &mut col, &chars);
            }
            out.push(Token {
                kind: Kind::Scalar,
                text: String::new(),
                pos,
            });
        } else if matches!(c, '(' | '[' | '{') {
            advance(&mut i, &mut line, &mut col, &chars);
            out.push(Token {
                kind: Kind::Open(c),
                text: String::new(),
                pos,
            });
        } else if matches!(c, ')' | ']' | '}') {
            advance(&mut i, &mut line, &mut col, &chars);
            out.push(Token {
                kind: Kind::Close(c),
                text: String::new(),
                pos,
            });
        } else if c == ':' || c == ',' {
            advance(&mut i, &mut line, &mut col, &chars);
            out.push(Token {
                kind: if c == ':' { Kind::Colon } else { Kind::Comma },
                text: String::new(),
                pos,
            });
        } else {
            let start = i;
            while i < chars.len()
                && !chars[i].is_whitespace()
                && !matches!(
                    chars[i],
                    '(' | ')' | '[' | ']' | '{' | '}' | ':' | ',' | '"'
                )
            {
                advance(&mut i, &mut line, &mut col, &chars);
            }
            let word: String = chars[start..i].iter().collect();
            let ident = word
                .chars()
                .next()
                .is_some_and(|ch| ch.is_alphabetic() || ch == '_')
                && !matches!(word.as_str(), "true" | "false" | "inf" | "NaN");
            out.push(Token {
                kind: if ident { Kind::Ident } else { Kind::Scalar },
                text: word,
                pos,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_fields_and_list_elements() {
        let text = "(\n  shapes: [\n    Sphere(radius: 1.0),\n    Box(half: (1, 2, 3), at: Some((0, 1, 0))),\n  ],\n)";
        let s = Spans::scan(text);
        assert_eq!(s.find("shapes[0].radius"), Some((3, 20)));
        assert_eq!(s.find("shapes[1].half"), Some((4, 15)));
        assert_eq!(s.find("shapes[1].at"), Some((4, 30)));
        assert_eq!(s.find("shapes[1].nothing"), Some((4, 5)));
        assert_eq!(s.find("shapes[1]"), Some((4, 5)));
    }
}
