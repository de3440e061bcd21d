//! The lowered program: statements and formulas in flat arenas, names resolved to ids and
//! variables to slots of a frame.
//!
//! In: nodes pushed by the lowering, each with the path of the table it came from. Out: a
//! read-only [`Program`] that the search walks by index. Invariant: every id stored in a
//! node indexes the arena it names; a node never refers to a Lua value.

use std::rc::Rc;

use crate::term::Term;

/// Index of a statement in `Program::stmts`.
pub type StmtId = u32;
/// Index of a formula in `Program::formulas`.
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
///
/// A call whose program is new to a kept domain lowering (`lowering_cache`, `Found::Domain`)
/// continues that lowering's arenas instead of copying them: ids below `base`'s lengths are
/// `base`'s nodes, the ones above this program's own. Copying them, and dropping the copy,
/// took 20 000 instructions of such a call; the lookup costs one comparison.
#[derive(Default, Debug)]
pub struct Program {
    base: Option<Rc<Program>>,
    base_stmts: u32,
    base_formulas: u32,
    stmts: Vec<Stmt>,
    stmt_paths: Vec<String>,
    formulas: Vec<Formula>,
    formula_paths: Vec<String>,
}

impl Program {
    /// Empty arenas that continue `base`'s: the first node pushed gets the id after its last.
    pub fn continuing(base: Rc<Program>) -> Program {
        Program {
            base_stmts: base.n_stmts(),
            base_formulas: base.n_formulas(),
            base: Some(base),
            ..Program::default()
        }
    }

    fn n_stmts(&self) -> u32 {
        self.base_stmts + self.stmts.len() as u32
    }

    fn n_formulas(&self) -> u32 {
        self.base_formulas + self.formulas.len() as u32
    }

    pub fn push_stmt(&mut self, stmt: Stmt, path: &str) -> StmtId {
        self.stmts.push(stmt);
        self.stmt_paths.push(path.to_string());
        self.n_stmts() - 1
    }

    pub fn push_formula(&mut self, formula: Formula, path: &str) -> FormulaId {
        self.formulas.push(formula);
        self.formula_paths.push(path.to_string());
        self.n_formulas() - 1
    }

    /// The arenas holding `id` (this program's or its base's) and its index there.
    fn stmt_at(&self, id: StmtId) -> (&Program, usize) {
        match &self.base {
            Some(base) if id < self.base_stmts => base.stmt_at(id),
            _ => (self, (id - self.base_stmts) as usize),
        }
    }

    fn formula_at(&self, id: FormulaId) -> (&Program, usize) {
        match &self.base {
            Some(base) if id < self.base_formulas => base.formula_at(id),
            _ => (self, (id - self.base_formulas) as usize),
        }
    }

    pub fn stmt(&self, id: StmtId) -> &Stmt {
        let (arenas, i) = self.stmt_at(id);
        &arenas.stmts[i]
    }

    pub fn formula(&self, id: FormulaId) -> &Formula {
        let (arenas, i) = self.formula_at(id);
        &arenas.formulas[i]
    }

    pub fn stmt_path(&self, id: StmtId) -> &str {
        let (arenas, i) = self.stmt_at(id);
        &arenas.stmt_paths[i]
    }

    pub fn formula_path(&self, id: FormulaId) -> &str {
        let (arenas, i) = self.formula_at(id);
        &arenas.formula_paths[i]
    }
}

#[cfg(test)]
mod tests {
    use std::rc::Rc;

    use super::{Formula, Program, Stmt};

    #[test]
    fn a_continuing_program_numbers_its_nodes_after_its_base_and_finds_both() {
        let mut base = Program::default();
        let a = base.push_stmt(Stmt::Star(0), "body a");
        let b = base.push_stmt(Stmt::Test(0), "body b");
        let f = base.push_formula(Formula::Const(true), "body f");
        let base = Rc::new(base);
        let mut program = Program::continuing(base.clone());
        let c = program.push_stmt(Stmt::Star(b), "program[1]");
        let g = program.push_formula(Formula::Const(false), "program[1][2]");
        assert_eq!((a, b, c, f, g), (0, 1, 2, 0, 1));
        assert_eq!(program.stmt_path(a), "body a");
        assert_eq!(program.stmt_path(c), "program[1]");
        assert!(matches!(program.stmt(c), Stmt::Star(1)));
        assert!(matches!(program.stmt(b), Stmt::Test(0)));
        assert!(matches!(program.formula(f), Formula::Const(true)));
        assert!(matches!(program.formula(g), Formula::Const(false)));
        assert_eq!(program.formula_path(g), "program[1][2]");
        // The base is shared, not copied, and stays as it was.
        assert_eq!(Rc::strong_count(&base), 2);
        assert_eq!(base.n_stmts(), 2);
    }
}
