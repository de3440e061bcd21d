//! Formulas: whether they hold, and their witnesses, enumerated lazily (SPEC §7, §15 rules
//! 13, 16, 17).
//!
//! In: a lowered formula, the situation node it is evaluated in, and the frame of variable
//! values (`None` for a variable the formula is to bind). Out: a [`Solver`] whose `next`
//! yields each witness in order, depth-first and left to right; the next witness is computed
//! only when asked for. Invariant: `and`/`or`/atoms never recurse in Rust (goals and choice
//! points are explicit); only checks (`not`, `implies`, comparisons' operands, nested
//! `some`/`all`) run a nested solver, so Rust recursion is bounded by formula nesting, which
//! the lowering limits to 200.

use std::rc::Rc;

use smallvec::SmallVec;

use crate::ast::{CmpOp, Formula, FormulaId, Operand, Program, Slot};
use crate::error::{Error, Result};
use crate::situation::NodeId;
use crate::term::{compare, Term, Tuple};
use crate::world::{Host, World};

/// What a solver needs to read: the program, the world and the host behind the axioms.
#[derive(Clone, Copy)]
pub struct Ctx<'a> {
    pub program: &'a Program,
    pub world: &'a World,
    pub host: &'a dyn Host,
}

/// Values of a frame's variables; `None` is unbound.
pub type Bindings = Vec<Option<Term>>;

/// Where a single atom's solver finds its next witnesses ([`Solver::peek_from`]).
#[derive(Clone, Copy)]
pub enum PeekFrom {
    /// After this tuple slot (from the first for `None`).
    After(Option<u32>),
    /// It has none left.
    Exhausted,
}

/// Where an action argument takes its value in a witness of an atom
/// ([`Solver::witness_sources`]).
#[derive(Clone, Copy)]
pub enum Source {
    /// This term, whatever the witness.
    Term(Term),
    /// The witness tuple's term at this index.
    Tuple(usize),
}

enum Goal {
    /// Enumerate the formula's witnesses.
    Solve(FormulaId),
    /// The formula holds, at most once (a ground part of an `or`).
    Once(FormulaId),
}

struct GoalNode {
    goal: Goal,
    next: Goals,
}

type Goals = Option<Rc<GoalNode>>;

/// Unlinks the rest of the list iteratively (an `and` may have 10^5 parts).
impl Drop for GoalNode {
    fn drop(&mut self) {
        let mut next = self.next.take();
        while let Some(node) = next {
            match Rc::try_unwrap(node) {
                Ok(mut node) => next = node.next.take(),
                Err(_) => break,
            }
        }
    }
}

fn push(goal: Goal, next: Goals) -> Goals {
    Some(Rc::new(GoalNode { goal, next }))
}

enum Alternative {
    /// The `or` at this formula, from part `next` on.
    Or { formula: FormulaId, next: usize },
    /// The atom at this formula, from the tuple after `after` on.
    Atom { formula: FormulaId, after: u32 },
}

struct Choice {
    alternative: Alternative,
    goals: Goals,
    trail_len: usize,
}

#[derive(PartialEq, Eq)]
enum State {
    Fresh,
    Running,
    Exhausted,
}

/// A lazy enumeration of one formula's witnesses.
pub struct Solver {
    formula: FormulaId,
    node: NodeId,
    bindings: Bindings,
    /// Inline for the few bindings and choices of a usual condition (each first push onto a
    /// list was an allocation).
    trail: SmallVec<[(Slot, Option<Term>); 4]>,
    goals: Goals,
    choices: SmallVec<[Choice; 2]>,
    state: State,
}

fn value(operand: Operand, bindings: &[Option<Term>]) -> Option<Term> {
    match operand {
        Operand::Const(term) => Some(term),
        Operand::Var(slot) => bindings[slot as usize],
    }
}

/// An atom's arguments when every one is bound (inline for the usual few), else `None`.
fn ground(args: &[Operand], bindings: &[Option<Term>]) -> Option<SmallVec<[Term; 4]>> {
    args.iter().map(|a| value(*a, bindings)).collect()
}

