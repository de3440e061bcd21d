//! The search: Vanilla Golog's clauses (paper §3.2) run depth-first, left to right, with an
//! explicit continuation and choice-point stack (SPEC §8, §9, §15 rules 16-19, 25, 26).
//!
//! In: a lowered program, the world holding its domain and the start node, limits, and a
//! [`Host`] for axiom calls. Out: each execution's final node in turn (the first is `Do`'s
//! answer), or `None` when the search space is exhausted; the longest situation reached, for
//! the failure diagnostic. Invariant: the evaluator never recurses on program size, nesting,
//! procedure recursion or search depth; a failing step backtracks to the newest choice point,
//! which restores the node, the call depth and the continuation it saved, and drops the
//! nodes made since it was pushed (nothing can reach them again: a depth-first search keeps
//! only the nodes of its current path and of its choice points, not every node it visited).

use std::rc::Rc;

use crate::ast::{Program, Stmt, StmtId};
use crate::error::{Error, Result};
use crate::formula::{check, Bindings, Ctx, Solver, Source};
use crate::situation::{NodeId, Tree, ROOT};
use crate::term::Term;
use crate::world::{Host, World, BATCH, BATCH_ARITY};

/// A frame's variable values, shared by every continuation that runs in it.
pub type Env = Rc<[Option<Term>]>;

/// What is left to do after the current step, as an immutable list shared by choice points.
type Cont = Option<Rc<Frame>>;

struct Frame {
    item: Item,
    next: Cont,
}

enum Item {
    /// Run a statement (or a program).
    Run(StmtId, Env),
    /// Run the statements of a `Seq` from this index on.
    SeqFrom(StmtId, usize, Env),
    /// A procedure body completed: one call less is active.
    Exit,
    /// A `while`/`star` iteration ended: it fails unless an action was performed since.
    Progress(NodeId),
}

/// Unlinks the rest of the list one frame at a time: a continuation may be 10^5 frames long
/// (deep recursion), and the default recursive drop would overflow the Rust stack.
impl Drop for Frame {
    fn drop(&mut self) {
        let mut next = self.next.take();
        while let Some(frame) = next {
            match Rc::try_unwrap(frame) {
                Ok(mut frame) => next = frame.next.take(),
                Err(_) => break,
            }
        }
    }
}

/// Frames the search no longer uses, made into new ones without a heap allocation: a step
/// takes one frame off the continuation and usually makes one or two (a paper-elevator `Do`
/// made 32, each some 160 instructions of malloc and free).
type Spare = Vec<Rc<Frame>>;

/// The most spare frames kept.
const MAX_SPARE: usize = 16;

fn cons(spare: &mut Spare, item: Item, next: Cont) -> Cont {
    if let Some(mut frame) = spare.pop() {
        if let Some(unused) = Rc::get_mut(&mut frame) {
            unused.item = item;
            unused.next = next;
            return Some(frame);
        }
    }
    Some(Rc::new(Frame { item, next }))
}

/// Keeps a frame taken off the continuation as a spare when nothing else holds it (a choice
/// point may); otherwise it is only dropped.
fn recycle(spare: &mut Spare, envs: &mut SpareEnvs, mut frame: Rc<Frame>) {
    if spare.len() >= MAX_SPARE {
        return;
    }
    if let Some(unused) = Rc::get_mut(&mut frame) {
        // Its variables and the rest of the list are released now (the rest is held by the
        // continuation, which took a copy of it).
        if let Item::Run(_, env) | Item::SeqFrom(_, _, env) =
            std::mem::replace(&mut unused.item, Item::Exit)
        {
            envs.keep(env);
        }
        unused.next = None;
        spare.push(frame);
    }
}

/// Frames of variables the search no longer uses, made into new ones without a heap
/// allocation: queens(20) made three per node (a witness's bindings twice, a procedure's
/// frame), some 250 instructions of malloc and free each.
#[derive(Default)]
struct SpareEnvs(Vec<Env>);

