//! The lowered program: statements and formulas in flat arenas, names resolved to ids and
//! variables to slots of a frame.
//!
//! In: nodes pushed by the lowering, each with the path of the table it came from. Out: a
//! read-only [`Program`] that the search walks by index. Invariant: every id stored in a
//! node indexes the arena it names; a node never refers to a Lua value.

use crate::term::Term;

/// Index of a statement in [`Program::stmts`].
pub type StmtId = u32;
/// Index of a formula in [`Program::formulas`].
pub type FormulaId = u32;
/// Index of a variable's value in a frame.
pub type Slot = u16;
/// Index of a fluent, an action or a procedure in the domain.
pub type FluentId = u32;
pub type ActionId = u32;
pub type ProcId = u32;

/// A term position: a constant, or the value of a variable.
#[derive(Clone, Copy, Debug)]
pub enum Operand {
    Const(Term),
    Var(Slot),
}

/// A statement (SPEC §8), with programs as `Seq`.
#[derive(Debug)]
pub enum Stmt {
    Seq(Box<[StmtId]>),
    Action {
        action: ActionId,
        args: Box<[Operand]>,
    },
    Call {
        proc: ProcId,
        args: Box<[Operand]>,
    },
    /// A test: the formula holds, at most once.
    Test(FormulaId),
    Choice(Box<[StmtId]>),
    If {
        cond: Cond,
        then_branch: StmtId,
        else_branch: Option<StmtId>,
    },
    While {
        cond: Cond,
        body: StmtId,
    },
    Star(StmtId),
    /// `pi`: the leading test's witnesses bind `vars`, then `rest` runs.
    Pi {
        vars: Box<[Slot]>,
        test: FormulaId,
        rest: StmtId,
    },
}

/// An `if`/`while` condition. With `witnesses`, it is a single `some` formula whose body
/// `formula` binds those slots in the branch; otherwise it holds or not, once.
#[derive(Debug)]
pub struct Cond {
    pub formula: FormulaId,
    pub witnesses: Option<Box<[Slot]>>,
}

/// Comparison operators of formulas.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

/// A formula (SPEC §7).
#[derive(Debug)]
pub enum Formula {
    Const(bool),
    Atom {
        fluent: FluentId,
        args: Box<[Operand]>,
    },
    And(Box<[FormulaId]>),
    /// `ground`: no part binds a variable, so each part yields at most once.
    Or {
        parts: Box<[FormulaId]>,
        ground: bool,
    },
    Not(FormulaId),
    Implies(FormulaId, FormulaId),
    Some {
        vars: Box<[Slot]>,
        body: FormulaId,
    },
    All {
        vars: Box<[Slot]>,
        cond: FormulaId,
        body: FormulaId,
    },
    Compare {
        op: CmpOp,
        left: Operand,
        right: Operand,
    },
}

/// The arenas of one call: the program, every procedure body, and their paths.
#[derive(Default, Debug)]
pub struct Program {
    pub stmts: Vec<Stmt>,
    pub stmt_paths: Vec<String>,
    pub formulas: Vec<Formula>,
    pub formula_paths: Vec<String>,
}

impl Program {
    pub fn push_stmt(&mut self, stmt: Stmt, path: &str) -> StmtId {
        self.stmts.push(stmt);
        self.stmt_paths.push(path.to_string());
        (self.stmts.len() - 1) as StmtId
    }

    pub fn push_formula(&mut self, formula: Formula, path: &str) -> FormulaId {
        self.formulas.push(formula);
        self.formula_paths.push(path.to_string());
        (self.formulas.len() - 1) as FormulaId
    }

    pub fn stmt(&self, id: StmtId) -> &Stmt {
        &self.stmts[id as usize]
    }

    pub fn formula(&self, id: FormulaId) -> &Formula {
        &self.formulas[id as usize]
    }

    pub fn stmt_path(&self, id: StmtId) -> &str {
        &self.stmt_paths[id as usize]
    }

    pub fn formula_path(&self, id: FormulaId) -> &str {
        &self.formula_paths[id as usize]
    }
}