impl Solver {
    /// The solver with its lists cut to their length, to be kept in a choice point until
    /// the search backtracks into it (a long execution keeps one per loop iteration).
    pub fn into_kept(mut self: Box<Solver>) -> Box<Solver> {
        self.bindings.shrink_to_fit();
        self.trail.shrink_to_fit();
        self.choices.shrink_to_fit();
        self
    }

    /// Makes this solver a new one of `formula` at `node` in the frame `env` with `vars`
    /// unbound, keeping its lists' room (a search makes one per `pi` it runs).
    pub fn restart(
        &mut self,
        formula: FormulaId,
        node: NodeId,
        env: &[Option<Term>],
        vars: &[Slot],
    ) {
        let mut bindings = std::mem::take(&mut self.bindings);
        bindings.clear();
        bindings.extend_from_slice(env);
        for slot in vars {
            bindings[*slot as usize] = None;
        }
        *self = Solver::new(formula, node, bindings);
    }

    pub fn new(formula: FormulaId, node: NodeId, bindings: Bindings) -> Solver {
        Solver {
            formula,
            node,
            bindings,
            trail: SmallVec::new(),
            goals: None,
            choices: SmallVec::new(),
            state: State::Fresh,
        }
    }

    /// The bindings of the last witness found.
    pub fn bindings(&self) -> &Bindings {
        &self.bindings
    }

    /// Finds the next witness; false when there is none left.
    pub fn next(&mut self, ctx: Ctx<'_>) -> Result<bool> {
        match self.state {
            State::Exhausted => return Ok(false),
            State::Fresh => {
                // The formula itself is the first goal, run without a list node for it.
                self.state = State::Running;
                if !self.step(self.formula, ctx)? && !self.backtrack(ctx)? {
                    self.state = State::Exhausted;
                    return Ok(false);
                }
            }
            State::Running => {
                if !self.backtrack(ctx)? {
                    self.state = State::Exhausted;
                    return Ok(false);
                }
            }
        }
        loop {
            let Some(goal) = self.goals.take() else {
                return Ok(true);
            };
            self.goals = goal.next.clone();
            let ok = match goal.goal {
                Goal::Solve(formula) => self.step(formula, ctx)?,
                Goal::Once(formula) => check(formula, self.node, &self.bindings, ctx)?,
            };
            if !ok && !self.backtrack(ctx)? {
                self.state = State::Exhausted;
                return Ok(false);
            }
        }
    }

    /// Where a solver of a single atom with a variable to bind finds its next witnesses
    /// ([`Solver::peek_atom`]), with `base` made to hold the bindings they are matched in;
    /// `None` (and `base` unchanged) for any other solver.
    pub fn peek_from(&self, ctx: Ctx<'_>, base: &mut Bindings) -> Option<PeekFrom> {
        let Formula::Atom { args, .. } = ctx.program.formula(self.formula) else {
            return None;
        };
        match (&self.state, self.choices.as_slice(), &self.goals) {
            (State::Exhausted, _, _) => Some(PeekFrom::Exhausted),
            (State::Fresh, [], None) => {
                if ground(args, &self.bindings).is_some() {
                    return None;
                }
                base.clear();
                base.extend_from_slice(&self.bindings);
                Some(PeekFrom::After(None))
            }
            (State::Running, [choice], None) => {
                let Alternative::Atom { formula, after } = choice.alternative else {
                    return None;
                };
                if formula != self.formula {
                    return None;
                }
                base.clear();
                base.extend_from_slice(&self.bindings);
                for &(slot, old) in self.trail[choice.trail_len..].iter().rev() {
                    base[slot as usize] = old;
                }
                Some(PeekFrom::After(Some(after)))
            }
            _ => None,
        }
    }

