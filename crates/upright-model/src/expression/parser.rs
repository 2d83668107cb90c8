//! Parsing tokens into a tree with Lepton's grammar: `+ -` below `* /` below unary minus
//! below `^`; `+ - * /` associate to the left, `^` to the right; subexpressions after `;`.

use super::error::ExpressionError;
use super::functions::{self, Binary, Function, Unary, FUNCTIONS};
use super::lexer::{self, Kind, Located, Token};
use std::collections::HashMap;

/// Index of a node in [`Tree::nodes`].
pub(crate) type NodeId = usize;

/// A node of the parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Node {
    /// A number.
    Constant(f64),
    /// The variable of this index.
    Variable(usize),
    /// A function of one argument.
    Unary(Unary, NodeId),
    /// A function of two arguments.
    Binary(Binary, NodeId, NodeId),
}

/// A parsed expression: nodes stored children first, so that every node's arguments come
/// before it; a subexpression used twice is one node referred to twice.
#[derive(Clone, Debug, Default)]
pub(crate) struct Tree {
    /// The nodes.
    pub nodes: Vec<Node>,
    /// The node of the whole expression.
    pub root: NodeId,
}

/// Deepest nesting of parentheses, function calls, negations and powers accepted (the
/// parser recurses once per level).
pub(crate) const MAX_NESTING: usize = 100;

/// Binding strength of an operator and whether it associates to the left.
fn precedence(op: char) -> (u8, bool) {
    match op {
        '+' | '-' => (0, true),
        '*' | '/' => (1, true),
        _ => (3, false),
    }
}

/// The operand of a unary minus binds tighter than `* /` and looser than `^`.
const NEGATION: u8 = 2;

/// Parse `text` (whitespace removed, each character with its position as written) whose
/// variables are `variables`; `end` is the position one past the text as written.
pub(crate) fn parse(
    text: &[Located],
    variables: &[&str],
    end: usize,
) -> Result<Tree, ExpressionError> {
    let mut parts = text.split(|&(c, _)| c == ';');
    let primary = parts.next().unwrap_or_default();
    let subexpressions: Vec<&[Located]> = parts.filter(|p| !p.is_empty()).collect();
    let mut p = Parser {
        tree: Tree::default(),
        variables,
        definitions: HashMap::new(),
        tokens: Vec::new(),
        next: 0,
        end,
    };
    // Lepton reads the subexpressions last to first: each may use those after it.
    for sub in subexpressions.iter().rev() {
        let Some(eq) = sub.iter().position(|&(c, _)| c == '=') else {
            let s: String = sub.iter().map(|&(c, _)| c).collect();
            return Err(ExpressionError::at(
                sub[0].1,
                format!("subexpression '{s}' lacks '=': write it as name=expression"),
            ));
        };
        if eq == 0 {
            return Err(ExpressionError::at(
                sub[0].1,
                "subexpression without a name: write it as name=expression",
            ));
        }
        let name: String = sub[..eq].iter().map(|&(c, _)| c).collect();
        let body_end = sub.last().map_or(end, |&(_, at)| at + 1);
        let node = p.whole(&sub[eq + 1..], body_end)?;
        p.definitions.insert(name, node);
    }
    let primary_end = primary.last().map_or(end, |&(_, at)| at + 1);
    let root = p.whole(primary, primary_end.min(end))?;
    p.tree.root = root;
    Ok(p.tree)
}

struct Parser<'a> {
    tree: Tree,
    variables: &'a [&'a str],
    definitions: HashMap<String, NodeId>,
    tokens: Vec<Token>,
    next: usize,
    /// Position one past the text being parsed.
    end: usize,
}

