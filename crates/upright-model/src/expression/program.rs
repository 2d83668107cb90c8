//! The parsed tree compiled into a short program for a stack machine (constants folded,
//! constant operands folded into their operation) and its evaluation in any scalar, with
//! a stack on the call stack: nothing is allocated per evaluation.

use super::error::ExpressionError;
use super::functions::{self, Binary, Unary};
use super::parser::{Node, Tree};
use upright_scalar::Scalar;

/// One instruction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Op {
    /// Push a constant.
    Constant(f64),
    /// Push a variable.
    Variable(usize),
    /// Replace the top by a function of it.
    Unary(Unary),
    /// Replace the two top values `a, b` by `a op b`.
    Binary(Binary),
    /// Replace the top `a` by `a op c`.
    Right(Binary, f64),
    /// Replace the top `b` by `c op b`.
    Left(Binary, f64),
}

/// Most instructions accepted after subexpressions are substituted.
pub(crate) const MAX_OPS: usize = 10_000;

/// Most values the stack may hold.
pub(crate) const MAX_STACK: usize = 64;

/// A compiled expression.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Program {
    /// Instructions in order.
    pub ops: Vec<Op>,
    /// Most values on the stack at once.
    pub stack: usize,
}

/// How a node is evaluated: a constant, or instructions needing `stack` values.
#[derive(Clone, Copy)]
enum Plan {
    Constant(f64),
    Code { ops: usize, stack: usize },
}

/// Compile `tree`; `end` is the position reported for an expression over the limits.
pub(crate) fn compile(tree: &Tree, end: usize) -> Result<Program, ExpressionError> {
    // Children come before parents, so one forward pass plans every node.
    let mut plan: Vec<Plan> = Vec::with_capacity(tree.nodes.len());
    for n in &tree.nodes {
        let p = match *n {
            Node::Constant(c) => Plan::Constant(c),
            Node::Variable(_) => Plan::Code { ops: 1, stack: 1 },
            Node::Unary(f, x) => match plan[x] {
                Plan::Constant(c) => Plan::Constant(functions::unary(f, c)),
                Plan::Code { ops, stack } => Plan::Code {
                    ops: ops.saturating_add(1),
                    stack,
                },
            },
            Node::Binary(f, a, b) => match (plan[a], plan[b]) {
                (Plan::Constant(x), Plan::Constant(y)) => {
                    Plan::Constant(functions::binary(f, x, y))
                }
                (Plan::Code { ops, stack }, Plan::Constant(_))
                | (Plan::Constant(_), Plan::Code { ops, stack }) => Plan::Code {
                    ops: ops.saturating_add(1),
                    stack,
                },
                (Plan::Code { ops: oa, stack: sa }, Plan::Code { ops: ob, stack: sb }) => {
                    Plan::Code {
                        ops: oa.saturating_add(ob).saturating_add(1),
                        stack: sa.max(sb.saturating_add(1)),
                    }
                }
            },
        };
        plan.push(p);
    }
    let (ops, stack) = match plan.get(tree.root) {
        Some(&Plan::Constant(c)) => {
            return Ok(Program {
                ops: vec![Op::Constant(c)],
                stack: 1,
            })
        }
        Some(&Plan::Code { ops, stack }) => (ops, stack),
        None => (0, 0),
    };
    if ops > MAX_OPS {
        return Err(ExpressionError::at(
            end,
            format!(
                "too long: more than {MAX_OPS} operations once subexpressions are \
                 substituted"
            ),
        ));
    }
    if stack > MAX_STACK {
        return Err(ExpressionError::at(
            end,
            format!(
                "too deeply nested: evaluation would hold more than {MAX_STACK} intermediate \
                 values"
            ),
        ));
    }
    // Emit in postfix order with an explicit stack (no recursion on deep trees).
    let mut out = Vec::with_capacity(ops);
    let mut todo = vec![(tree.root, false)];
    while let Some((id, expanded)) = todo.pop() {
        let constant = |k: usize| match plan[k] {
            Plan::Constant(c) => Some(c),
            Plan::Code { .. } => None,
        };
        match tree.nodes[id] {
            Node::Variable(i) => out.push(Op::Variable(i)),
            Node::Constant(c) => out.push(Op::Constant(c)),
            Node::Unary(f, x) => {
                if expanded {
                    out.push(Op::Unary(f));
                } else {
                    todo.push((id, true));
                    todo.push((x, false));
                }
            }
            Node::Binary(f, a, b) => match (constant(a), constant(b), expanded) {
                (None, Some(c), true) => out.push(Op::Right(f, c)),
                (Some(c), None, true) => out.push(Op::Left(f, c)),
                (_, _, true) => out.push(Op::Binary(f)),
                (None, Some(_), false) => {
                    todo.push((id, true));
                    todo.push((a, false));
                }
                (Some(_), None, false) => {
                    todo.push((id, true));
                    todo.push((b, false));
                }
                (_, _, false) => {
                    // a first, so b is pushed onto the todo list first.
                    todo.push((id, true));
                    todo.push((b, false));
                    todo.push((a, false));
                }
            },
        }
    }
    Ok(Program { ops: out, stack })
}

impl Program {
    /// The value at `values` (indexed as the variables were given; a missing one is NaN).
    pub(crate) fn eval<S: Scalar>(&self, values: &[S]) -> S {
        if self.stack <= 4 {
            self.run::<S, 4>(values)
        } else if self.stack <= 16 {
            self.run::<S, 16>(values)
        } else {
            self.run::<S, MAX_STACK>(values)
        }
    }

    fn run<S: Scalar, const N: usize>(&self, values: &[S]) -> S {
        let mut st = [S::zero(); N];
        // Number of values on the stack; compile() checked it stays within 1..=N.
        let mut top = 0;
        for op in &self.ops {
            match *op {
                Op::Constant(c) => {
                    st[top] = S::cst(c);
                    top += 1;
                }
                Op::Variable(i) => {
                    st[top] = values.get(i).copied().unwrap_or(S::cst(f64::NAN));
                    top += 1;
                }
                Op::Unary(f) => st[top - 1] = functions::unary(f, st[top - 1]),
                Op::Binary(f) => {
                    top -= 1;
                    st[top - 1] = functions::binary(f, st[top - 1], st[top]);
                }
                Op::Right(f, c) => st[top - 1] = functions::with_constant_right(f, st[top - 1], c),
                Op::Left(f, c) => st[top - 1] = functions::with_constant_left(f, c, st[top - 1]),
            }
        }
        st[0]
    }
}
