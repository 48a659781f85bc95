//! A flat postfix program for fast repeated f64 evaluation.
//!
//! `Compiled::eval_env` applies exactly the operations of `Expr::eval_env` to the same
//! operands (children before parents), so both give bit-identical results.

use super::eval::{apply_bin, apply_func};
use super::{BinOp, Expr, Func, Node};

/// Stack slots kept on the native stack; deeper programs use a heap buffer per call.
const INLINE_STACK: usize = 64;

#[derive(Clone, Copy, Debug)]
enum Op {
    Const(f64),
    /// The environment's entry at this slot (NaN when there is none).
    Slot(usize),
    Neg,
    Bin(BinOp),
    Call(Func),
}

/// An expression compiled to a postfix program (no recursion, no allocation per call for
/// programs needing at most 64 stack slots).
#[derive(Clone, Debug)]
pub struct Compiled {
    ops: Vec<Op>,
    /// Largest number of values on the stack during evaluation.
    stack_size: usize,
}

impl Expr {
    /// Compiles to a postfix program equivalent to [`Expr::eval`].
    pub fn compile(&self) -> Compiled {
        let mut ops = Vec::new();
        emit(&self.root, &mut ops);
        let mut depth = 0usize;
        let mut stack_size = 0usize;
        for op in &ops {
            match op {
                Op::Const(_) | Op::Slot(_) => depth += 1,
                Op::Bin(_) => depth -= 1,
                Op::Neg | Op::Call(_) => {}
            }
            stack_size = stack_size.max(depth);
        }
        Compiled { ops, stack_size }
    }
}

fn emit(n: &Node, ops: &mut Vec<Op>) {
    match n {
        Node::Num(v) => ops.push(Op::Const(*v)),
        Node::Lit(l) => ops.push(Op::Const(l.value)),
        Node::Pi => ops.push(Op::Const(std::f64::consts::PI)),
        // An unbound parameter evaluates to NaN, as in `Expr::eval_env`.
        Node::Var(v) => ops.push(v.slot().map_or(Op::Const(f64::NAN), Op::Slot)),
        Node::Neg(a) => {
            emit(a, ops);
            ops.push(Op::Neg);
        }
        Node::Bin(op, a, b) => {
            emit(a, ops);
            emit(b, ops);
            ops.push(Op::Bin(*op));
        }
        Node::Call(f, a) => {
            emit(a, ops);
            ops.push(Op::Call(*f));
        }
    }
}

impl Compiled {
    /// The f64 value at (x, t), bit-identical to [`Expr::eval`].
    pub fn eval(&self, x: f64, t: f64) -> f64 {
        self.eval_env(&[x, t])
    }

    /// The f64 value in the environment `env` (indexed by [`super::Var::slot`]),
    /// bit-identical to [`Expr::eval_env`].
    pub fn eval_env(&self, env: &[f64]) -> f64 {
        if self.stack_size <= INLINE_STACK {
            let mut stack = [0.0; INLINE_STACK];
            self.run(env, &mut stack)
        } else {
            let mut stack = vec![0.0; self.stack_size];
            self.run(env, &mut stack)
        }
    }

    fn run(&self, env: &[f64], stack: &mut [f64]) -> f64 {
        let mut top = 0usize;
        for op in &self.ops {
            match *op {
                Op::Const(v) => {
                    stack[top] = v;
                    top += 1;
                }
                Op::Slot(i) => {
                    stack[top] = env.get(i).copied().unwrap_or(f64::NAN);
                    top += 1;
                }
                Op::Neg => stack[top - 1] = -stack[top - 1],
                Op::Call(f) => stack[top - 1] = apply_func(f, stack[top - 1]),
                Op::Bin(b) => {
                    top -= 1;
                    stack[top - 1] = apply_bin(b, stack[top - 1], stack[top]);
                }
            }
        }
        stack[0]
    }
}