    /// For a solver [`Solver::peek_from`] gave `from` and `base`: hands its next witnesses,
    /// up to `max`, as [`Solver::next`] would find them (their slots and tuples, in order),
    /// to `visit`, without moving on to them: those after the last witness it found, or
    /// from the first while it is fresh (none when it is exhausted). How many it handed
    /// over. Past the first witness, the atom's value is read where that one was found, so
    /// no axiom runs (its cursor is there or comes back over known edits); a fresh solver's
    /// read may compute it, as its `next` would.
    pub fn peek_atom(
        &self,
        ctx: Ctx<'_>,
        (from, base): (PeekFrom, &Bindings),
        max: usize,
        visit: impl FnMut(u32, &[Term]),
    ) -> Result<usize> {
        let (PeekFrom::After(after), Formula::Atom { fluent, args }) =
            (from, ctx.program.formula(self.formula))
        else {
            return Ok(0);
        };
        // Every tuple matches when the atom's places are distinct unbound variables.
        let every = binds_each_place(args, base);
        ctx.world.fluents.scan_each(
            ctx.world,
            ctx.host,
            (*fluent, self.node),
            after,
            max,
            |tuple| every || matches(args, base, tuple),
            visit,
        )
    }

    /// Where each of `operands` takes its value in a witness [`Solver::peek_atom`] found
    /// (matched in `base`), into `out`: a constant or a variable `base` binds is that term, a
    /// variable the atom binds is the tuple's term at its first place in the atom. As
    /// resolving them in that witness's bindings would give (an unbound variable left
    /// unbound is `false`, as [`crate::eval`]'s `resolve` makes it).
    pub fn witness_sources(
        &self,
        ctx: Ctx<'_>,
        base: &Bindings,
        operands: &[Operand],
        out: &mut Vec<Source>,
    ) {
        out.clear();
        let atom_args: &[Operand] = match ctx.program.formula(self.formula) {
            Formula::Atom { args, .. } => args,
            _ => &[],
        };
        out.extend(operands.iter().map(|operand| {
            match *operand {
                Operand::Const(term) => Source::Term(term),
                Operand::Var(slot) => match base[slot as usize] {
                    Some(term) => Source::Term(term),
                    None => atom_args
                        .iter()
                        .position(|a| matches!(a, Operand::Var(s) if *s == slot))
                        .map_or(Source::Term(Term::Bool(false)), Source::Tuple),
                },
            }
        }));
    }

    /// Moves a single atom's solver on to a witness [`Solver::peek_atom`] found (`slot`,
    /// `tuple`): its bindings become that witness's, and `next` goes on after it.
    pub fn move_to(&mut self, slot: u32, tuple: &[Term], ctx: Ctx<'_>) {
        if self.state == State::Fresh {
            // As `enumerate_atom` would have found it first.
            self.state = State::Running;
            self.choices.push(Choice {
                alternative: Alternative::Atom {
                    formula: self.formula,
                    after: slot,
                },
                goals: None,
                trail_len: self.trail.len(),
            });
            self.bind_match(self.formula, tuple, ctx);
            return;
        }
        let Some(choice) = self.choices.last_mut() else {
            return;
        };
        let Alternative::Atom { formula, .. } = choice.alternative else {
            return;
        };
        choice.alternative = Alternative::Atom {
            formula,
            after: slot,
        };
        let trail_len = choice.trail_len;
        self.undo_to(trail_len);
        self.bind_match(formula, tuple, ctx);
    }

    fn bind(&mut self, slot: Slot, term: Term) {
        self.trail.push((slot, self.bindings[slot as usize]));
        self.bindings[slot as usize] = Some(term);
    }

    fn undo_to(&mut self, len: usize) {
        while self.trail.len() > len {
            if let Some((slot, old)) = self.trail.pop() {
                self.bindings[slot as usize] = old;
            }
        }
    }