impl SpareEnvs {
    /// Keeps `env` when nothing else holds it (at most [`MAX_SPARE`]); otherwise it is only
    /// dropped.
    fn keep(&mut self, env: Env) {
        if self.0.len() < MAX_SPARE && Rc::strong_count(&env) == 1 && Rc::weak_count(&env) == 0 {
            self.0.push(env);
        }
    }

    /// A frame of `len` slots, slot `i` holding `slot(i)`.
    fn make(&mut self, len: usize, slot: impl Fn(usize) -> Option<Term>) -> Env {
        if let Some(at) = self.0.iter().rposition(|env| env.len() == len) {
            let mut env = self.0.swap_remove(at);
            if let Some(slots) = Rc::get_mut(&mut env) {
                for (i, value) in slots.iter_mut().enumerate() {
                    *value = slot(i);
                }
                return env;
            }
        }
        (0..len).map(slot).collect()
    }

    /// A frame holding `bindings`.
    fn copy(&mut self, bindings: &Bindings) -> Env {
        let values = bindings.as_slice();
        self.make(values.len(), |i| values[i])
    }

    /// Makes `env` a frame holding `bindings`, keeping the one it held.
    fn rebind(&mut self, env: &mut Env, bindings: &Bindings) {
        let bound = self.copy(bindings);
        self.keep(std::mem::replace(env, bound));
    }
}

enum Alternative {
    /// The branches of a `#` from `next` on.
    Branches { stmt: StmtId, next: usize, env: Env },
    /// The next witness of a condition or `pi` test, then `then` in its bindings.
    Witnesses { solver: Box<Solver>, then: StmtId },
    /// One more `star` iteration: the saved continuation runs it.
    Iterate,
}

struct Choice {
    node: NodeId,
    /// How many nodes the tree had when the choice was pushed: the later ones are dropped
    /// when the search backtracks to it.
    tree_len: u32,
    depth: u64,
    cont: Cont,
    alternative: Alternative,
}

/// The longest situation reached (the first reached among equally long ones), for the
/// failure diagnostic. A backtrack may drop its node: its actions are copied out first into
/// a tree of one path, reusing what an earlier copy holds of the same nodes (known by
/// serial).
struct Longest {
    node: NodeId,
    /// The node was dropped: `path` holds its actions (node `d` of `path` is the one at depth
    /// `d`), `serials[d - 1]` the serial that node had in the search's tree.
    lost: bool,
    /// Made at the first copy (most calls never drop their longest situation).
    path: Option<Tree>,
    serials: Vec<u64>,
}

impl Longest {
    fn depth(&self, tree: &Tree) -> u32 {
        if self.lost {
            self.serials.len() as u32
        } else {
            tree.depth(self.node)
        }
    }

    /// Copies the actions of `node` out of the tree (before it drops the node).
    fn copy_out(&mut self, tree: &Tree) {
        let mut fresh = Vec::new();
        let mut node = self.node;
        while node != ROOT {
            let depth = tree.depth(node) as usize;
            if self.serials.get(depth - 1) == Some(&tree.serial(node)) {
                break;
            }
            fresh.push(node);
            node = tree.parent(node);
        }
        let kept = tree.depth(node);
        let path = self.path.get_or_insert_with(Tree::default);
        path.truncate(kept + 1);
        self.serials.truncate(kept as usize);
        let mut last = kept as NodeId;
        for &node in fresh.iter().rev() {
            let (action, args) = tree.action(node);
            last = path.child(last, action, args);
            self.serials.push(tree.serial(node));
        }
        self.lost = true;
    }
}

/// The search limits of one call (SPEC §9 opts).
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    pub max_steps: Option<u64>,
    pub max_depth: u64,
}

#[derive(PartialEq, Eq)]
enum State {
    Fresh,
    Running,
    Done,
}

/// A resumable depth-first search.
pub struct Machine {
    program: Rc<Program>,
    world: Rc<World>,
    limits: Limits,
    cont: Cont,
    node: NodeId,
    depth: u64,
    choices: Vec<Choice>,
    steps: u64,
    longest: Longest,
    state: State,
    /// The arguments of the action being tried (reused from one action to the next).
    args: Vec<Term>,
    /// The lists [`Machine::attempt_witnesses`] fills, kept for the next batch.
    batch: Batch,
    spare: Spare,
    /// Solvers of exhausted witness choices, for the next conditions (at most
    /// [`MAX_SPARE`]). Boxed as a choice point keeps them: each moves between a choice and
    /// this list without an allocation.
    #[allow(clippy::vec_box)]
    spare_solvers: Vec<Box<Solver>>,
    spare_envs: SpareEnvs,
}

