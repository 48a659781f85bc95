//! Recursive-descent parser with a nesting limit, and the names a scope allows.

use super::lex::{lex, Tok, Token};
use super::literal::compare_to_literal;
use super::{BinOp, Expr, Func, Literal, Node, Var};
use std::cmp::Ordering;

/// The deepest nesting accepted: parentheses, function arguments, exponents and the depth of
/// the resulting tree. A flat sum of more than `BALANCE_AFTER` terms is built balanced, so
/// its depth grows with the logarithm of its length; a chain `1*1*...*1` of n factors is n
/// levels deep.
pub const MAX_DEPTH: usize = 200;

/// The longest expression accepted, in tokens: every walk is linear in the size, and the
/// range search evaluates the expression on many boxes.
pub const MAX_TOKENS: usize = 100_000;

/// Flat sums of more terms than this are built as balanced trees.
const BALANCE_AFTER: usize = 64;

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

pub(super) fn error(offset: usize, len: usize, message: impl Into<String>) -> ParseError {
    ParseError {
        offset,
        len,
        message: message.into(),
    }
}

/// The most states a scope can have: [`Var::State`] holds the index in a `u8`.
pub const MAX_STATES: usize = 256;

/// What names an expression may use.
#[derive(Clone, Copy, Debug)]
pub struct Scope<'a> {
    /// Which of [`Var::X`] and [`Var::T`] are allowed (the `allowed` of [`parse`]).
    pub vars: &'a [Var],
    /// The states `x1..x<states>` are allowed (0: none; at most [`MAX_STATES`] are used).
    pub states: usize,
    /// Parameter names: `Param(k)` is `params[k]`. Names that are functions, `pi`, `x`,
    /// `t` or `x<digits>` are never reached (those meanings come first); the caller
    /// refuses them with a message of its own.
    pub params: &'a [&'a str],
}

/// Parses `src`; a variable outside `allowed` is an error naming the allowed ones. The
/// scope with these variables, no states and no parameters ([`parse_in`]).
pub fn parse(src: &str, allowed: &[Var]) -> Result<Expr, ParseError> {
    parse_in(
        src,
        &Scope {
            vars: allowed,
            states: 0,
            params: &[],
        },
    )
}