    /// Resumes the newest choice point with an alternative left.
    fn backtrack(&mut self, ctx: Ctx<'_>) -> Result<bool> {
        while let Some(last) = self.choices.last() {
            let atom = match last.alternative {
                Alternative::Atom { formula, after } => Some((formula, after)),
                Alternative::Or { .. } => None,
            };
            self.undo_to(last.trail_len);
            if let Some((formula, after)) = atom {
                // The atom's next tuple: its choice point stays in place, moved on to it.
                let Some((slot, tuple)) = self.next_match(formula, Some(after), ctx)? else {
                    self.choices.pop();
                    continue;
                };
                if let Some(last) = self.choices.last_mut() {
                    last.alternative = Alternative::Atom {
                        formula,
                        after: slot,
                    };
                    self.goals = last.goals.clone();
                }
                self.bind_match(formula, &tuple, ctx);
                return Ok(true);
            }
            let Some(Choice {
                alternative: Alternative::Or { formula, next },
                goals,
                trail_len,
            }) = self.choices.pop()
            else {
                continue;
            };
            let Formula::Or { parts, ground } = ctx.program.formula(formula) else {
                continue;
            };
            if next + 1 < parts.len() {
                self.choices.push(Choice {
                    alternative: Alternative::Or {
                        formula,
                        next: next + 1,
                    },
                    goals: goals.clone(),
                    trail_len,
                });
            }
            let goal = if *ground {
                Goal::Once(parts[next])
            } else {
                Goal::Solve(parts[next])
            };
            self.goals = push(goal, goals);
            return Ok(true);
        }
        Ok(false)
    }

    /// Binds the atom's unbound variables to its first matching tuple, and leaves a choice
    /// point for the tuples after it.
    fn enumerate_atom(&mut self, formula: FormulaId, ctx: Ctx<'_>) -> Result<bool> {
        let Some((slot, tuple)) = self.next_match(formula, None, ctx)? else {
            return Ok(false);
        };
        self.choices.push(Choice {
            alternative: Alternative::Atom {
                formula,
                after: slot,
            },
            goals: self.goals.clone(),
            trail_len: self.trail.len(),
        });
        self.bind_match(formula, &tuple, ctx);
        Ok(true)
    }

    /// The first tuple after slot `after` (or the first of all) that matches the atom in the
    /// current bindings, with its slot.
    fn next_match(
        &self,
        formula: FormulaId,
        after: Option<u32>,
        ctx: Ctx<'_>,
    ) -> Result<Option<(u32, Tuple)>> {
        let Formula::Atom { fluent, args } = ctx.program.formula(formula) else {
            return Ok(None);
        };
        let bindings = &self.bindings;
        let first = args.first().and_then(|a| value(*a, bindings));
        ctx.world.fluents.scan(
            ctx.world,
            ctx.host,
            *fluent,
            self.node,
            (after, first),
            |tuple| matches(args, bindings, tuple),
        )
    }

    /// Binds the atom's variables that are unbound to the terms of `tuple`.
    fn bind_match(&mut self, formula: FormulaId, tuple: &[Term], ctx: Ctx<'_>) {
        let Formula::Atom { args, .. } = ctx.program.formula(formula) else {
            return;
        };
        for (i, arg) in args.iter().enumerate() {
            if let Operand::Var(slot) = *arg {
                if self.bindings[slot as usize].is_none() {
                    self.bind(slot, tuple[i]);
                }
            }
        }
    }