impl Parser<'_> {
    /// Parse one complete expression.
    fn whole(&mut self, text: &[Located], end: usize) -> Result<NodeId, ExpressionError> {
        self.tokens = lexer::tokenize(text)?;
        self.next = 0;
        self.end = end;
        let node = self.expression(0, 0)?;
        if let Some(t) = self.tokens.get(self.next) {
            return Err(ExpressionError::at(
                t.position,
                format!(
                    "unexpected {} after a complete expression: an operator (+ - * / ^) \
                     or the end was expected",
                    describe(&t.kind)
                ),
            ));
        }
        Ok(node)
    }

    fn push(&mut self, n: Node) -> NodeId {
        self.tree.nodes.push(n);
        self.tree.nodes.len() - 1
    }

    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.next)
    }

    /// Where the next token is (or the end).
    fn here(&self) -> usize {
        self.peek().map_or(self.end, |t| t.position)
    }

    /// An operand, then operators binding at least as tightly as `min`.
    fn expression(&mut self, min: u8, depth: usize) -> Result<NodeId, ExpressionError> {
        if depth > MAX_NESTING {
            return Err(ExpressionError::at(
                self.here(),
                format!("nested more than {MAX_NESTING} levels deep"),
            ));
        }
        let mut left = self.operand(depth)?;
        while let Some(&Token {
            kind: Kind::Operator(op),
            ..
        }) = self.peek()
        {
            let (prec, left_assoc) = precedence(op);
            if prec < min {
                break;
            }
            self.next += 1;
            let right = self.expression(if left_assoc { prec + 1 } else { prec }, depth + 1)?;
            let f = match op {
                '+' => Binary::Add,
                '-' => Binary::Sub,
                '*' => Binary::Mul,
                '/' => Binary::Div,
                _ => Binary::Pow,
            };
            left = self.push(Node::Binary(f, left, right));
        }
        Ok(left)
    }

    /// A number, a name, a parenthesised expression, a function call or a negation.
    fn operand(&mut self, depth: usize) -> Result<NodeId, ExpressionError> {
        let Some(t) = self.peek().cloned() else {
            return Err(ExpressionError::at(
                self.end,
                "unexpected end of expression: a number, variable, function or '(' was \
                 expected",
            ));
        };
        self.next += 1;
        match t.kind {
            Kind::Number(v) => Ok(self.push(Node::Constant(v))),
            Kind::Name(name) => self.name(&name, t.position),
            Kind::Open => {
                let inner = self.expression(0, depth + 1)?;
                self.close(t.position)?;
                Ok(inner)
            }
            Kind::Function(name) => self.call(&name, t.position, depth),
            Kind::Operator('-') => {
                let x = self.expression(NEGATION, depth + 1)?;
                Ok(self.push(Node::Unary(Unary::Neg, x)))
            }
            other => Err(ExpressionError::at(
                t.position,
                format!(
                    "unexpected {}: a number, variable, function or '(' was expected{}",
                    describe(&other),
                    if other == Kind::Operator('+') {
                        " (there is no unary plus, as in OpenSim)"
                    } else {
                        ""
                    }
                ),
            )),
        }
    }

    /// Expect the `)` closing what opened at `open`.
    fn close(&mut self, open: usize) -> Result<(), ExpressionError> {
        match self.peek() {
            Some(Token {
                kind: Kind::Close, ..
            }) => {
                self.next += 1;
                Ok(())
            }
            other => Err(ExpressionError::at(
                self.here(),
                format!(
                    "unbalanced parentheses: ')' closing the '(' at character {open} was \
                     expected, found {}",
                    other.map_or("the end".to_string(), |t| describe(&t.kind))
                ),
            )),
        }
    }

    /// A variable or subexpression.
    fn name(&mut self, name: &str, at: usize) -> Result<NodeId, ExpressionError> {
        if let Some(&n) = self.definitions.get(name) {
            return Ok(n);
        }
        match self.variables.iter().position(|v| *v == name) {
            Some(i) => Ok(self.push(Node::Variable(i))),
            None => Err(ExpressionError::at(
                at,
                format!(
                    "unknown variable '{name}': the variables are {}{}",
                    self.variables.join(", "),
                    if self.definitions.is_empty() {
                        String::new()
                    } else {
                        let mut d: Vec<&str> =
                            self.definitions.keys().map(String::as_str).collect();
                        d.sort_unstable();
                        format!(", and the subexpressions {}", d.join(", "))
                    }
                ),
            )),
        }
    }

    /// A function call; the name's token included the `(`.
    fn call(&mut self, name: &str, at: usize, depth: usize) -> Result<NodeId, ExpressionError> {
        let mut args = vec![self.expression(0, depth + 1)?];
        while let Some(Token {
            kind: Kind::Comma, ..
        }) = self.peek()
        {
            self.next += 1;
            args.push(self.expression(0, depth + 1)?);
        }
        let open = at + name.chars().count();
        self.close(open)?;
        let Some(f) = functions::by_name(name) else {
            return Err(ExpressionError::at(
                at,
                format!(
                    "unknown function '{name}': the functions are {}",
                    FUNCTIONS.join(", ")
                ),
            ));
        };
        let wanted = match f {
            Function::Unary(_) => 1,
            Function::Binary(_) => 2,
        };
        match (f, args.as_slice()) {
            (Function::Unary(u), &[x]) => Ok(self.push(Node::Unary(u, x))),
            (Function::Binary(b), &[x, y]) => Ok(self.push(Node::Binary(b, x, y))),
            _ => Err(ExpressionError::at(
                at,
                format!(
                    "{name} takes {wanted} argument{}, {} given",
                    if wanted == 1 { "" } else { "s" },
                    args.len()
                ),
            )),
        }
    }
}

/// A token as messages name it.
fn describe(k: &Kind) -> String {
    match k {
        Kind::Number(v) => format!("number {v}"),
        Kind::Name(n) => format!("name '{n}'"),
        Kind::Function(n) => format!("function '{n}('"),
        Kind::Open => "'('".into(),
        Kind::Close => "')'".into(),
        Kind::Comma => "','".into(),
        Kind::Operator(c) => format!("'{c}'"),
    }
}
