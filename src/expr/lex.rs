//! The lexer: numbers, names, operators and parentheses, located by byte offset.

use super::parse::{error, ParseError};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Tok {
    Num,
    Ident,
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    End,
}

#[derive(Clone, Copy, Debug)]
pub(super) struct Token {
    pub tok: Tok,
    pub offset: usize,
    pub len: usize,
}

/// Splits the source into tokens, ending with `End`.
pub(super) fn lex(src: &str) -> Result<Vec<Token>, ParseError> {
    let bytes = src.as_bytes();
    let mut toks = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        let tok = match c {
            b' ' | b'\t' | b'\n' | b'\r' => {
                i += 1;
                continue;
            }
            b'0'..=b'9' | b'.' => {
                i = number_end(bytes, i);
                if !bytes[start..i].iter().any(u8::is_ascii_digit) {
                    return Err(error(start, 1, "expected a digit before or after `.`"));
                }
                Tok::Num
            }
            b'a'..=b'z' | b'A'..=b'Z' | b'_' => {
                while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                    i += 1;
                }
                Tok::Ident
            }
            _ => {
                i += 1;
                match c {
                    b'+' => Tok::Plus,
                    b'-' => Tok::Minus,
                    b'*' => Tok::Star,
                    b'/' => Tok::Slash,
                    b'^' => Tok::Caret,
                    b'(' => Tok::LParen,
                    b')' => Tok::RParen,
                    b',' => Tok::Comma,
                    _ => {
                        let ch = src[start..]
                            .chars()
                            .next()
                            .expect("internal: char at offset");
                        return Err(error(
                            start,
                            ch.len_utf8(),
                            format!("unexpected character `{ch}`"),
                        ));
                    }
                }
            }
        };
        toks.push(Token {
            tok,
            offset: start,
            len: i - start,
        });
    }
    toks.push(Token {
        tok: Tok::End,
        offset: src.len(),
        len: 0,
    });
    Ok(toks)
}

/// End of the number starting at `i`: digits, an optional fraction, an optional exponent
/// (taken only when digits follow the `e` and its sign).
fn number_end(b: &[u8], mut i: usize) -> usize {
    let digits = |b: &[u8], mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    i = digits(b, i);
    if i < b.len() && b[i] == b'.' {
        i = digits(b, i + 1);
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            i = digits(b, j);
        }
    }
    i
}