    /// Runs one goal; false when it fails.
    fn step(&mut self, formula: FormulaId, ctx: Ctx<'_>) -> Result<bool> {
        let bindings = &self.bindings;
        match ctx.program.formula(formula) {
            Formula::Const(b) => Ok(*b),
            Formula::Atom { fluent, args } => match ground(args, bindings) {
                Some(tuple) => ctx
                    .world
                    .fluents
                    .contains(ctx.world, ctx.host, *fluent, self.node, &tuple),
                None => self.enumerate_atom(formula, ctx),
            },
            Formula::And(parts) => {
                for part in parts.iter().rev() {
                    self.goals = push(Goal::Solve(*part), self.goals.take());
                }
                Ok(true)
            }
            Formula::Or { parts, ground } => {
                if parts.is_empty() {
                    return Ok(false);
                }
                if parts.len() > 1 {
                    self.choices.push(Choice {
                        alternative: Alternative::Or { formula, next: 1 },
                        goals: self.goals.clone(),
                        trail_len: self.trail.len(),
                    });
                }
                let goal = if *ground {
                    Goal::Once(parts[0])
                } else {
                    Goal::Solve(parts[0])
                };
                self.goals = push(goal, self.goals.take());
                Ok(true)
            }
            Formula::Not(f) => Ok(!check(*f, self.node, bindings, ctx)?),
            Formula::Implies(f, g) => {
                Ok(!check(*f, self.node, bindings, ctx)? || check(*g, self.node, bindings, ctx)?)
            }
            Formula::Some { vars, body } => {
                let mut inner = bindings.clone();
                for slot in vars.iter() {
                    inner[*slot as usize] = None;
                }
                Solver::new(*body, self.node, inner).next(ctx)
            }
            Formula::All { vars, cond, body } => {
                let mut inner = bindings.clone();
                for slot in vars.iter() {
                    inner[*slot as usize] = None;
                }
                let mut witnesses = Solver::new(*cond, self.node, inner);
                while witnesses.next(ctx)? {
                    if !check(*body, self.node, witnesses.bindings(), ctx)? {
                        return Ok(false);
                    }
                }
                Ok(true)
            }
            Formula::Compare { op, left, right } => {
                let (Some(a), Some(b)) = (value(*left, bindings), value(*right, bindings)) else {
                    return Err(Error::Host("comparison of an unbound variable".into()));
                };
                match op {
                    CmpOp::Eq => Ok(a == b),
                    CmpOp::Ne => Ok(a != b),
                    _ => {
                        let order =
                            compare(a, b, &ctx.world.interner.borrow()).map_err(|message| {
                                Error::Compare {
                                    path: ctx.program.formula_path(formula).to_string(),
                                    message,
                                }
                            })?;
                        Ok(match op {
                            CmpOp::Lt => order.is_lt(),
                            CmpOp::Le => order.is_le(),
                            CmpOp::Gt => order.is_gt(),
                            _ => order.is_ge(),
                        })
                    }
                }
            }
        }
    }
}

/// Whether a tuple matches an atom's arguments: constants and bound variables equal, an
/// unbound variable that occurs twice the same value both times.
fn matches(args: &[Operand], bindings: &Bindings, tuple: &[Term]) -> bool {
    for (i, arg) in args.iter().enumerate() {
        match *arg {
            Operand::Const(term) => {
                if term != tuple[i] {
                    return false;
                }
            }
            Operand::Var(slot) => match bindings[slot as usize] {
                Some(term) => {
                    if term != tuple[i] {
                        return false;
                    }
                }
                None => {
                    let first = args[..i]
                        .iter()
                        .position(|a| matches!(a, Operand::Var(s) if *s == slot));
                    if let Some(j) = first {
                        if tuple[j] != tuple[i] {
                            return false;
                        }
                    }
                }
            },
        }
    }
    true
}

/// Whether every place of an atom is a variable unbound in `bindings`, none twice: then every
/// tuple matches it.
fn binds_each_place(args: &[Operand], bindings: &Bindings) -> bool {
    args.iter().enumerate().all(|(i, arg)| match *arg {
        Operand::Var(slot) => {
            bindings[slot as usize].is_none()
                && !args[..i]
                    .iter()
                    .any(|a| matches!(a, Operand::Var(s) if *s == slot))
        }
        Operand::Const(_) => false,
    })
}

/// Whether the formula holds (has a witness) with these bindings; binds nothing outside.
pub fn check(
    formula: FormulaId,
    node: NodeId,
    bindings: &[Option<Term>],
    ctx: Ctx<'_>,
) -> Result<bool> {
    // A ground atom (a test or condition such as `currentFloor(N)` with N bound) is one
    // lookup: no solver is made for it.
    if let Formula::Atom { fluent, args } = ctx.program.formula(formula) {
        if let Some(tuple) = ground(args, bindings) {
            return ctx
                .world
                .fluents
                .contains(ctx.world, ctx.host, *fluent, node, &tuple);
        }
    }
    Solver::new(formula, node, bindings.to_vec()).next(ctx)
}
