/*  golog.pl -- a Vanilla Golog interpreter, the Prolog baseline of golog-rs's benches.

    Written from the clauses that the paper (shared/paper/golog-lua-paper.txt, section 3.2)
    gives for Vanilla Golog, with holds/2 and sub/4 as in Reiter's book's interpreter
    ("Knowledge in Action", 2001), which the paper's version is based on.

    In:  a domain file that defines primitive_action/1, poss/2, proc/2, the fluents as
         predicates with the situation as their last argument, and fluent/1 facts naming
         each fluent as Name/Arity (arity without the situation argument).
    Out: do(Program, S0, S) enumerates, by backtracking, the executions of Program from S0
         in Vanilla Golog's depth-first order; S is a term do(An, ... do(A1, s0)).

    Nothing here is tuned: the bench measures the textbook interpreter as it stands.
*/

:- op(800, xfy, [&]).   % conjunction
:- op(850, xfy, [v]).   % disjunction
:- op(870, xfy, [=>]).  % implication
:- op(880, xfy, [<=>]). % equivalence
:- op(950, xfy, [:]).   % sequence (as in the book; SWI's module qualifier keeps working)
:- op(960, xfy, [#]).   % nondeterministic choice

/* Clause 1, Sequence: each sequence of statements is evaluated from left to right. */
do(E1 : E2, S, S1) :- do(E1, S, S2), do(E2, S2, S1).

/* Clause 2, Test action: the formula holds in the current situation (once per proof). */
do(?(P), S, S) :- holds(P, S).

/* Clause 3, Pick: V is replaced in E by a fresh variable, which the program then binds. */
do(pi(V, E), S, S1) :- sub(V, _, E, E1), do(E1, S, S1).

/* Clause 4, Star: zero iterations first, then one more each time. */
do(star(E), S, S1) :- S1 = S ; do(E : star(E), S, S1).

/* Clause 5, Conditional: (?(P) : E1) # (?(-P) : E2). */
do(if(P, E1, E2), S, S1) :- do((?(P) : E1) # (?(-P) : E2), S, S1).

/* Clause 6, Loop: the star operator conditioned on P, then -P. */
do(while(P, E), S, S1) :- do(star(?(P) : E) : ?(-P), S, S1).

/* Clause 7, Nondeterministic choice: E1, and on backtracking E2. */
do(E1 # E2, S, S1) :- do(E1, S, S1) ; do(E2, S, S1).

/* Clause 8, Procedure: a declared procedure runs its body. */
do(E, S, S1) :- proc(E, E1), do(E1, S, S1).

/* Clause 9, Primitive action: declared and possible in S. */
do(E, S, do(E, S)) :- primitive_action(E), poss(E, S).

/*  sub(Name, New, T1, T2): T2 is T1 with every occurrence of the constant Name replaced
    by New (the book's substitution; variables of T1 are left alone). The book's three
    clauses test var(T1), T1 = X1 and not T1 = X1; with cuts and ==, which is the same for
    an atom X1, sub/4 leaves no choice points behind. */
sub(_, _, T1, T2) :- var(T1), !, T2 = T1.
sub(X1, X2, T1, T2) :- T1 == X1, !, T2 = X2.
sub(X1, X2, T1, T2) :- T1 =.. [F|L1], sub_list(X1, X2, L1, L2), T2 =.. [F|L2].

sub_list(_, _, [], []).
sub_list(X1, X2, [T1|L1], [T2|L2]) :- sub(X1, X2, T1, T2), sub_list(X1, X2, L1, L2).

/*  holds(Formula, S): the book's clauses. Negation is by failure; a quantified variable
    is a constant name that sub/4 replaces by a fresh Prolog variable. */
holds(P & Q, S) :- holds(P, S), holds(Q, S).
holds(P v Q, S) :- holds(P, S) ; holds(Q, S).
holds(P => Q, S) :- holds(-P v Q, S).
holds(P <=> Q, S) :- holds((P => Q) & (Q => P), S).
holds(-(-P), S) :- holds(P, S).
holds(-(P & Q), S) :- holds(-P v -Q, S).
holds(-(P v Q), S) :- holds(-P & -Q, S).
holds(-(P => Q), S) :- holds(-(-P v Q), S).
holds(-(P <=> Q), S) :- holds(-((P => Q) & (Q => P)), S).
holds(-all(V, P), S) :- holds(some(V, -P), S).
holds(-some(V, P), S) :- \+ holds(some(V, P), S).
holds(-P, S) :- is_atom(P), \+ holds(P, S).
holds(all(V, P), S) :- holds(-some(V, -P), S).
holds(some(V, P), S) :- sub(V, _, P, P1), holds(P1, S).
/* An atom: a fluent is called with the situation appended (the book's restoreSitArg,
   done generically from the fluent/1 declarations); any other atom (a comparison, a
   rigid fact of the domain) is called as it is. */
holds(A, S) :- is_atom(A), ( is_fluent(A) -> call(A, S) ; call(A) ).

is_atom(A) :- \+ ( A = -_ ; A = (_ & _) ; A = (_ => _) ; A = (_ <=> _) ;
                   A = (_ v _) ; A = some(_, _) ; A = all(_, _) ).

is_fluent(A) :- callable(A), functor(A, N, K), fluent(N/K).

/* The domain's predicates are defined in its own file; declared here so that a domain
   without procedures (or without any one of them) fails quietly instead of raising. */
:- multifile fluent/1, primitive_action/1, poss/2, proc/2.