/// A batch of witnesses whose leading action's `Poss` is tried in one host call: the
/// bindings they are matched in, where the action's arguments come from, the witnesses
/// found, and every witness's action arguments one after the other.
#[derive(Default)]
struct Batch {
    base: Bindings,
    sources: Vec<Source>,
    /// The witnesses' tuple slots, and their tuples one after the other.
    slots: Vec<u32>,
    tuples: Vec<Term>,
    args: Vec<Term>,
}

/// What attempting a leading action for a solver's next witnesses found.
enum Tried {
    /// The last one attempted is possible (and performed).
    Possible,
    /// None of those attempted is.
    NonePossible,
    /// The solver has no witness left.
    NoWitness,
}

impl Machine {
    /// A search of `root` (a statement of `program`, run in a frame of `frame_size` slots)
    /// from `start`.
    pub fn new(
        program: Rc<Program>,
        world: Rc<World>,
        root: StmtId,
        frame_size: usize,
        start: NodeId,
        limits: Limits,
    ) -> Machine {
        let env: Env = Rc::from(vec![None; frame_size]);
        Machine {
            program,
            world,
            limits,
            cont: Some(Rc::new(Frame {
                item: Item::Run(root, env),
                next: None,
            })),
            node: start,
            depth: 0,
            choices: Vec::new(),
            steps: 0,
            longest: Longest {
                node: start,
                lost: false,
                path: None,
                serials: Vec::new(),
            },
            state: State::Fresh,
            args: Vec::new(),
            batch: Batch::default(),
            spare: Vec::new(),
            spare_solvers: Vec::new(),
            spare_envs: SpareEnvs::default(),
        }
    }

    pub fn world(&self) -> &Rc<World> {
        &self.world
    }

    /// The longest situation reached so far (the first reached among equally long ones).
    /// When a backtrack dropped it, it is made again from its copied actions, as a new
    /// branch of the tree.
    pub fn longest(&mut self) -> NodeId {
        if let (true, Some(path)) = (self.longest.lost, &self.longest.path) {
            let mut tree = self.world.tree.borrow_mut();
            let mut node = ROOT;
            for copied in 1..path.node_count() {
                let (action, args) = path.action(copied);
                node = tree.child(node, action, args);
            }
            self.longest.node = node;
            self.longest.lost = false;
        }
        self.longest.node
    }

    /// How many primitive action statements the search has reached (SPEC §15 rule 25).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The next execution's final node, or `None` when there is none left. After an error or
    /// `None`, every later call gives `None`.
    pub fn next_execution(&mut self, host: &dyn Host) -> Result<Option<NodeId>> {
        let result = self.search(host);
        if !matches!(result, Ok(Some(_))) {
            self.state = State::Done;
        }
        result
    }

    fn search(&mut self, host: &dyn Host) -> Result<Option<NodeId>> {
        match self.state {
            State::Done => return Ok(None),
            State::Fresh => self.state = State::Running,
            State::Running => {
                if !self.backtrack(host)? {
                    return Ok(None);
                }
            }
        }
        loop {
            let Some(frame) = self.cont.take() else {
                return Ok(Some(self.node));
            };
            self.cont = frame.next.clone();
            let ok = match &frame.item {
                Item::Run(stmt, env) => self.run(*stmt, env.clone(), host)?,
                Item::SeqFrom(stmt, index, env) => {
                    if let Stmt::Seq(items) = self.program.stmt(*stmt) {
                        if index + 1 < items.len() {
                            self.cont = cons(
                                &mut self.spare,
                                Item::SeqFrom(*stmt, index + 1, env.clone()),
                                self.cont.take(),
                            );
                        }
                        self.cont = cons(
                            &mut self.spare,
                            Item::Run(items[*index], env.clone()),
                            self.cont.take(),
                        );
                    }
                    true
                }
                Item::Exit => {
                    self.depth -= 1;
                    true
                }
                Item::Progress(start) => self.node != *start,
            };
            recycle(&mut self.spare, &mut self.spare_envs, frame);
            if !ok && !self.backtrack(host)? {
                return Ok(None);
            }
        }
    }