/// Parses `src` in `scope`: a name the scope does not allow is an error naming the ones it
/// does.
pub fn parse_in(src: &str, scope: &Scope<'_>) -> Result<Expr, ParseError> {
    let toks = lex(src)?;
    let mut p = Parser {
        src,
        toks,
        pos: 0,
        scope: Scope {
            states: scope.states.min(MAX_STATES),
            ..*scope
        },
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
        // Checked after parsing, so deep nesting is reported as such; the tokens end with
        // `End`.
        Tok::End if p.toks.len() > MAX_TOKENS + 1 => {
            let t = p.toks[MAX_TOKENS];
            Err(error(
                t.offset,
                t.len,
                format!("expression too long (more than {MAX_TOKENS} tokens); write it more compactly"),
            ))
        }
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
    scope: Scope<'a>,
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

    /// A sum of terms. Up to [`BALANCE_AFTER`] terms it is the left-associative chain the
    /// grammar describes; a longer flat sum is built as a balanced tree of the same terms
    /// and signs (the same real value, depth about log2 of the number of terms), so its depth
    /// counts nesting, not length, and every recursive walk stays shallow.
    fn expr(&mut self) -> Result<Parsed, ParseError> {
        self.enter(self.peek())?;
        let first = self.term()?;
        let mut terms = vec![(self.peek(), false, first)];
        loop {
            let at = self.peek();
            let negative = match at.tok {
                Tok::Plus => false,
                Tok::Minus => true,
                _ => break,
            };
            self.advance();
            let right = self.term()?;
            terms.push((at, negative, right));
        }
        self.leave();
        if terms.len() > BALANCE_AFTER {
            return self.balanced(terms);
        }
        let mut it = terms.into_iter();
        let (_, _, mut left) = it.next().expect("internal: a sum has a first term");
        for (at, negative, right) in it {
            let op = if negative { BinOp::Sub } else { BinOp::Add };
            left = self.binary(op, at, left, right)?;
        }
        Ok(left)
    }

    /// The balanced sum of signed terms (the first term is never negative), without
    /// recursion deeper than log2 of their number.
    fn balanced(&self, terms: Vec<(Token, bool, Parsed)>) -> Result<Parsed, ParseError> {
        // Pairwise combination, level by level: (t1 + t2) + (t3 - t4) ...; a group whose
        // first term is negative is kept as (negative, positive-sum) and joined by `-`.
        let mut level: Vec<(Token, bool, Parsed)> = terms;
        while level.len() > 1 {
            let mut next = Vec::with_capacity(level.len().div_ceil(2));
            let mut it = level.into_iter();
            while let Some((at, neg_l, left)) = it.next() {
                match it.next() {
                    None => next.push((at, neg_l, left)),
                    Some((at_r, neg_r, right)) => {
                        // neg_l * L + neg_r * R = neg_l * (L +- R), the sign inside flipped
                        // when the two signs differ.
                        let op = if neg_l == neg_r {
                            BinOp::Add
                        } else {
                            BinOp::Sub
                        };
                        next.push((at, neg_l, self.binary(op, at_r, left, right)?));
                    }
                }
            }
            level = next;
        }
        let (_, negative, root) = level.pop().expect("internal: a sum has a term");
        debug_assert!(!negative, "the first term of a sum is positive");
        Ok(root)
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
            Tok::Comma => {
                "`,` (only min and max take two arguments; the others take one)".to_string()
            }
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
        let state = state_number(name);
        let param = self.param(name);
        if self.peek().tok == Tok::LParen {
            if let Some(op) = [BinOp::Min, BinOp::Max]
                .into_iter()
                .find(|op| op.call_name() == Some(name))
            {
                return self.lattice(t, op);
            }
            let Some(f) = Func::from_name(name) else {
                let known = var.is_some()
                    || name == "pi"
                    || (state.is_some() && self.scope.states > 0)
                    || param.is_some();
                let message = if known {
                    format!("`{name}` is not a function; write `{name}*(...)` to multiply")
                } else {
                    let names: Vec<&str> = Func::ALL.iter().map(|f| f.name()).collect();
                    format!(
                        "unknown function `{name}`; expected one of {}, min, max",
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
            if !self.scope.vars.contains(&v) {
                return Err(error(t.offset, t.len, self.not_allowed(v)));
            }
            return Ok((Node::Var(v), 1));
        }
        if name == "pi" {
            return Ok((Node::Pi, 1));
        }
        if let (Some(k), true) = (state, self.scope.states > 0) {
            return match k.checked_sub(1).filter(|&i| i < self.scope.states) {
                Some(i) => {
                    let i = u8::try_from(i).expect("internal: states are at most MAX_STATES");
                    Ok((Node::Var(Var::State(i)), 1))
                }
                None => Err(error(
                    t.offset,
                    t.len,
                    format!(
                        "`{name}` is not a state of this model: the dynamics use {}",
                        self.states_text()
                    ),
                )),
            };
        }
        if let Some(k) = param {
            return Ok((Node::Var(Var::Param(k)), 1));
        }
        let message = if name == "min" || name == "max" {
            format!("function `{name}` needs two arguments in parentheses, e.g. `{name}(1, x)`")
        } else if Func::from_name(name).is_some() {
            format!("function `{name}` needs its argument in parentheses, e.g. `{name}(x)`")
        } else {
            let mut names: Vec<String> = self.scope.vars.iter().map(|v| v.to_string()).collect();
            if self.scope.states > 0 {
                names.push(self.states_text());
            }
            match self.scope.params {
                [] => {}
                [p] => names.push(format!("the parameter {p}")),
                ps => names.push(format!("the parameters {}", ps.join(", "))),
            }
            let vars: String = names.iter().map(|v| format!("{v}, ")).collect();
            format!("unknown name `{name}`; expected {vars}the constant pi or a function call")
        };
        Err(error(t.offset, t.len, message))
    }

    /// The index of the parameter called `name`, if the scope has one.
    fn param(&self, name: &str) -> Option<u16> {
        let k = self.scope.params.iter().position(|p| *p == name)?;
        u16::try_from(k).ok()
    }

    /// The states as a message lists them: `x1`, `x1, x2`, `x1..x5`.
    fn states_text(&self) -> String {
        match self.scope.states {
            0 => "no states".to_string(),
            1 => "x1".to_string(),
            2 => "x1, x2".to_string(),
            n => format!("x1..x{n}"),
        }
    }

    /// Why the variable `v` (x or t) is refused.
    fn not_allowed(&self, v: Var) -> String {
        let name = v.name();
        if self.scope.states == 0 {
            return format!(
                "variable `{name}` is not allowed here; {}",
                self.allowed_list()
            );
        }
        let mut names: Vec<String> = self.scope.vars.iter().map(|v| v.to_string()).collect();
        names.push(self.states_text());
        let hint = if v == Var::X {
            " (the first state is x1)"
        } else {
            ""
        };
        format!(
            "variable `{name}` is not allowed here; allowed variables are {}{hint}",
            names.join(", ")
        )
    }

    /// `min(a, b)` or `max(a, b)`, after the name token `t`.
    fn lattice(&mut self, t: Token, op: BinOp) -> Result<Parsed, ParseError> {
        let name = self.text(t);
        let open = self.advance();
        let first = self.expr()?;
        let comma = self.peek();
        if comma.tok != Tok::Comma {
            let found = match comma.tok {
                Tok::End => "the end of the input".to_string(),
                Tok::RParen => "`)` (it takes two arguments)".to_string(),
                _ => format!("`{}`", self.text(comma)),
            };
            return Err(error(
                comma.offset,
                comma.len,
                format!(
                    "expected `,` between the two arguments of `{name}` opened at byte {}, found {found}",
                    open.offset
                ),
            ));
        }
        self.advance();
        let second = self.expr()?;
        self.close(open, &format!("arguments of `{name}`"))?;
        self.binary(op, t, first, second)
    }

    fn allowed_list(&self) -> String {
        match self.scope.vars {
            [] => "no variables are allowed here".to_string(),
            [v] => format!("the only allowed variable is {v}"),
            vs => {
                let names: Vec<String> = vs.iter().map(|v| v.to_string()).collect();
                format!("allowed variables are {}", names.join(", "))
            }
        }
    }
}

/// The k of a name `x<k>` (digits only, no leading zero except in `x0`); `None` for other
/// names. Numbers beyond `usize` saturate (they are no state either).
fn state_number(name: &str) -> Option<usize> {
    let digits = name.strip_prefix('x')?;
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    if digits.len() > 1 && digits.starts_with('0') {
        // x01: written like a state but not one; reported as not a state.
        return Some(0);
    }
    Some(digits.parse().unwrap_or(usize::MAX))
}
