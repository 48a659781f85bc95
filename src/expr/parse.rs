//! Lexer and recursive-descent parser with a nesting limit.

use super::literal::compare_to_literal;
use super::{BinOp, Expr, Func, Literal, Node, Var};
use std::cmp::Ordering;

/// The deepest nesting accepted: parentheses, function arguments, exponents and the depth of
/// the resulting tree (a chain `1+1+...+1` of n terms is n levels deep).
pub const MAX_DEPTH: usize = 200;

/// A syntax error, located by byte offset and length in the source.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message} (at byte {offset})")]
pub struct ParseError {
    /// Byte offset of the offending text in the source.
    pub offset: usize,
    /// Byte length of the offending text (0 at the end of the input).
    pub len: usize,
    /// What was found and what was expected.
    pub message: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Tok {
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
struct Token {
    tok: Tok,
    offset: usize,
    len: usize,
}

fn error(offset: usize, len: usize, message: impl Into<String>) -> ParseError {
    ParseError {
        offset,
        len,
        message: message.into(),
    }
}

/// Splits the source into tokens, ending with `End`.
fn lex(src: &str) -> Result<Vec<Token>, ParseError> {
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

/// Parses `src`; a variable outside `allowed` is an error naming the allowed ones.
pub fn parse(src: &str, allowed: &[Var]) -> Result<Expr, ParseError> {
    let toks = lex(src)?;
    let mut p = Parser {
        src,
        toks,
        pos: 0,
        allowed,
        depth: 0,
    };
    if p.peek().tok == Tok::End {
        return Err(error(
            0,
            0,
            "empty expression; expected a number, a variable, a function call or `(`",
        ));
    }
    let (root, _) = p.expr()?;
    let next = p.peek();
    match next.tok {
        Tok::End => Ok(Expr { root }),
        Tok::RParen => Err(error(next.offset, 1, "unmatched `)`")),
        _ => Err(error(
            next.offset,
            next.len,
            format!(
                "unexpected `{}` after a complete expression; expected an operator (+ - * / ^) or the end of the input",
                p.text(next)
            ),
        )),
    }
}

/// A subtree and its depth.
type Parsed = (Node, usize);

struct Parser<'a> {
    src: &'a str,
    toks: Vec<Token>,
    pos: usize,
    allowed: &'a [Var],
    depth: usize,
}

impl<'a> Parser<'a> {
    fn peek(&self) -> Token {
        self.toks[self.pos]
    }

    fn advance(&mut self) -> Token {
        let t = self.toks[self.pos];
        if t.tok != Tok::End {
            self.pos += 1;
        }
        t
    }

    fn text(&self, t: Token) -> &'a str {
        &self.src[t.offset..t.offset + t.len]
    }

    fn too_deep(&self, at: Token) -> ParseError {
        error(
            at.offset,
            at.len,
            format!("expression nested too deeply (more than {MAX_DEPTH} levels)"),
        )
    }

    /// Counts one level of recursion before taking it.
    fn enter(&mut self, at: Token) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.too_deep(at));
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.depth -= 1;
    }

    /// The node `op(l, r)`, refused when the tree gets too deep.
    fn binary(&self, op: BinOp, at: Token, l: Parsed, r: Parsed) -> Result<Parsed, ParseError> {
        let depth = 1 + l.1.max(r.1);
        if depth > MAX_DEPTH {
            return Err(self.too_deep(at));
        }
        Ok((Node::Bin(op, Box::new(l.0), Box::new(r.0)), depth))
    }

    fn expr(&mut self) -> Result<Parsed, ParseError> {
        self.enter(self.peek())?;
        let mut left = self.term()?;
        loop {
            let at = self.peek();
            let op = match at.tok {
                Tok::Plus => BinOp::Add,
                Tok::Minus => BinOp::Sub,
                _ => break,
            };
            self.advance();
            let right = self.term()?;
            left = self.binary(op, at, left, right)?;
        }
        self.leave();
        Ok(left)
    }

    fn term(&mut self) -> Result<Parsed, ParseError> {
        let mut left = self.unary()?;
        loop {
            let at = self.peek();
            let op = match at.tok {
                Tok::Star => BinOp::Mul,
                Tok::Slash => BinOp::Div,
                _ => break,
            };
            self.advance();
            let right = self.unary()?;
            left = self.binary(op, at, left, right)?;
        }
        Ok(left)
    }

    /// Leading minus signs are counted in a loop (no recursion); `-` of a number folds into
    /// the number when it is exact.
    fn unary(&mut self) -> Result<Parsed, ParseError> {
        let mut signs = Vec::new();
        while self.peek().tok == Tok::Minus {
            signs.push(self.advance());
        }
        let (mut node, mut depth) = self.power()?;
        for at in signs.into_iter().rev() {
            node = match node {
                Node::Num(v) => Node::Num(-v),
                other => {
                    depth += 1;
                    if depth > MAX_DEPTH {
                        return Err(self.too_deep(at));
                    }
                    Node::Neg(Box::new(other))
                }
            };
        }
        Ok((node, depth))
    }

    fn power(&mut self) -> Result<Parsed, ParseError> {
        let base = self.primary()?;
        let at = self.peek();
        if at.tok != Tok::Caret {
            return Ok(base);
        }
        self.advance();
        self.enter(at)?;
        let exponent = self.unary()?;
        self.leave();
        self.binary(BinOp::Pow, at, base, exponent)
    }

    fn primary(&mut self) -> Result<Parsed, ParseError> {
        let t = self.advance();
        match t.tok {
            Tok::Num => Ok((self.number(t)?, 1)),
            Tok::Ident => self.name(t),
            Tok::LParen => {
                let inner = self.expr()?;
                self.close(t, "`(`")?;
                Ok(inner)
            }
            Tok::End => Err(error(
                t.offset,
                0,
                "expected a number, a variable, a function call or `(`, found the end of the input",
            )),
            _ => Err(error(
                t.offset,
                t.len,
                format!(
                    "expected a number, a variable, a function call or `(`, found `{}`",
                    self.text(t)
                ),
            )),
        }
    }

    /// Expects the `)` matching `open`.
    fn close(&mut self, open: Token, what: &str) -> Result<(), ParseError> {
        let t = self.peek();
        if t.tok == Tok::RParen {
            self.advance();
            return Ok(());
        }
        let found = match t.tok {
            Tok::End => "the end of the input".to_string(),
            Tok::Comma => "`,` (functions take one argument)".to_string(),
            _ => format!("`{}`", self.text(t)),
        };
        Err(error(
            t.offset,
            t.len,
            format!(
                "expected `)` to close the {what} at byte {}, found {found}",
                open.offset
            ),
        ))
    }

    fn number(&self, t: Token) -> Result<Node, ParseError> {
        let text = self.text(t);
        let value: f64 = text
            .parse()
            .map_err(|_| error(t.offset, t.len, format!("malformed number `{text}`")))?;
        if !value.is_finite() {
            return Err(error(
                t.offset,
                t.len,
                format!("number `{text}` is too large for a double"),
            ));
        }
        // The decimal lies within half an ulp of `value`, on the side given by the comparison.
        Ok(match compare_to_literal(value, text) {
            Ordering::Equal => Node::Num(value),
            order => {
                let (lo, hi) = if order == Ordering::Less {
                    (value, value.next_up())
                } else {
                    (value.next_down(), value)
                };
                Node::Lit(Box::new(Literal {
                    text: text.into(),
                    value,
                    lo,
                    hi,
                }))
            }
        })
    }

    fn name(&mut self, t: Token) -> Result<Parsed, ParseError> {
        let name = self.text(t);
        let var = match name {
            "x" => Some(Var::X),
            "t" => Some(Var::T),
            _ => None,
        };
        if self.peek().tok == Tok::LParen {
            let Some(f) = Func::from_name(name) else {
                let message = if var.is_some() || name == "pi" {
                    format!("`{name}` is not a function; write `{name}*(...)` to multiply")
                } else {
                    let names: Vec<&str> = Func::ALL.iter().map(|f| f.name()).collect();
                    format!(
                        "unknown function `{name}`; expected one of {}",
                        names.join(", ")
                    )
                };
                return Err(error(t.offset, t.len, message));
            };
            let open = self.advance();
            let (arg, depth) = self.expr()?;
            self.close(open, &format!("argument of `{name}`"))?;
            if depth + 1 > MAX_DEPTH {
                return Err(self.too_deep(t));
            }
            return Ok((Node::Call(f, Box::new(arg)), depth + 1));
        }
        if let Some(v) = var {
            if !self.allowed.contains(&v) {
                return Err(error(
                    t.offset,
                    t.len,
                    format!(
                        "variable `{name}` is not allowed here; {}",
                        self.allowed_list()
                    ),
                ));
            }
            return Ok((Node::Var(v), 1));
        }
        if name == "pi" {
            return Ok((Node::Pi, 1));
        }
        let message = if Func::from_name(name).is_some() {
            format!("function `{name}` needs its argument in parentheses, e.g. `{name}(x)`")
        } else {
            let vars: String = self.allowed.iter().map(|v| format!("{v}, ")).collect();
            format!("unknown name `{name}`; expected {vars}the constant pi or a function call")
        };
        Err(error(t.offset, t.len, message))
    }

    fn allowed_list(&self) -> String {
        match self.allowed {
            [] => "no variables are allowed here".to_string(),
            [v] => format!("the only allowed variable is {v}"),
            vs => {
                let names: Vec<&str> = vs.iter().map(|v| v.name()).collect();
                format!("allowed variables are {}", names.join(", "))
            }
        }
    }
}