    fn ctx<'a>(&'a self, host: &'a dyn Host) -> Ctx<'a> {
        Ctx {
            program: &self.program,
            world: &self.world,
            host,
        }
    }

    fn push_choice(&mut self, cont: Cont, alternative: Alternative) {
        let tree_len = self.world.tree.borrow().node_count();
        self.choices.push(Choice {
            node: self.node,
            tree_len,
            depth: self.depth,
            cont,
            alternative,
        });
    }

    /// Pushes a choice point for the next witnesses of `solver`, each to run `then` and then
    /// `cont`.
    fn push_witnesses(&mut self, cont: Cont, solver: Box<Solver>, then: StmtId) {
        let alternative = Alternative::Witnesses {
            solver: solver.into_kept(),
            then,
        };
        self.push_choice(cont, alternative);
    }

    /// Resumes the newest choice point with an alternative left; false when none has.
    fn backtrack(&mut self, host: &dyn Host) -> Result<bool> {
        while let Some(mut choice) = self.choices.pop() {
            self.drop_nodes_from(choice.tree_len, host)?;
            self.node = choice.node;
            self.depth = choice.depth;
            match &mut choice.alternative {
                Alternative::Branches { stmt, next, env } => {
                    let Stmt::Choice(branches) = self.program.stmt(*stmt) else {
                        continue;
                    };
                    let branch = branches[*next];
                    let env = env.clone();
                    *next += 1;
                    let cont = choice.cont.clone();
                    if *next < branches.len() {
                        self.choices.push(choice);
                    }
                    self.cont = cons(&mut self.spare, Item::Run(branch, env), cont);
                    return Ok(true);
                }
                Alternative::Witnesses { solver, then } => 'witnesses: {
                    let then = *then;
                    let Some((action, seq)) = leading_action(&self.program, then) else {
                        if solver.next(self.ctx(host))? {
                            let env = self.spare_envs.copy(solver.bindings());
                            let cont = choice.cont.clone();
                            self.cont = cons(&mut self.spare, Item::Run(then, env), cont);
                            self.choices.push(choice);
                            return Ok(true);
                        }
                        break 'witnesses;
                    };
                    // What running `then` in a witness's bindings would do first: its leading
                    // action, tried here; a witness whose action is not possible is followed
                    // by the next one at once, without the frames and the frame variables
                    // that running `then` would make and drop.
                    // In batches of up to [`BATCH`] witnesses: the witnesses read past the
                    // one that is possible are read again when the search comes back here,
                    // which costs less than a host call per few witnesses (queens(20): 6.8 %
                    // fewer instructions than batches of 4, 8, then 16).
                    loop {
                        match self.attempt_witnesses(action, solver, host)? {
                            Tried::NoWitness => break,
                            Tried::NonePossible => {}
                            Tried::Possible => {
                                let cont = choice.cont.clone();
                                self.cont = match seq {
                                    Some(seq) => {
                                        let env = self.spare_envs.copy(solver.bindings());
                                        cons(&mut self.spare, Item::SeqFrom(seq, 1, env), cont)
                                    }
                                    None => cont,
                                };
                                self.choices.push(choice);
                                return Ok(true);
                            }
                        }
                    }
                }
                Alternative::Iterate => {
                    self.cont = choice.cont;
                    return Ok(true);
                }
            }
            // A witness choice with no witness left.
            if let Alternative::Witnesses { solver, .. } = choice.alternative {
                self.recycle_solver(solver);
            }
        }
        Ok(false)
    }

    /// Drops the nodes from id `len` on, once everything that stands for one of them (the
    /// longest situation, the fluent cursors, the host's situation tables) has moved off.
    fn drop_nodes_from(&mut self, len: u32, host: &dyn Host) -> Result<()> {
        {
            let tree = self.world.tree.borrow();
            if tree.node_count() <= len {
                return Ok(());
            }
            if !self.longest.lost && self.longest.node >= len {
                self.longest.copy_out(&tree);
            }
            self.world.fluents.forget_from(&tree, len)?;
        }
        host.forget_from(&self.world, len);
        self.world.tree.borrow_mut().truncate(len);
        Ok(())
    }

    /// A solver for a binding condition: the frame with `vars` unbound (a spare one made
    /// anew, when there is one).
    fn solver(&mut self, formula: u32, env: &Env, vars: &[u16]) -> Box<Solver> {
        let mut solver = self
            .spare_solvers
            .pop()
            .unwrap_or_else(|| Box::new(Solver::new(formula, self.node, Vec::new())));
        solver.restart(formula, self.node, env, vars);
        solver
    }

    /// Keeps a solver the search is done with for the next [`Machine::solver`].
    fn recycle_solver(&mut self, solver: Box<Solver>) {
        if self.spare_solvers.len() < MAX_SPARE {
            self.spare_solvers.push(solver);
        }
    }

    /// Attempts the primitive action statement `stmt` in the frame `env`: counts it (SPEC §15
    /// rule 25), calls its `Poss` and, when that holds, performs it. False when it is not
    /// possible.
    fn attempt(&mut self, stmt: StmtId, env: &[Option<Term>], host: &dyn Host) -> Result<bool> {
        let Stmt::Action { action, args } = self.program.stmt(stmt) else {
            return Ok(false);
        };
        self.steps += 1;
        if let Some(limit) = self.limits.max_steps {
            if self.steps > limit {
                return Err(Error::StepsExhausted {
                    path: self.program.stmt_path(stmt).to_string(),
                    limit,
                });
            }
        }
        // The arguments go into a list kept for the purpose (no allocation per action
        // tried), and from there into the tree if Poss holds.
        self.args.clear();
        self.args.extend(args.iter().map(|a| resolve(*a, env)));
        if !host.possible(&self.world, *action, &self.args, self.node)? {
            return Ok(false);
        }
        self.perform(*action);
        Ok(true)
    }

    /// Performs `action` with the arguments in `self.args`: the child node of the current one.
    fn perform(&mut self, action: crate::ast::ActionId) {
        let mut tree = self.world.tree.borrow_mut();
        self.node = tree.child(self.node, action, &self.args);
        if tree.depth(self.node) > self.longest.depth(&tree) {
            self.longest.node = self.node;
            self.longest.lost = false;
        }
    }

    /// [`Machine::attempt`] of the action statement `stmt` for the next witnesses of
    /// `solver`, as many as one host call can try ([`Host::first_possible`]: a Lua host loops
    /// over them in Lua, without a call from Rust into Lua per witness), up to [`BATCH`], or
    /// else for its next witness alone. The attempts, their counting and their `Poss` calls
    /// are those of attempting each witness in turn, stopping at the first possible; a batch
    /// stops short of `max_steps`, so the attempt past it is made alone and raises. When one
    /// is possible, the solver is moved on to it and it is performed; when none is, the
    /// solver is at the last one tried.
    fn attempt_witnesses(
        &mut self,
        stmt: StmtId,
        solver: &mut Solver,
        host: &dyn Host,
    ) -> Result<Tried> {
        let program = self.program.clone();
        let Stmt::Action { action, args } = program.stmt(stmt) else {
            return Ok(Tried::NoWitness);
        };
        let room = match self.limits.max_steps {
            Some(limit) => limit.saturating_sub(self.steps),
            None => u64::MAX,
        };
        if args.len() <= BATCH_ARITY && room >= 2 {
            let max = BATCH.min(usize::try_from(room).unwrap_or(usize::MAX));
            // The lists are taken out for the batch (the solver and the host are called while
            // they are filled) and put back whatever happens.
            let mut batch = std::mem::take(&mut self.batch);
            let tried = self.attempt_batch(*action, args, solver, max, &mut batch, host);
            self.batch = batch;
            if let Some(tried) = tried? {
                return Ok(tried);
            }
        }
        if !solver.next(self.ctx(host))? {
            return Ok(Tried::NoWitness);
        }
        Ok(match self.attempt(stmt, solver.bindings(), host)? {
            true => Tried::Possible,
            false => Tried::NonePossible,
        })
    }

    /// The batch of [`Machine::attempt_witnesses`]: the solver's next witnesses, at most
    /// `max`, whose arguments for `action` are `args` resolved in each; `None` (nothing
    /// asked) when the solver cannot be peeked at (not a single atom).
    fn attempt_batch(
        &mut self,
        action: crate::ast::ActionId,
        args: &[crate::ast::Operand],
        solver: &mut Solver,
        max: usize,
        batch: &mut Batch,
        host: &dyn Host,
    ) -> Result<Option<Tried>> {
        let ctx = self.ctx(host);
        let Some(from) = solver.peek_from(ctx, &mut batch.base) else {
            return Ok(None);
        };
        solver.witness_sources(ctx, &batch.base, args, &mut batch.sources);
        let Batch {
            base,
            sources,
            slots,
            tuples,
            args: batch_args,
        } = batch;
        slots.clear();
        tuples.clear();
        batch_args.clear();
        let count = solver.peek_atom(ctx, (from, base), max, |slot, tuple| {
            slots.push(slot);
            // Term by term: a tuple has a few, and a slice copy is a call to memcpy.
            for term in tuple {
                tuples.push(*term);
            }
            for source in sources.iter() {
                batch_args.push(match *source {
                    Source::Term(term) => term,
                    Source::Tuple(i) => tuple.get(i).copied().unwrap_or(Term::Bool(false)),
                });
            }
        })?;
        if count == 0 {
            return Ok(Some(Tried::NoWitness));
        }
        let arity = args.len();
        let width = tuples.len() / count;
        let found =
            host.first_possible(&self.world, action, (batch_args, arity, count), self.node)?;
        self.steps += found.map_or(count, |i| i + 1) as u64;
        let i = found.unwrap_or(count - 1);
        solver.move_to(
            slots[i],
            &tuples[i * width..(i + 1) * width],
            self.ctx(host),
        );
        if found.is_none() {
            return Ok(Some(Tried::NonePossible));
        }
        self.args.clear();
        self.args
            .extend_from_slice(&batch_args[i * arity..(i + 1) * arity]);
        self.perform(action);
        Ok(Some(Tried::Possible))
    }

    /// Runs one statement; the continuation after it is `self.cont`. False when it fails.
    fn run(&mut self, mut stmt: StmtId, mut env: Env, host: &dyn Host) -> Result<bool> {
        let program = self.program.clone();
        loop {
            match program.stmt(stmt) {
                Stmt::Seq(items) => {
                    let Some(first) = items.first() else {
                        return Ok(true);
                    };
                    if items.len() > 1 {
                        self.cont = cons(
                            &mut self.spare,
                            Item::SeqFrom(stmt, 1, env.clone()),
                            self.cont.take(),
                        );
                    }
                    stmt = *first;
                }
                Stmt::Action { .. } => return self.attempt(stmt, &env, host),
                Stmt::Call { proc, args } => {
                    if self.depth >= self.limits.max_depth {
                        return Err(Error::DepthExceeded {
                            path: program.stmt_path(stmt).to_string(),
                            limit: self.limits.max_depth,
                        });
                    }
                    let decl = &self.world.domain.procs[*proc as usize];
                    // The parameters, then the procedure's own variables unbound, written
                    // into a spare frame of that size, or else into one new allocation.
                    let frame = self.spare_envs.make(decl.frame_size, |i| {
                        args.get(i).map(|arg| resolve(*arg, &env))
                    });
                    self.depth += 1;
                    self.cont = cons(&mut self.spare, Item::Exit, self.cont.take());
                    stmt = decl.body;
                    self.spare_envs.keep(std::mem::replace(&mut env, frame));
                }
                Stmt::Test(formula) => {
                    return check(*formula, self.node, &env, self.ctx(host));
                }
                Stmt::Choice(branches) => {
                    let Some(first) = branches.first() else {
                        return Ok(false);
                    };
                    if branches.len() > 1 {
                        let cont = self.cont.clone();
                        self.push_choice(
                            cont,
                            Alternative::Branches {
                                stmt,
                                next: 1,
                                env: env.clone(),
                            },
                        );
                    }
                    stmt = *first;
                }
                Stmt::If {
                    cond,
                    then_branch,
                    else_branch,
                } => {
                    let holds = match &cond.witnesses {
                        Some(vars) => {
                            let mut solver = self.solver(cond.formula, &env, vars);
                            if solver.next(self.ctx(host))? {
                                self.spare_envs.rebind(&mut env, solver.bindings());
                                self.push_witnesses(self.cont.clone(), solver, *then_branch);
                                true
                            } else {
                                self.recycle_solver(solver);
                                false
                            }
                        }
                        None => check(cond.formula, self.node, &env, self.ctx(host))?,
                    };
                    if holds {
                        stmt = *then_branch;
                    } else if let Some(else_branch) = else_branch {
                        stmt = *else_branch;
                    } else {
                        return Ok(true);
                    }
                }
                Stmt::While { cond, body } => {
                    let again = cons(
                        &mut self.spare,
                        Item::Run(stmt, env.clone()),
                        self.cont.take(),
                    );
                    let body_next = cons(&mut self.spare, Item::Progress(self.node), again.clone());
                    match &cond.witnesses {
                        Some(vars) => {
                            let mut solver = self.solver(cond.formula, &env, vars);
                            if !solver.next(self.ctx(host))? {
                                self.recycle_solver(solver);
                                self.cont = again.and_then(|frame| frame.next.clone());
                                return Ok(true);
                            }
                            self.spare_envs.rebind(&mut env, solver.bindings());
                            self.push_witnesses(body_next.clone(), solver, *body);
                        }
                        None => {
                            if !check(cond.formula, self.node, &env, self.ctx(host))? {
                                self.cont = again.and_then(|frame| frame.next.clone());
                                return Ok(true);
                            }
                        }
                    }
                    self.cont = body_next;
                    stmt = *body;
                }
                Stmt::Star(body) => {
                    let again = cons(
                        &mut self.spare,
                        Item::Run(stmt, env.clone()),
                        self.cont.clone(),
                    );
                    let progress = cons(&mut self.spare, Item::Progress(self.node), again);
                    let iterate = cons(&mut self.spare, Item::Run(*body, env.clone()), progress);
                    self.push_choice(iterate, Alternative::Iterate);
                    return Ok(true);
                }
                Stmt::Pi { vars, test, rest } => {
                    let mut solver = self.solver(*test, &env, vars);
                    if leading_action(&program, *rest).is_some() {
                        // Its first witnesses too are tried in a batch: the choice point is
                        // pushed before any is found, and failing here resumes it at once
                        // (`backtrack`), which finds them and attempts the action for each.
                        self.push_witnesses(self.cont.clone(), solver, *rest);
                        return Ok(false);
                    }
                    if !solver.next(self.ctx(host))? {
                        self.recycle_solver(solver);
                        return Ok(false);
                    }
                    self.spare_envs.rebind(&mut env, solver.bindings());
                    self.push_witnesses(self.cont.clone(), solver, *rest);
                    stmt = *rest;
                }
            }
        }
    }
}

/// The primitive action a statement runs first when it is one, or the first of a sequence:
/// the action statement, and the sequence when the action is its first item of several.
fn leading_action(program: &Program, stmt: StmtId) -> Option<(StmtId, Option<StmtId>)> {
    match program.stmt(stmt) {
        Stmt::Action { .. } => Some((stmt, None)),
        Stmt::Seq(items) => match items.first() {
            Some(&first) if matches!(program.stmt(first), Stmt::Action { .. }) => {
                Some((first, (items.len() > 1).then_some(stmt)))
            }
            _ => None,
        },
        _ => None,
    }
}

fn resolve(operand: crate::ast::Operand, env: &[Option<Term>]) -> Term {
    match operand {
        crate::ast::Operand::Const(term) => term,
        // The lowering guarantees that every variable in a statement is bound.
        crate::ast::Operand::Var(slot) => env[slot as usize].unwrap_or(Term::Bool(false)),
    }
}
